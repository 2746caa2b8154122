"""The tension study of Sec. 5 over a whole movement: Fig. 3, the prototype's and the
model's figures, and the band-slip check of Eq. (35)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hoistcable.planning.feasibility import check_trip_tension
from hoistcable.planning.limits import check_count, check_positive
from hoistcable.planning.profile import PiecewiseProfile
from hoistcable.symbolic.parameters import System
from hoistcable.symbolic.tension import (
    BandLoopTensions,
    friction_coefficient_for_no_slip,
    prototype_tensions,
    required_friction_coefficient,
)

__all__ = ["TensionStudy", "tension_study"]


@dataclass(frozen=True)
class TensionStudy:
    """Tensions over a movement [N] on a time grid [s]; ``figures`` holds the scalar results
    the paper quotes, ``warnings`` what the user should know (band slip)."""

    target: str
    time_s: np.ndarray
    length_m: np.ndarray
    acceleration_m_s2: np.ndarray
    top_of_car_N: np.ndarray
    top_of_car_constant_velocity_N: np.ndarray
    other_N: dict[str, np.ndarray]
    figures: dict[str, Any]
    warnings: list[str] = field(default_factory=list)

    def summary(self) -> dict[str, Any]:
        return {"target": self.target, "figures": self.figures, "warnings": self.warnings}


def _region_masks(profile: PiecewiseProfile, t: np.ndarray) -> list[np.ndarray]:
    b = profile.breakpoints_s
    return [(t >= b[i]) & (t <= b[i + 1]) for i in range(profile.region_count)]


def _percent_range(change: np.ndarray, mask: np.ndarray) -> list[float] | None:
    if not mask.any():
        return None
    return [float(np.min(change[mask])), float(np.max(change[mask]))]


def tension_study(
    system: System,
    profile: PiecewiseProfile,
    *,
    samples: int = 4001,
    friction_coefficient: float | None = None,
) -> TensionStudy:
    """Tensions of ``system`` (prototype or band-loop model) under ``profile``.

    For the model, the tension ratio T7/T8 across the motor pulley gives the friction
    coefficient needed against slip (Eq. 35); when ``friction_coefficient`` is given and
    that need exceeds it, the result warns, with where and when.
    """
    check_trip_tension(system, profile)  # checks the types too
    check_count("samples", samples, 2)
    if friction_coefficient is not None:
        check_positive("friction_coefficient", friction_coefficient, "")
    e = system.elevator
    grid = np.linspace(profile.start_time_s, profile.end_time_s, samples)
    t = np.union1d(grid, profile.breakpoints_s)
    s = profile.sample(t)
    l = e.initial_length_m - s.position_m
    a = s.acceleration_m_s2
    masks = _region_masks(profile, t)
    figures: dict[str, Any] = {}
    warnings: list[str] = []
    if system.band_loop is None:
        T = prototype_tensions(e, l, a, system.counterweight)
        rest = prototype_tensions(e, l, 0.0 * a, system.counterweight)
        top, top_v = T["T0a"], rest["T0a"]
        other = {k: v for k, v in T.items() if k != "T0a"}
        figures["sheave_tension_at_rest_start_N"] = float(
            prototype_tensions(e, e.initial_length_m)["T1a"]
        )
        figures["weight_increase_start_percent"] = 100 * (
            figures["sheave_tension_at_rest_start_N"] / e.nominal_tension_N - 1
        )
        end = prototype_tensions(e, e.final_length_m)["T1a"]
        figures["weight_increase_end_percent"] = float(100 * (end / e.nominal_tension_N - 1))
        # the extreme sheave tensions: peak acceleration at its first instant (longest
        # cable), peak deceleration at its last (shortest cable), as Sec. 5.1 quotes them
        k_acc = int(np.argmax(a))
        k_dec = len(a) - 1 - int(np.argmin(a[::-1]))
        for label, k in (("max_acceleration", k_acc), ("max_deceleration", k_dec)):
            figures[f"{label}_time_s"] = float(t[k])
            figures[f"{label}_T0a_N"] = float(top[k])
            figures[f"{label}_T1a_N"] = float(other["T1a"][k])
        figures["acceleration_change_percent"] = float(100 * (top[k_acc] / top_v[k_acc] - 1))
        figures["deceleration_change_percent"] = float(100 * (top[k_dec] / top_v[k_dec] - 1))
    else:
        loop = BandLoopTensions(system)
        T = loop.tensions(l, a)
        top, top_v = T[0], loop.constant_velocity(l)[0]
        ratio = T[7] / T[8]
        mu = friction_coefficient_for_no_slip(T[7], T[8], system.band_loop.motor_wrap_angle_rad)
        other = {
            "T7": np.asarray(T[7]),
            "T8": np.asarray(T[8]),
            "ratio_T7_T8": ratio,
            "mu_required": mu,
        }
        k = int(np.argmax(np.abs(np.log(ratio))))  # driving or braking, whichever needs more
        region = int(
            np.clip(
                np.searchsorted(profile.breakpoints_s, t[k], side="right"), 1, profile.region_count
            )
        )
        figures.update(
            total_elongation_mm=loop.total_elongation_m * 1e3,
            top_of_car_constant_velocity_start_N=float(
                loop.top_of_car_constant_velocity(e.initial_length_m)
            ),
            top_of_car_constant_velocity_end_N=float(
                loop.top_of_car_constant_velocity(e.final_length_m)
            ),
            peak_ratio_time_s=float(t[k]),
            peak_ratio_region=region,
            peak_ratio_T7_N=float(T[7][k]),
            peak_ratio_T8_N=float(T[8][k]),
            required_friction_coefficient=required_friction_coefficient(
                T[7], T[8], system.band_loop.motor_wrap_angle_rad
            ),
            pulley_linear_inertia_kg=system.band_loop.pulley_linear_inertia_kg,
        )
        if len(masks) == 7 and masks[3].any():
            cruise = top[masks[3]]
            figures["region4_top_of_car_N"] = [float(cruise[0]), float(cruise[-1])]
        if friction_coefficient is not None and abs(mu[k]) > friction_coefficient:
            warnings.append(
                f"band slip: the motor pulley needs μ = {abs(mu[k]):.3f} at t = {t[k]:.4g} s "
                f"(region {region}, T7 = {T[7][k]:.1f} N, T8 = {T[8][k]:.1f} N), more than "
                f"the given μ = {friction_coefficient:g}"
            )
        other = {k2: np.asarray(v) for k2, v in other.items()}
    change = 100 * (np.asarray(top) / np.asarray(top_v) - 1)
    if len(masks) == 7:
        figures["region2_change_percent"] = _percent_range(change, masks[1])
        figures["region6_change_percent"] = _percent_range(change, masks[5])
    return TensionStudy(
        system.name, t, l, a, np.asarray(top), np.asarray(top_v), other, figures, warnings
    )

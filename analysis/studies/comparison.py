"""Prototype against model (Sec. 7, Fig. 6): both simulated, the model's response converted
to prototype scale with the similarity of Eqs. (7), (8), (51), and the energy error ε of
Eq. (64)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from hoistcable.planning.catalog import named_profile
from hoistcable.planning.limits import check_count, check_instance, check_positive
from hoistcable.planning.motion import car_motion
from hoistcable.planning.profile import PiecewiseProfile
from hoistcable.symbolic.parameters import Case
from hoistcable.symbolic.scaling import Similarity
from hoistcable.symbolic.simulation import SimulationResult, simulate

__all__ = [
    "Comparison",
    "compare_model_with_prototype",
    "compare_with_prototype_result",
    "energy_error_percent",
    "simulate_prototype",
]


def energy_error_percent(model_energy_J: np.ndarray, prototype_energy_J: np.ndarray) -> float:
    """ε = ‖E_m − E_p‖ / ‖E_p‖ x 100 % on a common time grid (Eq. 64); the L2 norms over
    equally spaced samples, so the grid spacing cancels."""
    return float(
        100
        * np.linalg.norm(model_energy_J - prototype_energy_J)
        / np.linalg.norm(prototype_energy_J)
    )


@dataclass(frozen=True)
class Comparison:
    """Both responses; ``predicted`` is the model's, at prototype scale, on the prototype's
    time grid."""

    prototype: SimulationResult
    model: SimulationResult
    predicted: dict[str, np.ndarray]
    similarity: Similarity
    energy_error_percent: float

    def summary(self) -> dict[str, Any]:
        p, m = self.prototype, self.model
        return {
            "modes": p.modes,
            "energy_error_percent": self.energy_error_percent,
            "prototype_energy_start_J": float(p.energy_J[0]),
            "prototype_energy_end_J": float(p.energy_J[-1]),
            "model_energy_start_J": float(m.energy_J[0]),
            "model_energy_end_J": float(m.energy_J[-1]),
            "predicted_energy_start_J": float(self.predicted["energy_J"][0]),
            "predicted_energy_end_J": float(self.predicted["energy_J"][-1]),
            "prototype_peak_particle_displacement_m": float(
                np.max(np.abs(p.particle_displacement_m))
            ),
            "predicted_peak_particle_displacement_m": float(
                np.max(np.abs(self.predicted["particle_displacement_m"]))
            ),
            "prototype_stats": p.stats,
            "model_stats": m.stats,
        }


def simulate_prototype(
    case: Case,
    *,
    modes: int = 30,
    intervals: int = 1000,
    prototype_profile: PiecewiseProfile | None = None,
    duration_s: float | None = None,
    rtol: float = 1e-8,
    basis: str = "clamped",
    method: str | None = None,
) -> SimulationResult:
    """The prototype's response of Fig. 6 under its profile (default the quintic of
    Table 5) until ``duration_s`` (default the profile's flight time, 38 s), with ``modes``
    functions of the named ``basis``, by ``method`` (default the basis's)."""
    check_instance("case", case, Case)
    check_count("modes", modes)
    check_count("intervals", intervals)
    if prototype_profile is not None:
        check_instance("prototype_profile", prototype_profile, PiecewiseProfile)
    if duration_s is not None:
        check_positive("duration_s", duration_s, "s")
    profile = prototype_profile or named_profile(case, "quintic", "prototype")
    end = profile.end_time_s if duration_s is None else duration_s
    return simulate(
        case.prototype,
        car_motion(profile, case.prototype.elevator.initial_length_m),
        end,
        modes=modes,
        basis=basis,
        intervals=intervals,
        rtol=rtol,
        method=method,
        check=True,
    )


def compare_with_prototype_result(
    case: Case,
    prototype: SimulationResult,
    *,
    modes: int = 30,
    model_profile: PiecewiseProfile | None = None,
    rtol: float = 1e-8,
    model_method: str | None = None,
    model_step_s: float | None = None,
) -> Comparison:
    """The case's model under its profile (default the Table 6 profile) against a
    prototype response already simulated (:func:`simulate_prototype`): the model on the
    prototype's grid mapped by the time ratio, so that every sample compares with one of
    the prototype's. ``model_step_s``: the Gauss step of the model (default
    :func:`~symbolic.simulation.gauss_step_s`)."""
    mdl_profile = model_profile or named_profile(case, "quintic", "model")
    s = Similarity.between(case.prototype, case.model)
    model = simulate(
        case.model,
        car_motion(mdl_profile, case.model.elevator.initial_length_m),
        s.to_model("time", float(prototype.time_s[-1])),
        modes=modes,
        basis=prototype.basis,
        intervals=prototype.time_s.size - 1,
        start_time_s=s.to_model("time", float(prototype.time_s[0])),
        rtol=rtol,
        method=model_method,
        step_s=model_step_s,
        check=True,
    )
    predicted = {
        "time_s": s.to_prototype("time", model.time_s),
        "particle_displacement_m": s.to_prototype("displacement", model.particle_displacement_m),
        "particle_material_velocity_m_s": s.to_prototype(
            "velocity", model.particle_material_velocity_m_s
        ),
        "energy_J": s.to_prototype("energy", model.energy_J),
    }
    error = energy_error_percent(predicted["energy_J"], prototype.energy_J)
    return Comparison(prototype, model, predicted, s, error)


def compare_model_with_prototype(
    case: Case,
    *,
    modes: int = 30,
    intervals: int = 1000,
    prototype_profile: PiecewiseProfile | None = None,
    model_profile: PiecewiseProfile | None = None,
    duration_s: float | None = None,
    rtol: float = 1e-8,
    method: str | None = None,
    basis: str = "clamped",
    model_step_s: float | None = None,
) -> Comparison:
    """Fig. 6: the prototype under its profile (default the quintic of Table 5) and the model
    under its own (default the Table 6 profile), each with its disturbance (Eqs. 62-63).

    The model is simulated on the prototype's grid mapped by the time ratio, so that every
    sample compares with one of the prototype; ``duration_s`` (prototype time) defaults to
    the prototype profile's flight time, 38 s. Both use ``modes`` functions of ``basis``
    (the clamped basis reproduces the paper's figure) by ``method`` (default the basis's);
    ``model_step_s`` is the model's Gauss step (default
    :func:`~symbolic.simulation.gauss_step_s`).
    """
    prototype = simulate_prototype(
        case,
        modes=modes,
        intervals=intervals,
        prototype_profile=prototype_profile,
        duration_s=duration_s,
        rtol=rtol,
        basis=basis,
        method=method,
    )
    return compare_with_prototype_result(
        case,
        prototype,
        modes=modes,
        model_profile=model_profile,
        rtol=rtol,
        model_method=method,
        model_step_s=model_step_s,
    )

"""What a model design is searched for: the objectives of ``design --optimize --objective``.

Each objective is a small class in :data:`OBJECTIVES` (the CLI takes its choices from it):
``reference`` computes, once and in the calling process, what every design is compared
with (the prototype's runs, the optimal profile, the prototype's frequencies), as plain
data that travels to the workers; ``score`` computes one design's value on a worker. The
value is an error in percent, smaller is better.

``epsilon``    ε of Eq. (64) under the quintic (the paper's measure, Sec. 7);
``gain``       the error of the gain the model predicts for an optimal profile: the
               prototype's gain 1 − E_opt(T)/E_quintic(T) against the model's, each
               profile carried to the design by the case's model scaling (Eq. 51);
``sway``       ε of a trip under the building's harmonic sway, the design shaken by the
               building's laboratory counterpart (:meth:`symbolic.building.Building.scaled`);
``frequency``  the largest error of the first natural frequency over the trip, the design's
               mapped back by Eq. (7) against the prototype's at the same l/l0.

Every design runs its profile on the prototype's output grid mapped by the time ratio, with
the prototype run's Gauss step mapped the same way (:func:`search_step_s`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from hoistcable.analysis.design.checks import design_profile
from hoistcable.analysis.studies.comparison import (
    compare_with_prototype_result,
    energy_error_percent,
    simulate_prototype,
)
from hoistcable.planning.motion import car_motion
from hoistcable.planning.optimal import COMFORT, optimize_profile
from hoistcable.planning.profile import PiecewiseProfile
from hoistcable.planning.quintic import quintic_for
from hoistcable.planning.yardstick import sway_ends
from hoistcable.symbolic.building import Building, harmonic_sway
from hoistcable.symbolic.cable import CableModel, shift_functions
from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.integrators import default_method, full_model_method
from hoistcable.symbolic.parameters import Case, System
from hoistcable.symbolic.scaling import Similarity
from hoistcable.symbolic.simulation import SimulationResult, quartic_disturbance, simulate

__all__ = [
    "OBJECTIVES",
    "Objective",
    "Setting",
    "first_frequency_ratios",
    "objective",
    "predicted_error_percent",
    "prepare",
    "search_step_s",
    "sway_trip",
]

FREQUENCY_LENGTHS = 25  # lengths over the trip at which f1 is compared
SWAY_INTERVALS = 400  # output intervals of a trip under sway


@dataclass(frozen=True)
class Setting:
    """What every objective of one search shares: the simulations' basis and n, and for
    ``gain`` the profile (None: the comfortable final-energy optimum of the prototype)."""

    modes: int
    basis: str
    profile: PiecewiseProfile | None = None


def _light(result: SimulationResult) -> SimulationResult:
    """The response without its CasADi model, to travel to the workers."""
    return dataclasses.replace(result, model=None)


def search_step_s(case: Case, system: System, prototype: SimulationResult) -> float | None:
    """The Gauss step of a design's simulation: the prototype run's step mapped to the
    model's time by the time ratio (Eq. 7), so that the design takes as many steps as the
    prototype; None (CVODES) when the prototype was not run by the Gauss method.

    With Π2-Π6 matched the design's string modes are the prototype's in scaled time; its
    stiffer bending modes (Π7) would set a finer step by the default rule
    (:func:`~symbolic.simulation.gauss_step_s`, 16 times finer for the 578 m tower's
    designs), which changes ε by little (``benchmarks/RESULTS.md``)."""
    step = prototype.stats.get("step_s")
    if step is None:
        return None
    return Similarity.between(case.prototype, system).to_model("time", float(step))


def _compare(
    case: Case,
    system: System,
    prototype: SimulationResult,
    modes: int,
    profile: PiecewiseProfile | None = None,
):
    """``system`` under ``profile`` (a prototype profile, default the quintic) carried to
    it by the case's scaling, against the prototype's run of the same profile."""
    model_case = case if system == case.model else dataclasses.replace(case, model=system)
    return compare_with_prototype_result(
        model_case,
        prototype,
        modes=modes,
        model_profile=design_profile(case, system, profile),
        model_method=full_model_method(prototype.basis),
        model_step_s=search_step_s(case, system, prototype),
    )


def predicted_error_percent(
    case: Case, system: System, prototype: SimulationResult, *, modes: int
) -> float:
    """ε of Eq. (64) of ``system`` under its Eq. (51) profile against the prototype's
    simulated response (the path of ``hoistcable compare``, on the prototype's basis, with
    the step of :func:`search_step_s`)."""
    return _compare(case, system, prototype, modes).energy_error_percent


class Objective:
    """One objective: its name, what it measures, the reference computed once and a
    design's score (a dict with ``value``, the error in percent, and what else it knows)."""

    name: ClassVar[str]
    title: ClassVar[str]
    needs: ClassVar[tuple[str, ...]] = ()  # objectives whose references this one reuses

    def reference(self, case: Case, setting: Setting, shared: dict[str, Any]) -> dict[str, Any]:
        raise NotImplementedError

    def score(
        self, case: Case, system: System, reference: dict[str, Any], setting: Setting
    ) -> dict[str, Any]:
        raise NotImplementedError


OBJECTIVES: dict[str, Objective] = {}


def _registered(cls: type[Objective]) -> type[Objective]:
    OBJECTIVES[cls.name] = cls()
    return cls


def objective(name: str) -> Objective:
    """The objective called ``name``, or a one-line error naming the choices."""
    try:
        return OBJECTIVES[name]
    except KeyError:
        raise ParameterError(
            "--objective", name, f"must be one of {', '.join(OBJECTIVES)}"
        ) from None


@_registered
class Epsilon(Objective):
    name = "epsilon"
    title = "ε of the quintic (Eq. 64)"

    def reference(self, case: Case, setting: Setting, shared: dict[str, Any]) -> dict[str, Any]:
        prototype = shared.get("prototype") or simulate_prototype(
            case, modes=setting.modes, basis=setting.basis, method=full_model_method(setting.basis)
        )
        return {"prototype": _light(prototype)}

    def score(
        self, case: Case, system: System, reference: dict[str, Any], setting: Setting
    ) -> dict[str, Any]:
        e = predicted_error_percent(case, system, reference["prototype"], modes=setting.modes)
        return {"value": e, "epsilon_percent": e}


def gain_percent(residual_J: float, quintic_residual_J: float) -> float:
    """The gain of a profile over the quintic, 1 − E(T)/E_quintic(T), in percent."""
    return 100.0 * (1.0 - residual_J / quintic_residual_J)


@_registered
class Gain(Objective):
    name = "gain"
    title = "error of the predicted gain of the optimal profile"
    needs = ("epsilon",)

    def reference(self, case: Case, setting: Setting, shared: dict[str, Any]) -> dict[str, Any]:
        profile = setting.profile
        source = "given"
        if profile is None:
            profile = optimize_profile(
                case.prototype, comfort=COMFORT, modes=setting.modes, basis=setting.basis
            ).profile
            source = "comfortable final-energy optimum (planning.optimal, COMFORT)"
        quintic = shared["epsilon"]["prototype"]
        run = simulate_prototype(
            case,
            modes=setting.modes,
            basis=setting.basis,
            prototype_profile=profile,
            method=full_model_method(setting.basis),
        )
        return {
            "quintic": quintic,
            "optimal": _light(run),
            "profile": profile,
            "source": source,
            "prototype_gain_percent": gain_percent(
                float(run.energy_J[-1]), float(quintic.energy_J[-1])
            ),
        }

    def score(
        self, case: Case, system: System, reference: dict[str, Any], setting: Setting
    ) -> dict[str, Any]:
        n = setting.modes
        quintic = _compare(case, system, reference["quintic"], n)
        optimal = _compare(case, system, reference["optimal"], n, reference["profile"])
        predicted = gain_percent(
            float(optimal.predicted["energy_J"][-1]), float(quintic.predicted["energy_J"][-1])
        )
        prototype = reference["prototype_gain_percent"]
        return {
            "value": 100.0 * abs(predicted - prototype) / abs(prototype),
            "predicted_gain_percent": predicted,
            "prototype_gain_percent": prototype,
            "epsilon_percent": quintic.energy_error_percent,
            "profile_epsilon_percent": optimal.energy_error_percent,
        }


def sway_trip(
    system: System,
    building: Building,
    profile: PiecewiseProfile,
    *,
    modes: int,
    basis: str,
    intervals: int = SWAY_INTERVALS,
    start_time_s: float = 0.0,
    end_time_s: float | None = None,
    step_s: float | None = None,
) -> SimulationResult:
    """The trip of ``profile`` from the elevator's l0 under the building's harmonic sway
    (phase 0, the rope's modal damping ζ of the building), from the system's disturbance
    (Eq. 62) laid over the static shape of the ends' offsets at departure, until
    ``end_time_s`` (default the profile's end)."""
    e = system.elevator
    motion = car_motion(profile, e.initial_length_m)
    sway = harmonic_sway(building)
    z_top, a = building.machine_room_height_m, building.top_amplitude_m
    ratio = float(building.shape(z_top - e.initial_length_m) / building.shape(z_top))
    bump = quartic_disturbance(system.disturbance.amplitude_m)
    model = CableModel(system, modes, basis, damping_ratio=building.damping_ratio)
    # each candidate is a model of its own, simulated once: the model itself, whose build
    # costs nothing, rather than a reduced form built for it (seconds a candidate)
    return simulate(
        model,
        motion,
        profile.end_time_s if end_time_s is None else end_time_s,
        intervals=intervals,
        start_time_s=start_time_s,
        ends=sway_ends(building, motion, sway, 0.0),
        initial_displacement=lambda xi: bump(xi) + shift_functions(xi) @ [a, ratio * a],
        step_s=step_s,
        method=default_method(model, full_model=True),
        check=True,
    )


@_registered
class Sway(Objective):
    name = "sway"
    title = "ε of the quintic's trip under the building's sway"

    def reference(self, case: Case, setting: Setting, shared: dict[str, Any]) -> dict[str, Any]:
        building = case.building
        profile = quintic_for(case.prototype.elevator)
        run = sway_trip(case.prototype, building, profile, modes=setting.modes, basis=setting.basis)
        return {"prototype": _light(run), "building": building}

    def score(
        self, case: Case, system: System, reference: dict[str, Any], setting: Setting
    ) -> dict[str, Any]:
        prototype, building = reference["prototype"], reference["building"]
        s = Similarity.between(case.prototype, system)
        run = sway_trip(
            system,
            building.scaled(s.length_ratio, s.time_ratio),
            design_profile(case, system),
            modes=setting.modes,
            basis=setting.basis,
            intervals=prototype.time_s.size - 1,
            start_time_s=s.to_model("time", float(prototype.time_s[0])),
            end_time_s=s.to_model("time", float(prototype.time_s[-1])),
            step_s=search_step_s(case, system, prototype),
        )
        error = energy_error_percent(s.to_prototype("energy", run.energy_J), prototype.energy_J)
        return {"value": error, "sway_error_percent": error}


def first_frequency_ratios(
    case: Case, system: System, modes: int, basis: str, lengths_m: np.ndarray
) -> np.ndarray:
    """f1 of ``system`` at the prototype's ``lengths_m`` times l0m/l0p, mapped back by
    Eq. (7) (times the time ratio), over the prototype's f1 there: 1 where the design
    reproduces the rope's first frequency."""
    s = Similarity.between(case.prototype, system)
    proto = CableModel(case.prototype, modes, basis)
    model = CableModel(system, modes, basis)
    p = np.array([proto.frozen_frequencies_Hz(l)[0] for l in lengths_m])
    m = np.array([model.frozen_frequencies_Hz(l * s.length_ratio)[0] for l in lengths_m])
    return m * s.time_ratio / p


@_registered
class Frequency(Objective):
    name = "frequency"
    title = "largest error of the first natural frequency over the trip"

    def reference(self, case: Case, setting: Setting, shared: dict[str, Any]) -> dict[str, Any]:
        e = case.prototype.elevator
        lengths = np.linspace(e.final_length_m, e.initial_length_m, FREQUENCY_LENGTHS)
        proto = CableModel(case.prototype, setting.modes, setting.basis)
        return {
            "lengths_m": lengths,
            "prototype_Hz": np.array([proto.frozen_frequencies_Hz(l)[0] for l in lengths]),
        }

    def score(
        self, case: Case, system: System, reference: dict[str, Any], setting: Setting
    ) -> dict[str, Any]:
        s = Similarity.between(case.prototype, system)
        model = CableModel(system, setting.modes, setting.basis)
        lengths = reference["lengths_m"] * s.length_ratio
        mapped = np.array([model.frozen_frequencies_Hz(l)[0] for l in lengths]) * s.time_ratio
        ratio = mapped / reference["prototype_Hz"]
        error = 100.0 * float(np.max(np.abs(ratio - 1.0)))
        return {
            "value": error,
            "frequency_error_percent": error,
            "frequency_ratio_range": [float(ratio.min()), float(ratio.max())],
        }


def prepare(
    case: Case,
    names: list[str] | tuple[str, ...],
    setting: Setting,
    *,
    prototype: SimulationResult | None = None,
    known: Mapping[str, dict[str, Any]] | None = None,
) -> dict[str, dict[str, Any]]:
    """The references of the objectives ``names`` (and of those they reuse), computed once;
    ``prototype``: the prototype's quintic run, and ``known``: references of this
    ``setting``, when there are some already."""
    if prototype is not None and (
        prototype.modes != setting.modes or prototype.basis != setting.basis
    ):
        raise ParameterError(
            "prototype",
            f"{prototype.basis}, n = {prototype.modes}",
            f"must be simulated on the search's basis and n ({setting.basis}, n = {setting.modes})",
        )
    if prototype is not None and prototype.stats.get("method") != full_model_method(setting.basis):
        prototype = None  # a run of a reduced model: the search measures on the model itself
    shared: dict[str, Any] = {"prototype": prototype}
    wanted: list[str] = []
    for name in names:
        for needed in (*objective(name).needs, name):
            if needed not in wanted:
                wanted.append(needed)
    shared.update(known or {})
    for name in (n for n in OBJECTIVES if n in wanted and n not in shared):  # registry order
        shared[name] = OBJECTIVES[name].reference(case, setting, shared)
    return {name: shared[name] for name in wanted}

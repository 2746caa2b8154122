"""The search for the model design that predicts the prototype best (Sec. 4 as an
optimisation): among the lab's choices (band material and section, l0, car mass, motor
pulley, gear ratio, motor and the drive's speed) the design that passes every check and
has the smallest error of an objective (:mod:`analysis.design.objectives`: ε of Eq. 64,
the gain of an optimal profile, a trip under the building's sway, the first frequency).

The drive's speed is continuous: a servo runs at any working speed of the lab's
``motor_speed_range``, so each set of hardware (band, l0, car, pulley, gear, motor) is
taken at :data:`SPEED_SAMPLES` car speeds evenly spaced in log between its fastest and its
slowest, the slowest no lower than the fully scaled model's speed at that l0
(:func:`fully_scaled_speed_m_s`); below it T0 gives a larger |Π8| and Π7 than the
prototype's, which no objective wants. T0 follows from the speed by Eq. (14), l_end and
a_max from Π4 and Π6. After the first pass the best :data:`REFINED` sets of hardware are
refined in speed by a golden-section search between the neighbouring samples (clipped to
the speeds that pass every check), :data:`REFINE_STEPS` designs each.

Every choice is first screened by the checks (cheap: tensions on a time grid); only
feasible ones are simulated, every one of them or, above ``max_simulations``, an evenly
spaced selection, through the sweep engine (:func:`analysis.sweeps.fanout.fan_out`, one call per
design). The prototype's references are computed once for all of them. When none is
feasible, :func:`analysis.design.changes.nearest_feasible` says what change of the lab or
of a design would make one so.

The search simulates on the layered basis (the one whose response converges, see
:mod:`symbolic.bases`) at :data:`SEARCH_MODES` functions by the Gauss method, each design
with the prototype run's step mapped to the model's time (:func:`search_step_s`);
``benchmarks/RESULTS.md`` has what that costs in ε and in ranking against n = 22 and the
default step.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from hoistcable.analysis.design.checks import (
    Check,
    ModelDesign,
    check_design,
    design_profile,
    model_system,
)
from hoistcable.analysis.design.objectives import (
    OBJECTIVES,
    Setting,
    objective,
    predicted_error_percent,
    prepare,
    search_step_s,
)
from hoistcable.analysis.sweeps.fanout import fan_out
from hoistcable.planning.profile import PiecewiseProfile
from hoistcable.planning.quintic import quintic_for
from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.lab import Lab
from hoistcable.symbolic.parameters import Band, Case, Drive, Elevator, System
from hoistcable.symbolic.pigroups import characteristic_pi_groups, compare_pi_groups
from hoistcable.symbolic.scaling import Similarity, practical_design
from hoistcable.symbolic.simulation import SimulationResult

__all__ = [
    "REFINED",
    "REFINE_STEPS",
    "SEARCH_BASIS",
    "SEARCH_MODES",
    "SPEED_SAMPLES",
    "DesignChoice",
    "Scored",
    "Scoring",
    "SearchResult",
    "boundary",
    "choices",
    "distance_to_feasible",
    "feasible_speed",
    "fully_scaled_speed_m_s",
    "hardware",
    "mismatch_study",
    "not_runnable",
    "optimize_design",
    "predicted_error_percent",
    "score_design",
    "screen",
    "search_step_s",
    "speed_range_m_s",
]

SEARCH_BASIS = "layered"
SEARCH_MODES = 10  # layered basis: the ranking of n = 22 (benchmarks/RESULTS.md)
SPEED_SAMPLES = 5  # car speeds a set of hardware is screened at, evenly spaced in log
REFINED = 3  # sets of hardware refined in speed after the first pass
REFINE_STEPS = 4  # designs of the golden-section search in speed of each


@dataclass(frozen=True)
class DesignChoice:
    """One point of the lab's design space: the hardware and the car's speed."""

    material: str
    band_width_m: float
    band_thickness_m: float
    initial_length_m: float
    car_mass_kg: float
    pulley_diameter_m: float
    gear_ratio: float
    motor: str
    car_speed_m_s: float

    def drive(self, case: Case, lab: Lab) -> Drive:
        """The drive of this choice: the motor at the working speed that gives the car
        speed on this pulley and gear (the speed limit's round-off kept within it)."""
        motor = lab.motor(self.motor)
        fraction = self.motor_speed_fraction(lab)
        if fraction <= 1 + 1e-12:
            fraction = min(fraction, 1.0)
        template = case.model.drive
        return Drive(
            pulley_diameter_m=self.pulley_diameter_m,
            gear_ratio=self.gear_ratio,
            motor_speed_limit_rpm=motor.speed_limit_rpm,
            motor_working_speed_rpm=fraction * motor.speed_limit_rpm,
            counts_per_revolution=template.counts_per_revolution if template else 2**20,
            **({"max_counts_per_s": template.max_counts_per_s} if template else {}),
        )

    def motor_speed_fraction(self, lab: Lab) -> float:
        """The working speed of this choice over the motor's speed limit."""
        return self.car_speed_m_s / _speed_at_limit_m_s(lab, self)

    def build(self, case: Case, lab: Lab, label: str = "optimized") -> ModelDesign:
        """The model of this choice: the practical design (Eq. 14) at this car speed, in
        the case's band loop (:func:`model_system`)."""
        material, motor = lab.material(self.material), lab.motor(self.motor)
        band = Band(
            width_m=self.band_width_m,
            thickness_m=self.band_thickness_m,
            youngs_modulus_Pa=material.youngs_modulus_Pa,
        )
        drive = self.drive(case, lab)
        elevator = practical_design(
            case.prototype,
            linear_density_kg_m=band.linear_density_kg_m(material.density_kg_m3),
            bending_stiffness_N_m2=band.bending_stiffness_N_m2,
            initial_length_m=self.initial_length_m,
            max_velocity_m_s=self.car_speed_m_s,
            car_mass_kg=self.car_mass_kg,
            gravity_sign=case.model.elevator.gravity_sign,
        )
        system = model_system(case, elevator, drive=drive, band=band)
        return ModelDesign(label, system, material, motor)

    @property
    def hardware(self) -> tuple:
        """Everything but the speed: what is built."""
        return dataclasses.astuple(self)[:-1]

    def at_speed(self, car_speed_m_s: float) -> DesignChoice:
        return dataclasses.replace(self, car_speed_m_s=float(car_speed_m_s))


def _speed_at_limit_m_s(lab: Lab, choice: DesignChoice) -> float:
    """The car speed of ``choice``'s motor at its speed limit on its gear and pulley."""
    motor = lab.motor(choice.motor)
    return motor.speed_limit_rpm / 60.0 / choice.gear_ratio * math.pi * choice.pulley_diameter_m


def fully_scaled_speed_m_s(case: Case, initial_length_m: float) -> float:
    """The car speed of the fully scaled model (Eqs. 11-13) at this l0: v_p √(l0m/l0p),
    the speed whose T0 (Eq. 14) gives the prototype's |Π8| for any band."""
    p = case.prototype.elevator
    return p.max_velocity_m_s * math.sqrt(initial_length_m / p.initial_length_m)


def speed_range_m_s(case: Case, lab: Lab, choice: DesignChoice) -> tuple[float, float]:
    """The slowest and fastest car speed of ``choice``'s hardware: the lab's working-speed
    range on its pulley and gear, the slowest no lower than :func:`fully_scaled_speed_m_s`
    (nor above the fastest)."""
    lo, hi = (f * _speed_at_limit_m_s(lab, choice) for f in lab.motor_speed_range)
    return min(max(lo, fully_scaled_speed_m_s(case, choice.initial_length_m)), hi), hi


def _speeds(case: Case, lab: Lab, choice: DesignChoice, samples: int) -> list[float]:
    """The car speeds a set of hardware is screened at, fastest first."""
    if not lab.continuous_speed:
        return [f * _speed_at_limit_m_s(lab, choice) for f in lab.motor_speed_fractions]
    lo, hi = speed_range_m_s(case, lab, choice)
    if samples == 1 or hi <= lo * (1 + 1e-9):
        return [hi]
    return [float(v) for v in np.geomspace(hi, lo, samples)]


def hardware(lab: Lab) -> list[DesignChoice]:
    """Every combination of the lab's lists, at no speed yet (0)."""
    return [
        DesignChoice(*c, 0.0)
        for c in itertools.product(
            [m.name for m in lab.materials],
            lab.band_widths_m,
            lab.band_thicknesses_m,
            lab.initial_lengths_m,
            lab.car_masses_kg,
            lab.pulley_diameters_m,
            lab.gear_ratios,
            [m.name for m in lab.motors],
        )
    ]


def choices(case: Case, lab: Lab, speed_samples: int = SPEED_SAMPLES) -> list[DesignChoice]:
    """Every combination of the lab's lists at each of its speeds."""
    return [h.at_speed(v) for h in hardware(lab) for v in _speeds(case, lab, h, speed_samples)]


def _screen(
    case: Case, lab: Lab, choice: DesignChoice, quintic: PiecewiseProfile
) -> tuple[ModelDesign, list[Check]]:
    design = choice.build(case, lab)
    system = design.system
    peak = quintic.peak_velocity_m_s * Similarity.between(case.prototype, system).ratio("velocity")
    profile = design_profile(case, system, quintic)
    return design, check_design(case, design, lab, profile, peak_velocity_m_s=peak)


Screened = list[tuple[DesignChoice, ModelDesign, list[Check]]]


def screen(case: Case, lab: Lab, speed_samples: int = SPEED_SAMPLES) -> tuple[Screened, Screened]:
    """Every choice of the lab (:func:`choices`) built and checked under its Eq. (51)
    quintic: those that pass every check and those that do not."""
    quintic = quintic_for(case.prototype.elevator)
    feasible: Screened = []
    failing: Screened = []
    for choice in choices(case, lab, speed_samples):
        design, checks = _screen(case, lab, choice, quintic)
        (feasible if all(c.ok for c in checks) else failing).append((choice, design, checks))
    return feasible, failing


def feasible_speed(
    case: Case,
    lab: Lab,
    choice: DesignChoice,
    towards_m_s: float,
    *,
    rtol: float = 1e-3,
    quintic: PiecewiseProfile | None = None,
) -> float:
    """The speed nearest ``towards_m_s`` between it and ``choice``'s (which passes every
    check) at which the design still passes every check, by bisection: ``towards_m_s``
    itself when it passes."""
    quintic = quintic or quintic_for(case.prototype.elevator)

    def ok(v: float) -> bool:
        return all(c.ok for c in _screen(case, lab, choice.at_speed(v), quintic)[1])

    if ok(towards_m_s):
        return towards_m_s
    return boundary(ok, towards_m_s, choice.car_speed_m_s, rtol)


def boundary(passes: Callable[[float], bool], fails: float, good: float, rtol: float) -> float:
    """By bisection in log, the value next to the boundary between ``fails`` (where
    ``passes`` does not hold) and ``good`` (where it does), on the passing side, to
    ``rtol``."""
    while abs(math.log(good / fails)) > rtol:
        middle = math.sqrt(fails * good)
        if passes(middle):
            good = middle
        else:
            fails = middle
    return good


def distance_to_feasible(checks: list[Check]) -> tuple[int, float]:
    """How far a design is from feasible: its failing checks, then the sum of how far each
    is beyond its limit (ratio in log; a slack band by its least tension)."""
    far = 0.0
    for c in checks:
        if c.ok:
            continue
        if not math.isfinite(c.value):
            far += 10.0
        elif c.value > 0 and c.limit > 0:
            far += abs(math.log(c.value / c.limit))
        else:
            far += 1.0 + abs(c.value - c.limit)
    return sum(not c.ok for c in checks), far


@dataclass(frozen=True)
class Scoring:
    """One call of the fan-out: a design's system scored on ``names`` against the
    references (plain data: the responses travel without their CasADi models)."""

    case: Case
    system: System
    names: tuple[str, ...]
    references: dict[str, Any]
    setting: Setting
    label: str


def score_design(task: Scoring) -> dict[str, dict[str, Any]]:
    """The scores of one design on each objective of the task (run on a worker)."""
    return {
        name: OBJECTIVES[name].score(task.case, task.system, task.references[name], task.setting)
        for name in task.names
    }


@dataclass(frozen=True)
class Scored:
    """A simulated design: its choice (None for a design not from the lab's lists), checks
    and its score on the search's objective (``value``, an error in percent)."""

    choice: DesignChoice | None
    design: ModelDesign
    checks: list[Check]
    score: dict[str, Any]

    @property
    def value(self) -> float:
        return float(self.score["value"])

    @property
    def feasible(self) -> bool:
        return all(c.ok for c in self.checks)


@dataclass(frozen=True)
class _Refining:
    """One call of the refinement: a golden-section search in the car speed of one set of
    hardware between two speeds that pass every check."""

    case: Case
    lab: Lab
    choice: DesignChoice
    bracket_m_s: tuple[float, float]
    steps: int
    name: str
    reference: dict[str, Any]
    setting: Setting
    label: str


GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0


def refine_speed(task: _Refining) -> list[tuple[DesignChoice, list[Check], dict[str, Any]]]:
    """The designs a golden-section search in log speed over the bracket evaluates (run on
    a worker): each with its checks and its score."""
    case, lab = task.case, task.lab
    quintic = quintic_for(case.prototype.elevator)
    target = OBJECTIVES[task.name]
    out = []

    def value(log_v: float) -> float:
        choice = task.choice.at_speed(math.exp(log_v))
        design, checks = _screen(case, lab, choice, quintic)
        if not all(c.ok for c in checks):
            return math.inf
        score = target.score(case, design.system, task.reference, task.setting)
        out.append((choice, checks, score))
        return float(score["value"])

    a, b = (math.log(v) for v in task.bracket_m_s)
    c, d = b - GOLDEN * (b - a), a + GOLDEN * (b - a)
    fc, fd = value(c), value(d)
    for _ in range(task.steps - 2):
        if fc <= fd:
            b, d, fd = d, c, fc
            c = b - GOLDEN * (b - a)
            fc = value(c)
        else:
            a, c, fc = c, d, fd
            d = a + GOLDEN * (b - a)
            fd = value(d)
    return out


@dataclass(frozen=True)
class SearchResult:
    """The best feasible design and how the search went.

    ``closest``: the screened designs that fail fewest checks when none passes them all;
    ``nearest``: the smallest changes that would make one feasible
    (:class:`analysis.design.changes.Change`), each with its score in ``nearest_scores``;
    ``failed``: the simulations that failed, with their error; ``others``: the scores (or
    the error) of the extra designs on every objective; ``cross``: the best design's
    scores on every objective."""

    objective: str
    best: Scored | None
    screened: int
    feasible: int
    simulated: list[Scored]
    closest: list[tuple[DesignChoice, list[Check]]]
    modes: int
    basis: str
    wall_time_s: float
    screening_time_s: float
    references: dict[str, Any] = dataclasses.field(default_factory=dict)
    failed: list[tuple[DesignChoice, str]] = dataclasses.field(default_factory=list)
    others: dict[str, dict[str, Any] | str] = dataclasses.field(default_factory=dict)
    nearest: list[Any] = dataclasses.field(default_factory=list)
    nearest_scores: list[dict[str, Any] | str | None] = dataclasses.field(default_factory=list)
    cross: dict[str, dict[str, Any]] = dataclasses.field(default_factory=dict)
    speed_samples: int = SPEED_SAMPLES
    refined: int = 0

    @property
    def prototype(self) -> SimulationResult | None:
        """The prototype's run under the quintic, when the search made one."""
        return (self.references.get("epsilon") or {}).get("prototype")


def _label(choice: DesignChoice) -> str:
    return (
        f"{choice.material} {choice.band_width_m * 1e3:.4g}x{choice.band_thickness_m * 1e3:.3g} "
        f"mm, l0 {choice.initial_length_m:g} m, car {choice.car_mass_kg:g} kg, "
        f"{choice.pulley_diameter_m * 1e3:.4g} mm"
        + (f" x{choice.gear_ratio:g}" if choice.gear_ratio != 1 else "")
        + f", {choice.car_speed_m_s:.4g} m/s"
    )


def _count(key: str, value: object, least: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < least:
        raise ParameterError(key, value, f"must be a whole number >= {least}")
    return value


def _brackets(
    case: Case,
    lab: Lab,
    best: list[Scored],
    speed_samples: int,
    quintic: PiecewiseProfile,
) -> list[tuple[DesignChoice, tuple[float, float]]]:
    """For each scored design, the speeds between its neighbouring samples that pass every
    check (bisected where a neighbour fails)."""
    out = []
    for s in best:
        choice = s.choice
        speeds = _speeds(case, lab, choice, speed_samples)
        k = int(np.argmin([abs(math.log(v / choice.car_speed_m_s)) for v in speeds]))
        ends = []
        for j in (k - 1, k + 1):
            if 0 <= j < len(speeds):
                ends.append(feasible_speed(case, lab, choice, speeds[j], quintic=quintic))
            else:
                ends.append(choice.car_speed_m_s)
        lo, hi = min(ends), max(ends)
        if hi > lo * (1 + 1e-6):
            out.append((choice, (lo, hi)))
    return out


def optimize_design(
    case: Case,
    lab: Lab,
    *,
    objective_name: str = "epsilon",
    profile: PiecewiseProfile | None = None,
    modes: int = SEARCH_MODES,
    basis: str = SEARCH_BASIS,
    max_simulations: int = 200,
    speed_samples: int = SPEED_SAMPLES,
    refined: int = REFINED,
    refine_steps: int = REFINE_STEPS,
    prototype: SimulationResult | None = None,
    references: Mapping[str, Any] | None = None,
    others: Mapping[str, System] | None = None,
    cross: bool = True,
    nearest: bool = True,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: Callable[[str], None] | None = None,
) -> SearchResult:
    """Screen every choice of ``lab`` by the checks, simulate the feasible ones (at most
    ``max_simulations`` in all, evenly spaced over them, the last ``refined`` x
    ``refine_steps`` of them refining the best in speed) and return the one with the
    smallest error of the objective ``objective_name`` (:data:`OBJECTIVES`; ``profile``
    is ``gain``'s optimal profile, default the comfortable optimum).

    The simulations run through :func:`~analysis.sweeps.fanout.fan_out`: ``workers`` processes
    of an embedded cluster (default one per core; 0: one after another in this process)
    or the cluster of ``scheduler``; ``progress`` gets a line per design. ``others``
    (name -> system) are scored on every objective in the same fan-out against the same
    references; with ``cross`` the best design is too. ``prototype``: the prototype's
    quintic run, when there is one (on the search's basis and n); ``references``: those of
    :func:`~analysis.design.objectives.prepare` for this ``modes``, ``basis`` and
    ``profile``, when they are computed already. With ``nearest``, when no
    design is feasible, the smallest changes that make one so, each scored."""
    from hoistcable.analysis.design.changes import nearest_feasible

    target = objective(objective_name)
    _count("max_simulations", max_simulations, 1)
    _count("speed_samples", speed_samples, 1)
    _count("refined", refined, 0)
    _count("refine_steps", refine_steps, 2)
    setting = Setting(modes, basis, profile)
    started = time.perf_counter()
    quintic = quintic_for(case.prototype.elevator)
    feasible, failing = screen(case, lab, speed_samples)
    screened = len(feasible) + len(failing)
    changes = [] if feasible or not nearest else nearest_feasible(case, lab, failing)
    screening = time.perf_counter() - started
    if not lab.continuous_speed:
        refined = 0
    refined = min(refined, max_simulations // 2 // refine_steps)  # half the budget at most
    refine_budget = refined * refine_steps
    step = math.ceil(len(feasible) / (max_simulations - refine_budget)) if feasible else 1
    selected = feasible[::step]
    others = dict(others or {})
    runnable: list[Any] = []  # the changed designs, each once (a lab's change keeps it)
    for change in changes:
        if change.feasible and all(change.design.system != c.design.system for c in runnable):
            runnable.append(change)
    names = tuple(OBJECTIVES) if cross else (target.name,)
    if selected or others or runnable:
        references = prepare(case, names, setting, prototype=prototype, known=references)
    else:
        references = {}
    tasks = [
        Scoring(case, d.system, (target.name,), references, setting, _label(c))
        for c, d, _ in selected
    ]
    tasks += [
        Scoring(case, c.design.system, (target.name,), references, setting, f"change {c.text}")
        for c in runnable
    ]
    tasks += [
        Scoring(case, sys, names, references, setting, f"{name} (reference)")
        for name, sys in others.items()
    ]

    def run(function: Callable[[Any], Any], items: list) -> list:
        return fan_out(
            function,
            items,
            workers=workers,
            scheduler=scheduler,
            progress=progress,
            label=lambda task: task.label,
        )

    outcomes = run(score_design, tasks)
    scored, failures = [], []
    for (choice, design, checks), outcome in zip(selected, outcomes, strict=False):
        if outcome.ok:
            scored.append(Scored(choice, design, checks, outcome.value[target.name]))
        else:
            failures.append((choice, outcome.error))
    rest = outcomes[len(selected) :]
    simulated = {}
    for change, outcome in zip(runnable, rest, strict=False):
        simulated[id(change)] = (
            outcome.value[target.name] if outcome.ok else f"not simulated: {outcome.error}"
        )
    rest = rest[len(runnable) :]
    nearest_scores: list[dict[str, Any] | str | None] = []
    for change in changes:
        same = next((c for c in runnable if c.design.system == change.design.system), None)
        nearest_scores.append(simulated[id(same)] if change.feasible and same else None)
    extra = {
        name: outcome.value if outcome.ok else f"not simulated: {outcome.error}"
        for name, outcome in zip(others, rest, strict=True)
    }
    refinements = 0
    if scored and refined:
        tops: list[Scored] = []
        for s in sorted(scored, key=lambda s: s.value):
            if all(s.choice.hardware != t.choice.hardware for t in tops):
                tops.append(s)
            if len(tops) == refined:
                break
        work = [
            _Refining(
                case,
                lab,
                choice,
                bracket,
                refine_steps,
                target.name,
                references[target.name],
                setting,
                f"refine {_label(choice)}",
            )
            for choice, bracket in _brackets(case, lab, tops, speed_samples, quintic)
        ]
        for task, outcome in zip(work, run(refine_speed, work), strict=True):
            if not outcome.ok:
                failures.append((task.choice, outcome.error))
                continue
            for choice, checks, score in outcome.value:
                scored.append(Scored(choice, choice.build(case, lab), checks, score))
                refinements += 1
    best = min(scored, key=lambda s: s.value) if scored else None
    everything: dict[str, dict[str, Any]] = {}
    if best is not None and cross:
        everything = {target.name: best.score}
        missing = tuple(n for n in names if n != target.name)
        task = Scoring(case, best.design.system, missing, references, setting, "best")
        everything.update(score_design(task))
    ranked = sorted(failing, key=lambda item: distance_to_feasible(item[2]))
    closest = [] if feasible else [(c, checks) for c, _, checks in ranked[:3]]
    return SearchResult(
        objective=target.name,
        best=best,
        screened=screened,
        feasible=len(feasible),
        simulated=scored,
        closest=closest,
        modes=modes,
        basis=basis,
        wall_time_s=time.perf_counter() - started,
        screening_time_s=screening,
        references=references,
        failed=failures,
        others=extra,
        nearest=changes,
        nearest_scores=nearest_scores,
        cross=everything,
        speed_samples=speed_samples,
        refined=refinements,
    )


# How each unmatched group is set to the prototype's alone, changing one parameter that
# enters no other group: Π7 by EI, Π8 by g and e, Π9 by m_e.
def _matched(elevator: Elevator, group: str, target: float) -> Elevator:
    e = elevator
    if group == "Pi7":
        return dataclasses.replace(
            e, bending_stiffness_N_m2=target * e.nominal_tension_N * e.initial_length_m**2
        )
    if group == "Pi8":
        g = abs(target) * e.nominal_tension_N / (e.initial_length_m * e.linear_density_kg_m)
        return dataclasses.replace(e, gravity_m_s2=g, gravity_sign=1 if target > 0 else -1)
    return dataclasses.replace(e, car_mass_kg=target * e.initial_length_m * e.linear_density_kg_m)


def not_runnable(case: Case, design: ModelDesign, lab: Lab) -> str:
    """Why the response of ``design`` would mean nothing (its band goes slack, or the
    observed particle leaves the band), or '' when it can be simulated."""
    failed = [
        c.name
        for c in check_design(case, design, lab)
        if c.name in ("band_in_tension", "final_band_length") and not c.ok
    ]
    return f"not simulated: fails {', '.join(failed)}" if failed else ""


def mismatch_study(
    case: Case,
    scored: Scored,
    references: dict[str, Any],
    lab: Lab,
    *,
    name: str = "epsilon",
    setting: Setting,
) -> list[dict[str, Any]]:
    """One at a time, the objective ``name`` with each unmatched group of Π7-Π9 set to
    the prototype's value by one parameter (a thought experiment; Π8's g also sets the
    weights in the band loop): the group whose matching lowers the error most is the
    mismatch that costs most. A negative reduction says the mismatch of that group offsets
    another's; a thought experiment whose band would go slack is not simulated (``note``
    says so)."""
    system = scored.design.system
    target = OBJECTIVES[name]
    rows = []
    p = characteristic_pi_groups(case.prototype)
    for row in compare_pi_groups(case.prototype, system):
        if row.matched or row.name not in ("Pi7", "Pi8", "Pi9"):
            continue
        changed = dataclasses.replace(
            system, elevator=_matched(system.elevator, row.name, p[row.name])
        )
        note = not_runnable(case, dataclasses.replace(scored.design, system=changed), lab)
        error = (
            None if note else float(target.score(case, changed, references[name], setting)["value"])
        )
        rows.append(
            {
                "group": row.name,
                "design": row.model,
                "prototype": row.prototype,
                "error_percent_if_matched": error,
                "error_reduction_percent": None if error is None else scored.value - error,
                "note": note,
            }
        )
    return sorted(  # the costliest first, the experiments not simulated last
        rows,
        key=lambda r: (
            math.inf if r["error_reduction_percent"] is None else -r["error_reduction_percent"]
        ),
    )

"""One study of a case: every expensive result (a simulation of prototype and model, an
optimal profile, a design search, the reproduction table) computed once, by its full key,
and kept, so that the report's sections, which read them in any order, never compute a
result twice.

A key holds everything that changes the result: the kind of result, the profile (its
regions' coefficients), the number of trial functions n, the basis, the output grid, the
tolerances and, for an optimum, every option of the NLP. The case is the study's own.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Hashable
from dataclasses import dataclass, field, fields
from typing import Any, TypeVar

import numpy as np

from hoistcable.analysis.studies.comparison import (
    Comparison,
    compare_with_prototype_result,
    simulate_prototype,
)
from hoistcable.analysis.studies.convergence import convergence_table, point_of
from hoistcable.analysis.studies.profile_report import COMFORT_JERK_M_S3, quintic_label
from hoistcable.analysis.sweeps.fanout import fan_out_values, format_duration
from hoistcable.planning.catalog import named_profile
from hoistcable.planning.metrics import ride_metrics
from hoistcable.planning.optimal import COMFORT, OptimalResult, OptimizationError, optimize_profile
from hoistcable.planning.profile import PiecewiseProfile, PlannedFor
from hoistcable.planning.quintic import PAPER_BETA, quintic_for
from hoistcable.planning.ruckig_trajectory import plan_ruckig
from hoistcable.planning.scaled import to_model
from hoistcable.planning.structured import STRUCTURED_MAX_JERK_M_S3, optimize_structured
from hoistcable.planning.yardstick import residual_energy
from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.lab import Lab
from hoistcable.symbolic.parameters import Case, System
from hoistcable.symbolic.simulation import SimulationResult

__all__ = [
    "JERK_MULTIPLES",
    "Study",
    "StudySettings",
    "front_durations_s",
    "front_jerks_m_s3",
    "profile_key",
]

T = TypeVar("T")

# ruckig's jerk limits as multiples of the quintic's peak jerk (for the paper's prototype,
# 0.84375 m/s³: 0.42 to 2.5 m/s³, the passenger-comfort range of Sec. 1 included)
JERK_MULTIPLES = (0.5, 0.7, 1.0, 1.4, 1.8, 3.0)


def front_jerks_m_s3(system: System) -> tuple[float, ...]:
    """ruckig's jerk limits of the front: :data:`JERK_MULTIPLES` of the case's own quintic
    peak jerk."""
    peak = quintic_for(system.elevator).peak_jerk_m_s3
    return tuple(float(m * peak) for m in JERK_MULTIPLES)


def front_durations_s(system: System, points: int = 5) -> list[float]:
    """Flight times of the optima on a front: ``points`` from 1 % above ruckig's minimum
    at the quintic's limits up to 1.1 times the quintic's own T, and that T."""
    e = system.elevator
    quintic = quintic_for(e)
    fastest = plan_ruckig(
        e.travel_m, e.max_velocity_m_s, e.max_acceleration_m_s2, quintic.peak_jerk_m_s3
    ).duration_s
    # ruckig's minimum itself is bang-bang in jerk, which no finite grid of jerk steps
    # meets exactly (ruckig's own front has that point): start 1 % above it
    sweep = np.round(np.linspace(1.01 * fastest, 1.1 * quintic.duration_s, points), 2)
    return sorted({*(float(x) for x in sweep), quintic.duration_s})


@dataclass(frozen=True)
class StudySettings:
    """How much a study computes. Fig. 6, the ε rows and the convergence table are the
    paper's: its clamped basis at ``modes`` with ``intervals`` output intervals. Every study
    past the paper (the optima, the front, the basis convergence, the design search, sway,
    shaping) runs on the converged ``basis`` at ``basis_modes``; ``full`` adds the long
    studies that the three-minute report leaves out."""

    modes: int = 30
    intervals: int = 1000
    convergence_modes: tuple[int, ...] = (10, 20, 30, 40, 60)
    basis: str = "layered"
    basis_modes: int = 18
    basis_convergence_modes: tuple[int, ...] = (8, 12, 16, 20, 26)
    front_betas: tuple[float, ...] = (0.05, 0.1, 1 / 6, 0.25, 0.35, 0.5)
    front_jerks_m_s3: tuple[float, ...] | None = None  # default: multiples of the quintic's
    front_durations_s: tuple[float, ...] | None = None  # default: around the quintic's T
    export_modes: int = 30
    optimal_modes: int = 12
    optimal_intervals: int = 40
    robust_modes: int = 10
    # the robust objective integrates 2n trajectories: on the stiff layered basis one solve
    # took 90 s where the clamped basis at n = 10 takes a few
    robust_basis: str = "clamped"
    design_simulations: int = 30  # feasible designs simulated by the search; 0: no search
    design_modes: int | None = None  # the search's own default (layered n = 10)
    workers: int = 2  # processes for the optima (fan_out); below 2, all in this process
    full: bool = False
    extra_profiles: dict[str, PiecewiseProfile] = field(default_factory=dict)

    @classmethod
    def full_run(cls, **changes: Any) -> StudySettings:
        """The long studies too: the convergence table to n = 100 and 150, the design
        search over 200 designs, the free (uncomfortable) optimum on the front."""
        values = {
            "convergence_modes": (10, 20, 30, 40, 60, 100, 150),
            "basis_convergence_modes": (8, 12, 16, 20, 26, 34, 44),
            "design_simulations": 200,
            "full": True,
        }
        return cls(**{**values, **changes})

    def as_dict(self) -> dict[str, Any]:
        return {f.name: getattr(self, f.name) for f in fields(self) if f.name != "extra_profiles"}


def profile_key(profile: PiecewiseProfile) -> tuple:
    """A profile by its content: its breakpoints and every region's coefficients."""
    return (
        tuple(float(t) for t in profile.breakpoints_s),
        tuple(float(c) for c in profile.coefficients.ravel()),
    )


class Study:
    """The results of one case, each computed on first request and kept by its key.

    ``computed`` lists the key of every result in the order it was computed: a key that
    appears twice would be a result computed twice. ``progress`` gets one line per result
    computed, with the time elapsed since the study began."""

    def __init__(
        self,
        case: Case,
        settings: StudySettings | None = None,
        *,
        progress: Callable[[str], None] = lambda s: None,
    ) -> None:
        self.case = case
        self.settings = settings or StudySettings()
        self.lab: Lab = case.lab
        self.progress = progress
        self.computed: list[tuple] = []
        self.started = time.perf_counter()
        self._memo: dict[Hashable, Any] = {}

    def elapsed_s(self) -> float:
        return time.perf_counter() - self.started

    def result(self, key: tuple, compute: Callable[[], T], what: str = "") -> T:
        """The result of ``key``, computed by ``compute()`` on first request."""
        if key in self._memo:
            return self._memo[key]
        if what:
            self.progress(f"[{format_duration(self.elapsed_s())}] {what} ...")
        value = compute()
        self._memo[key] = value
        self.computed.append(key)
        return value

    # -- profiles ------------------------------------------------------------------------

    def prototype_profiles(self) -> dict[str, PiecewiseProfile]:
        """The profiles of the report: the quintic of Table 5, ruckig at its jerk and at a
        comfortable jerk, the comfortable optimum and the structured optimum at the
        quintic's T (both on the converged basis), and the settings' extra profiles."""

        def compute() -> dict[str, PiecewiseProfile]:
            quintic = quintic_for(self.case.prototype.elevator, PAPER_BETA)
            v, a = quintic.peak_velocity_m_s, quintic.peak_acceleration_m_s2
            out = {
                quintic_label(self.case): quintic,
                "ruckig, quintic's jerk": plan_ruckig(
                    quintic.travel_m, v, a, quintic.peak_jerk_m_s3
                ),
                f"ruckig, {COMFORT_JERK_M_S3:g} m/s³": plan_ruckig(
                    quintic.travel_m, v, a, COMFORT_JERK_M_S3
                ),
            }
            s = self.settings
            out[f"comfortable optimum, {s.basis} n = {s.optimal_modes}"] = self.optimum().profile
            out[f"structured optimum, {s.basis} n = {s.optimal_modes}"] = self.structured().profile
            out.update(s.extra_profiles)
            return out

        return self.result(("prototype profiles",), compute)

    def model_profile(self, profile: PiecewiseProfile) -> PiecewiseProfile:
        """The model's profile of a prototype profile, by the case's one scaling (Eq. 51,
        :func:`planning.scaled.to_model`), recorded as planned for the model at the model's
        |v|, |a| limits and its own peak jerk (what a saved file of it says)."""
        model = to_model(self.case, profile)
        return model.planned(PlannedFor.of(self.case.model, model.peak_jerk_m_s3))

    # -- simulations ---------------------------------------------------------------------

    def prototype_response(
        self,
        profile: PiecewiseProfile,
        *,
        modes: int,
        basis: str,
        intervals: int | None = None,
        rtol: float = 1e-8,
        method: str | None = None,
    ) -> SimulationResult:
        """The prototype's response under ``profile`` (its flight), from Eq. (62), by
        ``method`` (default the basis's)."""
        intervals = intervals or self.settings.intervals
        key = ("prototype", profile_key(profile), modes, basis, intervals, rtol, method)
        return self.result(
            key,
            lambda: simulate_prototype(
                self.case,
                modes=modes,
                intervals=intervals,
                prototype_profile=profile,
                rtol=rtol,
                basis=basis,
                method=method,
            ),
            f"prototype response, {basis} n = {modes}" + (f", {method}" if method else ""),
        )

    def comparison(
        self,
        profile: PiecewiseProfile,
        *,
        modes: int,
        basis: str,
        intervals: int | None = None,
        rtol: float = 1e-8,
        method: str | None = None,
    ) -> Comparison:
        """Fig. 6 for ``profile``: the prototype under it and the model under its Eq. (51)
        image, compared by Eq. (64), both by ``method`` (default the basis's)."""
        intervals = intervals or self.settings.intervals
        prototype = self.prototype_response(
            profile, modes=modes, basis=basis, intervals=intervals, rtol=rtol, method=method
        )
        key = ("comparison", profile_key(profile), modes, basis, intervals, rtol, method)
        return self.result(
            key,
            lambda: compare_with_prototype_result(
                self.case,
                prototype,
                modes=modes,
                model_profile=self.model_profile(profile),
                rtol=rtol,
                model_method=method,
            ),
            f"model response, {basis} n = {modes}" + (f", {method}" if method else ""),
        )

    def quintic_comparison(
        self, modes: int, basis: str = "clamped", method: str | None = None
    ) -> Comparison:
        """Fig. 6 as printed (the quintic of Table 5, the model under the Table 6 profile)."""
        quintic = named_profile(self.case, "quintic", "prototype")
        return self.comparison(quintic, modes=modes, basis=basis, method=method)

    def convergence(
        self, basis: str, modes: tuple[int, ...], method: str | None = None
    ) -> dict[str, Any]:
        """The convergence table of Fig. 6 in n for ``basis`` by ``method`` (default the
        basis's), against its largest n."""
        return convergence_table(
            [point_of(self.quintic_comparison(n, basis, method)) for n in sorted(modes)]
        )

    # -- optima --------------------------------------------------------------------------

    def _optimum_task(self, solver: str, options: dict[str, Any]) -> dict[str, Any]:
        """The full options of an optimum: the settings' defaults, the quintic's T, and for
        the unstructured NLP the comfort constraints unless ``comfort`` is given."""
        s = self.settings
        full = {
            "modes": s.optimal_modes,
            "basis": s.basis,
            "intervals": s.optimal_intervals,
            "duration_s": quintic_for(self.case.prototype.elevator).duration_s,
            # feasible solves take 30-100 iterations; the cap keeps a hopeless T short
            "max_iter": 200,
            **(
                {"comfort": COMFORT}
                if solver == "optimum"
                else {"max_jerk_m_s3": STRUCTURED_MAX_JERK_M_S3}
            ),
            **options,
        }
        return {"solver": solver, "system": self.case.prototype, "options": full}

    @staticmethod
    def _optimum_key(task: dict[str, Any]) -> tuple:
        return (task["solver"], *sorted((k, repr(v)) for k, v in task["options"].items()))

    def _solved(self, task: dict[str, Any]) -> OptimalResult:
        o = task["options"]
        label = f"{task['solver']} (T = {o['duration_s']:.4g} s, {o['basis']} n = {o['modes']}"
        if task["solver"] == "optimum":
            label += f", {o.get('objective', 'final-energy')}, comfort "
            label += "on" if o["comfort"] else "off"
        outcome = self.result(self._optimum_key(task), lambda: _solve(task), label + ")")
        return outcome.raise_for_status()

    def optimum(self, **options: Any) -> OptimalResult:
        """An optimal profile of the prototype (:func:`optimize_profile`): by default the
        comfortable E(T) optimum at the quintic's T on the converged basis. A solve that
        IPOPT does not report as successful raises OptimizationError, its ``result`` the
        best iterate (kept: asked again, it raises again without solving)."""
        return self._solved(self._optimum_task("optimum", options))

    def structured(self, **options: Any) -> OptimalResult:
        """The structured optimum (the seven-region family's parameters as the decision
        variables, :func:`optimize_structured`) on the converged basis, under
        :data:`STRUCTURED_MAX_JERK_M_S3` unless ``max_jerk_m_s3`` is given."""
        return self._solved(self._optimum_task("structured", options))

    def prefetch(self, requests: list[tuple[str, dict[str, Any]]]) -> None:
        """Solve the optima ``(solver, options)`` not yet known in parallel through
        :func:`analysis.sweeps.fanout.fan_out` (``settings.workers`` processes; below 2, nothing
        is done here and each is solved when first asked for)."""
        if self.settings.workers < 2:
            return
        tasks = [self._optimum_task(solver, options) for solver, options in requests]
        missing = {self._optimum_key(t): t for t in tasks if self._optimum_key(t) not in self._memo}
        if not missing:
            return
        self.progress(
            f"[{format_duration(self.elapsed_s())}] {len(missing)} optimal profiles on "
            f"{self.settings.workers} workers ..."
        )
        values = fan_out_values(
            _solve,
            list(missing.values()),
            workers=self.settings.workers,
            progress=self.progress,
            label=lambda t: f"{t['solver']} T = {t['options']['duration_s']:.4g} s",
        )
        for key, value in zip(missing, values, strict=True):
            self._memo[key] = value
            self.computed.append(key)

    def front_requests(self) -> list[tuple[str, dict[str, Any]]]:
        """The front's optima at each flight time: comfortable, structured and, with
        ``full``, the free one."""
        out: list[tuple[str, dict[str, Any]]] = []
        for T in self.front_durations():
            out += [("optimum", {"duration_s": T}), ("structured", {"duration_s": T})]
            if self.settings.full:
                out.append(("optimum", {"duration_s": T, "comfort": None}))
        return out

    def robustness_requests(self) -> list[tuple[str, dict[str, Any]]]:
        """The optima of the robustness section: the E(T) and the robust optimum."""
        s = self.settings
        return [
            (
                "optimum",
                {
                    "objective": objective,
                    "modes": s.robust_modes,
                    "basis": s.robust_basis,
                    "robust_metrics": True,
                },
            )
            for objective in ("final-energy", "robust")
        ]

    def optima_requests(self) -> list[tuple[str, dict[str, Any]]]:
        """Every optimum the report asks for: the front's (:meth:`front_requests`) and the
        robustness section's two."""
        return self.front_requests() + self.robustness_requests()

    # -- the front and the robustness of the optima ------------------------------------

    def front_durations(self) -> list[float]:
        """The optima's flight times on the front: the settings' or three around the
        case's own quintic's T, that T among them."""
        s = self.settings
        if s.front_durations_s:
            return [float(T) for T in s.front_durations_s]
        return front_durations_s(self.case.prototype, 2)

    def residual_energy_J(self, profile: PiecewiseProfile) -> float:
        """E(T) of the prototype under ``profile`` on the converged basis, by the one
        yardstick (:func:`planning.yardstick.residual_energy`): that of every point of the
        front."""
        s = self.settings
        return self.result(
            ("residual energy", profile_key(profile), s.basis_modes, s.basis),
            lambda: residual_energy(
                CableModel(self.case.prototype, s.basis_modes, s.basis), profile
            ),
            f"residual energy, {s.basis} n = {s.basis_modes}",
        )

    def front(self, *, alone: bool = False) -> dict[str, Any]:
        """Flight time against residual vibration: the quintic over β, ruckig over its jerk
        limit, and at each flight time of the sweep the comfortable optimum and the
        structured optimum (with ``full``, also the free optimum), each with its E(T) on
        the converged basis and its cruise's peak-to-peak acceleration. The optima are
        solved in parallel (:meth:`prefetch`), with the report's other optima
        (:meth:`optima_requests`) unless ``alone``."""
        s = self.settings
        e = self.case.prototype.elevator
        durations = self.front_durations()
        jerks = s.front_jerks_m_s3 or front_jerks_m_s3(self.case.prototype)
        points: list[dict[str, Any]] = []

        def add(kind: str, parameter: float, profile: PiecewiseProfile | None, note=""):
            energy = None if profile is None else self.residual_energy_J(profile)
            ride = None if profile is None else ride_metrics(profile).ride_quality
            points.append(
                {
                    "kind": kind,
                    "parameter": parameter,
                    "flight_time_s": parameter if profile is None else profile.duration_s,
                    "residual_energy_J": energy,
                    "cruise_peak_to_peak_m_s2": None
                    if ride is None
                    else ride.cruise_peak_to_peak_m_s2,
                    "note": note,
                }
            )

        for beta in s.front_betas:
            add("quintic", beta, quintic_for(e, beta))
        for jerk in jerks:
            add(
                "ruckig",
                jerk,
                plan_ruckig(e.travel_m, e.max_velocity_m_s, e.max_acceleration_m_s2, jerk),
            )
        kinds = [("comfortable optimum", self.optimum, {})]
        kinds.append(("structured optimum", self.structured, {}))
        if s.full:
            kinds.append(("optimal", self.optimum, {"comfort": None}))
        self.prefetch(self.front_requests() if alone else self.optima_requests())
        for T in durations:
            for kind, solve, extra in kinds:
                try:
                    result = solve(duration_s=T, **extra)
                except OptimizationError as error:
                    add(kind, float(T), None, f"not solved: {error}")
                else:
                    add(kind, float(T), result.profile)
        note = (
            "The free (uncomfortable) optimum is on the front of 'hoistcable run --full' and "
            "of 'hoistcable tradeoff --full'."
            if not s.full
            else ""
        )
        return {
            "points": points,
            "basis": s.basis,
            "modes": s.basis_modes,
            "nlp_modes": s.optimal_modes,
            "intervals": s.optimal_intervals,
            "optima_note": note,
        }

    def robustness(self) -> dict[str, Any]:
        """The comfortable E(T) optimum and the comfortable robust optimum at
        ``robust_modes``, with their mean and worst-case amplification of the energy over
        all initial states (objective ``robust``)."""
        s = self.settings
        out: dict[str, Any] = {"basis": s.robust_basis, "modes": s.robust_modes}
        self.prefetch(self.optima_requests())
        for objective in ("final-energy", "robust"):
            r = self.optimum(
                objective=objective,
                modes=s.robust_modes,
                basis=s.robust_basis,
                robust_metrics=True,
            )
            out[objective] = {
                **r.info["amplification"],
                "residual_energy_nlp_J": r.residual_energy_nlp_J,
                "warm_start_residual_energy_nlp_J": r.quintic_residual_energy_nlp_J,
                "iterations": r.iterations,
                "solve_time_s": r.solve_time_s,
            }
        return out


def _solve(task: dict[str, Any]) -> OptimalResult:
    """One optimum (run in this process or on a worker); a failed solve is its best
    iterate with ``success`` False."""
    solver = optimize_profile if task["solver"] == "optimum" else optimize_structured
    return solver(task["system"], **task["options"])

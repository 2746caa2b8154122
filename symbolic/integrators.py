"""The integrators of :func:`symbolic.simulation.simulate` by name (:data:`METHODS`) and the
right-hand sides CVODES can run (:data:`RIGHT_HAND_SIDES`), in the manner of SciPy's
``solve_ivp`` methods.

A method is a small object that says what it can integrate (a stiff basis, the moving ends
of a swaying building, modal damping), which right-hand sides it runs and which options it
reads, and integrates a :class:`Trip` to an :class:`Integration`: the states on the output
grid, its statistics, a status and a message in its own words. A failure is a value
(status < 0, the states it did not reach NaN), never an exception. A new integrator is one
entry of :data:`METHODS`; the CLI's ``--method`` and ``--backend`` choices are the keys of
the two registries.
"""

from __future__ import annotations

import dataclasses
import functools
import re
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np

from hoistcable.symbolic.bases import STIFF_BASES
from hoistcable.symbolic.cable import (
    END_INPUTS,
    GAUSS_LINEAR_SOLVER,
    CableModel,
    gauss_step_of_coefficients,
)
from hoistcable.symbolic.compiled import compiled
from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.frequencies import pinned_beam_frequencies
from hoistcable.symbolic.gauss import gauss_points
from hoistcable.symbolic.native import cable_rhs

__all__ = [
    "FAILED",
    "METHODS",
    "NOT_FINITE",
    "REACHED_END",
    "RIGHT_HAND_SIDES",
    "Cvodes",
    "Gauss",
    "Integration",
    "Method",
    "ReducedCvodes",
    "ReducedMagnus",
    "RightHandSide",
    "Settings",
    "Trip",
    "default_method",
    "ends_on_grid",
    "full_model_method",
    "gauss_step_s",
    "magnus_step_s",
    "method_for",
    "motion_on_grid",
]

# the status of an Integration, as SciPy's solve_ivp counts it: 0 the end of the grid reached,
# negative a failure
REACHED_END = 0
FAILED = -1  # the integrator stopped (CVODES's error flag)
NOT_FINITE = -2  # it reached the end, but the states are not all finite


def motion_on_grid(motion: ca.Function, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(l, l̇, l̈) of ``motion`` at the times ``t``, three arrays."""
    out = motion.map(t.size)(t.reshape(1, -1))
    return tuple(np.asarray(o).ravel() for o in out)  # type: ignore[return-value]


def _outputs(value: Any) -> list:
    return list(value) if isinstance(value, tuple | list) else [value]


def ends_on_grid(ends: ca.Function, t: np.ndarray) -> np.ndarray:
    """The six end inputs (u_top, u̇_top, ü_top, u_car, u̇_car, ü_car) on a grid, 6 x N."""
    out = ends.map(t.size)(t.reshape(1, -1))
    values = np.vstack([np.asarray(r).reshape(-1, t.size) for r in _outputs(out)])
    if values.shape[0] != len(END_INPUTS):
        raise ParameterError(
            "ends", ends.name(), f"must give the {len(END_INPUTS)} values {', '.join(END_INPUTS)}"
        )
    return values


@dataclass(frozen=True)
class Trip:
    """What a method integrates: the model under ``motion(t) -> (l, l̇, l̈)`` from the state
    ``x0`` at ``grid[0]``, the states wanted at every time of ``grid``, with the lateral
    motion of the two ends ``ends(t)`` (:data:`END_INPUTS`) when it is given."""

    model: CableModel
    motion: ca.Function
    grid: np.ndarray
    x0: np.ndarray
    ends: ca.Function | None = None


@dataclass(frozen=True)
class Settings:
    """The integrators' options; each method reads those it names in ``Method.options``."""

    rtol: float = 1e-8
    atol: float = 1e-10
    iteration: str | None = None
    max_num_steps: int = 1_000_000
    backend: str | None = None
    step_s: float | None = None
    reduced_modes: int | None = None


@dataclass(frozen=True)
class Integration:
    """A method's account of a trip: ``states`` (2n x N+1, NaN where it did not get),
    ``status`` (:data:`REACHED_END`, :data:`FAILED` or :data:`NOT_FINITE`), ``message`` in
    the method's words and its statistics (``stats["method"]`` its key)."""

    states: np.ndarray
    status: int
    message: str
    stats: dict[str, Any] = field(default_factory=dict)
    energy_J: np.ndarray | None = None  # a method's own energy of the states (Eq. 61)


def _finished(method: Method, trip: Trip, states: np.ndarray, stats: dict) -> Integration:
    """The Integration of states that cover the grid: reached the end, or not finite from
    the first time where a state is not."""
    stats["method"] = method.name
    bad = ~np.all(np.isfinite(states), axis=0)
    if bad.any():
        t = float(trip.grid[int(np.argmax(bad))])
        text = f"{method.label}: the {trip.model.name} solution is not finite from t = {t:.6g} s"
        return Integration(states, NOT_FINITE, text, stats)
    return Integration(states, REACHED_END, f"{method.label} reached the end of the grid", stats)


# -- right-hand sides ---------------------------------------------------------------------
def _mx(model: CableModel, motion: ca.Function, ends: ca.Function | None, x, t) -> tuple:
    l, l_dot, l_ddot = motion(t)
    m = ca.vertcat(l, l_dot, l_ddot)
    if ends is None:
        return model.rhs(x, m), "mx"
    return model.rhs_with_ends(x, m, ca.vertcat(*_outputs(ends(t)))), "mx"


def _native(model: CableModel, motion: ca.Function, ends: ca.Function | None, x, t) -> tuple:
    c = ca.vertcat(*model.coefficients(*motion(t)))
    rhs = cable_rhs(model, ca.Function("cable_coefficients", [t], [c]))
    if rhs is None:  # no working C compiler: build_library said so in one line
        return _mx(model, motion, ends, x, t)
    return rhs(t, x), "native"


def _jit(model: CableModel, motion: ca.Function, ends: ca.Function | None, x, t) -> tuple:
    rhs = ca.Function("cable_dae", [x, t], [_mx(model, motion, ends, x, t)[0]], ["x", "t"], ["ode"])
    built = compiled(rhs)
    return built(x, t), "mx" if built is rhs else "jit"


@dataclass(frozen=True)
class RightHandSide:
    """A way to evaluate Eq. (58) for CVODES: ``build(model, motion, ends, x, t)`` gives the
    expression in the symbols x and t and the name of what ran (another right-hand side's
    when it cannot be built here, e.g. without a C compiler, which it then says on
    stderr). ``ends`` and ``damping``: whether it takes the moving ends and modal damping."""

    name: str
    description: str
    ends: bool
    damping: bool
    build: Callable[..., tuple[Any, str]]

    def refusal(self, model: CableModel, ends: ca.Function | None) -> str | None:
        """Why it cannot run this model (None when it can)."""
        if ends is not None and not self.ends:
            return "cannot take the moving ends (ends)"
        if model.damping_ratio and not self.damping:
            return f"holds the undamped Eq. (58) only (damping_ratio = {model.damping_ratio:g})"
        return None


# in the order a method's default is looked for: the first that can run the model
RIGHT_HAND_SIDES: dict[str, RightHandSide] = {
    rhs.name: rhs
    for rhs in (
        RightHandSide(
            "native", "the compiled C kernel; undamped, fixed ends", False, False, _native
        ),
        RightHandSide("mx", "CasADi's virtual machine", True, True, _mx),
        RightHandSide("jit", "all SX, compiled", True, True, _jit),
    )
}


# -- methods ------------------------------------------------------------------------------
class Method:
    """An integrator of :data:`METHODS`. ``stiff``: integrates a stiff basis (the layered,
    whose boundary-layer modes are far faster than the step) at a step set by its low
    modes; ``ends``, ``damping``: takes the moving ends, modal damping; ``backends``: the
    right-hand sides of :data:`RIGHT_HAND_SIDES` it runs (none: it forms its own);
    ``options``: the fields of :class:`Settings` it reads; ``reduces``: it integrates the
    model's lowest frozen modes (:mod:`symbolic.reduced`), not the model itself."""

    name: str
    label: str
    stiff: bool
    reduces: bool = False
    ends: bool = True
    damping: bool = True
    backends: tuple[str, ...] = ()
    options: tuple[str, ...] = ()
    error_control: bool = True  # its step is chosen to meet rtol and atol

    def integrate(self, trip: Trip, settings: Settings) -> Integration:
        raise NotImplementedError

    def backend(self, trip: Trip, asked: str | None) -> str | None:
        """The right-hand side to run: ``asked`` if it can run the trip (else a
        ParameterError naming ``backend``), or the first of :attr:`backends` that can."""
        able = [
            b for b in self.backends if RIGHT_HAND_SIDES[b].refusal(trip.model, trip.ends) is None
        ]
        if asked is None:
            return able[0] if able else None
        if asked not in self.backends:
            raise ParameterError("backend", asked, "must be one of " + ", ".join(self.backends))
        if asked not in able:
            why = RIGHT_HAND_SIDES[asked].refusal(trip.model, trip.ends)
            raise ParameterError("backend", asked, f"{why}: use {' or '.join(able)}")
        return asked


def _cvodes_failure(error: str, settings: Settings) -> str:
    """CVODES's flag in a CasADi error, with what it means for the settings."""
    found = re.search(r"\bCV_[A-Z_]+", error)
    if found is None:
        lines = error.strip().splitlines()
        return lines[-1] if lines else "no message"
    flag = found.group(0)
    if flag == "CV_TOO_MUCH_WORK":
        return f"{flag}, more than max_num_steps = {settings.max_num_steps} steps in one interval"
    return flag


class Cvodes(Method):
    """CVODES with a linear multistep method (``adams`` or ``bdf``) and the nonlinear
    iteration ``functional`` (Adams's default) or ``newton`` (BDF's), tolerances ``rtol``
    and ``atol``, at most ``max_num_steps`` steps per output interval, on a right-hand side
    of :data:`RIGHT_HAND_SIDES`."""

    stiff = False
    backends = tuple(RIGHT_HAND_SIDES)
    options = ("rtol", "atol", "iteration", "max_num_steps", "backend")

    def __init__(self, name: str, label: str, multistep: str, iteration: str) -> None:
        self.name, self.label = name, label
        self.multistep, self.default_iteration = multistep, iteration

    def integrate(self, trip: Trip, settings: Settings) -> Integration:
        model, grid, x0 = trip.model, trip.grid, trip.x0
        iteration = settings.iteration or self.default_iteration
        if iteration not in ("functional", "newton"):
            raise ParameterError("iteration", iteration, "must be 'functional' or 'newton'")
        backend = self.backend(trip, settings.backend)
        t = ca.MX.sym("t")
        x = ca.MX.sym("x", 2 * model.n)
        rhs, ran = RIGHT_HAND_SIDES[backend].build(model, trip.motion, trip.ends, x, t)
        options = {
            "abstol": settings.atol,
            "reltol": settings.rtol,
            "max_num_steps": settings.max_num_steps,
            "linear_multistep_method": self.multistep,
            "nonlinear_solver_iteration": iteration,
            "disable_internal_warnings": True,
        }
        integrator = ca.integrator(
            "cable", "cvodes", {"x": x, "t": t, "ode": rhs}, float(grid[0]), grid[1:], options
        )
        started = time.perf_counter()
        try:
            out = integrator(x0=x0)
        except RuntimeError as error:
            states = np.full((x0.size, grid.size), np.nan)
            states[:, 0] = x0
            stats = {"wall_time_s": time.perf_counter() - started, "method": self.name}
            stats["backend"] = ran
            message = (
                f"{self.label} failed for the {model.system.name} at n = {model.n}: "
                f"{_cvodes_failure(str(error), settings)} (the states after the start are "
                "not known)"
            )
            return Integration(states, FAILED, message, stats)
        wall = time.perf_counter() - started
        states = np.hstack([x0[:, None], np.asarray(out["xf"])])
        stats = {
            k: v
            for k, v in integrator.stats().items()
            if k in ("nsteps", "nfevals", "netfails", "nniters")
        }
        stats["wall_time_s"] = wall
        result = _finished(self, trip, states, stats)
        result.stats["backend"] = ran
        return result


def gauss_step_s(model: CableModel, shortest_length_m: float) -> float:
    """The default step of the Gauss method: 0.4 / ω_8, ω_8 the eighth natural frequency
    of the cable at the shortest length as a tensioned beam with pinned ends (Eq. A.1,
    T = T0a at rest): independent of the basis, whose own eighth frequency may be a
    boundary-layer mode. Its accuracy on the paper's trip is in ``benchmarks/RESULTS.md``
    (convergence of the simulated trip)."""
    T0 = float(model.top_of_car_tension(shortest_length_m, 0.0))
    rho, EI = model.linear_density_kg_m, model.bending_stiffness_N_m2
    f8 = pinned_beam_frequencies(T0, rho, EI, shortest_length_m, 8)[7]
    return 0.4 / (2 * np.pi * f8)


# Gauss steps per call of the trip: the trip runs as calls of one mapaccum over a chunk of
# whole output intervals, built once, the state carried from call to call (a mapaccum as long
# as the trip costs as much to build as to run; benchmarks/RESULTS.md).
_CHUNK_STEPS = 2000


def _trip(
    step: ca.Function,
    x0: np.ndarray,
    per_step: list[np.ndarray],
    constant: list[Any],
    substeps: int,
    intervals: int,
) -> np.ndarray:
    """The states at the end of every output interval (2n x intervals): ``step(x,
    *per_step, *constant)`` applied ``substeps`` times per interval, each ``per_step``
    input with two columns per step (its two Gauss points)."""
    per_call = max(1, min(intervals, _CHUNK_STEPS // substeps))
    x = x0
    columns = []
    chunks: dict[int, ca.Function] = {}
    for first in range(0, intervals, per_call):
        count = min(per_call, intervals - first)
        if count not in chunks:
            chunks[count] = step.mapaccum("gauss_trip", count * substeps)
        lo, hi = 2 * first * substeps, 2 * (first + count) * substeps
        out = np.asarray(chunks[count](x, *(u[:, lo:hi] for u in per_step), *constant))
        columns.append(out[:, substeps - 1 :: substeps])
        x = out[:, -1]
    return np.hstack(columns)


def _step_of_coefficients(
    model: CableModel,
    stage_motion: np.ndarray,
    stage_times: np.ndarray,
    ends: ca.Function | None,
) -> tuple[ca.Function, list[np.ndarray]]:
    """The Gauss step of every model of n (:func:`gauss_step_of_coefficients`) bound to this
    model's matrices, and its inputs at every Gauss point as numbers: the coefficients (and
    the ends' force)."""
    per_step = [model.coefficients_on(stage_motion)]
    if ends is not None:
        m, e = ca.MX.sym("motion", 3), ca.MX.sym("ends", len(END_INPUTS))
        force = ca.Function("end_force", [m, e], [model.end_force(m, e)])
        end_stages = ends_on_grid(ends, stage_times)
        per_step.append(np.asarray(force.map(stage_times.size)(stage_motion, end_stages)))
    generic = gauss_step_of_coefficients(model.n, ends is not None, GAUSS_LINEAR_SOLVER)
    # the matrices as a constant of the calling graph: an input of the mapaccum would be
    # copied for every step (benchmarks/RESULTS.md)
    x, h_in = ca.MX.sym("x", 2 * model.n), ca.MX.sym("h")
    inputs = [ca.MX.sym(f"u{k}", u.shape[0], 2) for k, u in enumerate(per_step)]
    matrices = ca.DM(model.coefficient_matrices)
    step = ca.Function(
        "gauss_step_of_model", [x, *inputs, h_in], [generic(x, *inputs, matrices, h_in)]
    )
    return step, per_step


def _fixed_steps(grid: np.ndarray, h_max: float, most: int) -> tuple[int, int, float]:
    """The steps an output interval of the uniform ``grid``, the steps in all and their
    length: the largest that divides the interval and is at most ``h_max``; at most
    ``most`` steps in all."""
    interval = float(grid[1] - grid[0])
    substeps = max(1, int(np.ceil(interval / h_max - 1e-9)))
    steps = substeps * (grid.size - 1)
    if steps > most:
        raise ParameterError("step_s", h_max, f"needs {steps} steps: at most {most:,}")
    return substeps, steps, interval / substeps


class Gauss(Method):
    """The two-stage Gauss-Legendre method (order 4, A-stable, symplectic) with a fixed
    step: the largest that divides each output interval and is at most ``step_s`` (default
    :func:`gauss_step_s` at the trip's shortest length). The stiff layered basis needs it.
    Undamped, its steps take the model's coefficients at the Gauss points as numbers
    (:func:`gauss_step_of_coefficients`, one function for every cable of n); damped, they
    are the model's own :attr:`CableModel.gauss_step` (C(l) is a fit in l)."""

    name = "gauss"
    label = "the Gauss method"
    stiff = True
    error_control = False
    options = ("step_s",)

    def integrate(self, trip: Trip, settings: Settings) -> Integration:
        model, motion, grid, ends = trip.model, trip.motion, trip.grid, trip.ends
        lengths = motion_on_grid(motion, grid)[0]
        step_s = settings.step_s
        h_max = gauss_step_s(model, float(lengths.min())) if step_s is None else step_s
        if not h_max > 0:
            raise ParameterError("step_s", step_s, "must be > 0 [s]")
        substeps, steps, h = _fixed_steps(grid, h_max, 50_000_000)
        stage_times = gauss_points(grid[0] + h * np.arange(steps), h)
        stage_motion = np.vstack(motion_on_grid(motion, stage_times))
        if model.damping_ratio:
            step = model.gauss_step if ends is None else model.gauss_step_with_ends
            per_step = [stage_motion]
            if ends is not None:
                per_step.append(ends_on_grid(ends, stage_times))
        else:
            step, per_step = _step_of_coefficients(model, stage_motion, stage_times, ends)
        started = time.perf_counter()
        states = np.hstack(
            [trip.x0[:, None], _trip(step, trip.x0, per_step, [h], substeps, grid.size - 1)]
        )
        stats = {"nsteps": steps, "step_s": h, "wall_time_s": time.perf_counter() - started}
        return _finished(self, trip, states, stats)


# the reduced model's stage function (its A and b from the tables) is long straight-line
# code: -O1 compiles it in seconds where -O2 takes a minute, and -O0, three times faster
# to compile, runs CVODES three times slower (benchmarks/RESULTS.md)
_REDUCED_FLAGS = ("-O1",)


@dataclass(frozen=True)
class _ReducedTrip:
    """A trip on the reduced model: the model, the motion on the output grid and the start
    projected on the kept modes."""

    reduced: Any
    lengths: np.ndarray
    rates: np.ndarray
    accelerations: np.ndarray
    start: Any  # symbolic.reduced.Projection

    @classmethod
    def of(cls, trip: Trip, settings: Settings) -> _ReducedTrip:
        """The reduced model of the trip's model with ``settings.reduced_modes`` kept; a
        ParameterError when the motion leaves its tables."""
        from hoistcable.symbolic.reduced import reduced_model

        reduced = reduced_model(trip.model, settings.reduced_modes)
        lengths, rates, accelerations = motion_on_grid(trip.motion, trip.grid)
        lo, hi = reduced.range_m
        if lengths.min() < lo or lengths.max() > hi:
            raise ParameterError(
                "motion",
                f"l from {lengths.min():.6g} to {lengths.max():.6g} m",
                f"must stay within {lo:.6g}..{hi:.6g} m, the reduced model's tables "
                "(the system's travel and 5 % beyond)",
            )
        start = reduced.project(trip.x0, float(lengths[0]), float(rates[0]))
        return cls(reduced, lengths, rates, accelerations, start)

    def stats(self) -> dict[str, Any]:
        return {
            "reduced_modes": self.reduced.m,
            "initial_energy_left_out": self.start.left_out_fraction,
        }

    def finished(
        self, method: Method, trip: Trip, reduced_states: np.ndarray, stats: dict
    ) -> Integration:
        """The Integration of the reduced states on the grid (2m x N+1): lifted to the
        model's coordinates, with the reduced model's own energy."""
        states = self.reduced.lift(reduced_states, self.lengths, self.rates)
        result = _finished(method, trip, states, stats)
        motion = np.vstack([self.lengths, self.rates, self.accelerations])
        return dataclasses.replace(result, energy_J=self.reduced.energy_J(reduced_states, motion))


class ReducedCvodes(Method):
    """CVODES (Adams, functional iteration, error control by ``rtol`` and ``atol``) on the
    model's lowest ``reduced_modes`` frozen modes (:mod:`symbolic.reduced`; default
    :func:`~symbolic.reduced.default_reduced_modes`), its right-hand side A x + b from the
    stage function of the Magnus method (compiled to C once per model and cached on disk);
    the states are lifted back to the model's coordinates on the output grid. Without the
    stiff modes the step is set by the kept ones, so it integrates the stiff layered basis
    under error control."""

    name = "reduced"
    label = "CVODES (Adams) on the reduced model"
    stiff = True
    reduces = True
    options = ("rtol", "atol", "max_num_steps", "reduced_modes")

    def integrate(self, trip: Trip, settings: Settings) -> Integration:
        model, grid = trip.model, trip.grid
        on = _ReducedTrip.of(trip, settings)
        reduced = on.reduced
        t = ca.MX.sym("t")
        x = ca.MX.sym("x", 2 * reduced.m)
        motion = ca.vertcat(*trip.motion(t))
        ends = ca.DM.zeros(6) if trip.ends is None else ca.vertcat(*_outputs(trip.ends(t)))
        # the model is linear in x: xdot = A x + b with (A, b) of the compiled stage
        # function, so CVODES's Jacobian is A itself and no derivative code is compiled
        kernel = _magnus_stage(reduced, trip.ends is not None)
        A, b = kernel(motion, ends)
        ode = ca.mtimes(A, x) + b
        options = {
            "abstol": settings.atol,
            "reltol": settings.rtol,
            "max_num_steps": settings.max_num_steps,
            "linear_multistep_method": "adams",
            "nonlinear_solver_iteration": "functional",
            "disable_internal_warnings": True,
        }
        integrator = ca.integrator(
            "reduced", "cvodes", {"x": x, "t": t, "ode": ode}, float(grid[0]), grid[1:], options
        )
        stats: dict[str, Any] = {
            **on.stats(),
            "error_control": True,
            "compiled": kernel.class_name() == "External",
        }
        started = time.perf_counter()
        try:
            out = integrator(x0=on.start.state)
        except RuntimeError as error:
            states = np.full((trip.x0.size, grid.size), np.nan)
            states[:, 0] = trip.x0
            stats.update(wall_time_s=time.perf_counter() - started, method=self.name)
            message = (
                f"{self.label} failed for the {model.system.name} at m = {reduced.m}: "
                f"{_cvodes_failure(str(error), settings)} (the states after the start are "
                "not known)"
            )
            return Integration(states, FAILED, message, stats)
        reduced_states = np.hstack([on.start.state[:, None], np.asarray(out["xf"])])
        stats["wall_time_s"] = time.perf_counter() - started
        stats.update(
            {k: v for k, v in integrator.stats().items() if k in ("nsteps", "nfevals", "netfails")}
        )
        return on.finished(self, trip, reduced_states, stats)


def magnus_step_s(lengths_m: np.ndarray, rates_m_s: np.ndarray) -> float:
    """The default step of the Magnus method: the time in which the rope's length changes
    by :data:`MAGNUS_LENGTH_CHANGE` of its shortest, at the trip's top speed (unbounded for
    a standing car, where the step is exact up to the ends' motion and the output grid
    sets it). A step of a Magnus method is exact for frozen coefficients and bounded at any
    hω, so it may span several periods of the kept modes; there its error no longer falls
    as h⁴ (that takes hω_m below about π). Its accuracy on the paper's trips is in
    ``benchmarks/RESULTS.md``."""
    speed = float(np.max(np.abs(rates_m_s)))
    return np.inf if speed == 0 else MAGNUS_LENGTH_CHANGE * float(np.min(lengths_m)) / speed


# the paper's trips at 1 % of l_min a step take one step per output interval of simulate's
# default grid (38 ms for the prototype); their accuracy at that step and at half of it is
# in benchmarks/RESULTS.md
MAGNUS_LENGTH_CHANGE = 0.01


class ReducedMagnus(Method):
    """The fourth-order Magnus method (:mod:`symbolic.magnus`) on the model's lowest
    ``reduced_modes`` frozen modes, with a fixed step: the largest that divides each output
    interval and is at most ``step_s`` (default :func:`magnus_step_s`, at most the output
    interval). Each step is an exponential, exact for frozen coefficients and stable at any
    step; no error control."""

    name = "magnus"
    label = "the Magnus method (order 4) on the reduced model"
    stiff = True
    reduces = True
    error_control = False
    options = ("step_s", "reduced_modes")

    def integrate(self, trip: Trip, settings: Settings) -> Integration:
        from hoistcable.symbolic import magnus

        on = _ReducedTrip.of(trip, settings)
        h_max = settings.step_s
        if h_max is None:
            h_max = magnus_step_s(on.lengths, on.rates)
        if not h_max > 0:
            raise ParameterError("step_s", settings.step_s, "must be > 0 [s]")
        grid = trip.grid
        substeps, steps, h = _fixed_steps(grid, h_max, 10_000_000)
        stage = _magnus_stage(on.reduced, trip.ends is not None)
        ends = None if trip.ends is None else (lambda t: ends_on_grid(trip.ends, t))
        started = time.perf_counter()
        reduced_states = magnus.propagate(
            stage,
            on.start.state,
            lambda t: np.vstack(motion_on_grid(trip.motion, t)),
            ends,
            float(grid[0]),
            h,
            steps,
            substeps,
        )
        reduced_states = np.hstack([on.start.state[:, None], reduced_states])
        stats = {
            **on.stats(),
            "nsteps": steps,
            "step_s": h,
            "wall_time_s": time.perf_counter() - started,
        }
        return on.finished(self, trip, reduced_states, stats)


@functools.lru_cache(maxsize=16)
def _magnus_stage(reduced: Any, with_ends: bool) -> ca.Function:
    """The reduced model's stage function (:func:`symbolic.magnus.stage_function`), compiled
    once per model and cached on disk."""
    from hoistcable.symbolic.magnus import stage_function

    return compiled(
        stage_function(reduced, with_ends=with_ends), flags=_REDUCED_FLAGS, derivatives=()
    )


# name -> method; a new integrator is one entry. The order says the defaults
# (:func:`method_for`): for a stiff basis the reduced model under CVODES, for the model
# itself the Gauss method
METHODS: dict[str, Method] = {
    method.name: method
    for method in (
        Cvodes("adams", "CVODES (Adams)", "adams", "functional"),
        Cvodes("bdf", "CVODES (BDF)", "bdf", "newton"),
        ReducedCvodes(),
        ReducedMagnus(),
        Gauss(),
    )
}


def method_for(*, stiff_basis: bool, full_model: bool = False) -> str:
    """The method when none is named: the first of :data:`METHODS` (CVODES Adams), or for a
    stiff basis the first that integrates one (CVODES on the reduced model); with
    ``full_model`` the first that integrates the model itself (for a stiff basis the Gauss
    method), as a check of a result planned or computed on the reduced model needs."""
    return next(
        name
        for name, m in METHODS.items()
        if (m.stiff or not stiff_basis) and not (full_model and m.reduces)
    )


def default_method(model: CableModel, *, full_model: bool = False) -> str:
    """:func:`method_for` the model's basis."""
    return method_for(stiff_basis=model.basis.stiff, full_model=full_model)


def full_model_method(basis: str) -> str:
    """The default method that integrates a model of the named basis itself (the Gauss
    method for a stiff one, CVODES Adams otherwise)."""
    return method_for(stiff_basis=basis in STIFF_BASES, full_model=True)

"""Simulation of the cable (Sec. 7): :func:`simulate` runs a method of
:data:`~symbolic.integrators.METHODS` over a trip and gives the response on the output grid.

The car motion enters as a CasADi Function of time, ``motion(t) -> (l, l_dot, l_ddot)``,
so this module needs nothing from ``planning``; the tension at the top of the car
follows from the system (prototype: Eq. 53; model: the band loop of Sec. 5.2).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np

from hoistcable.symbolic.bases import make_basis
from hoistcable.symbolic.cable import CableModel, initial_state, shift_functions
from hoistcable.symbolic.checks import check_count, check_instance, check_positive, check_range
from hoistcable.symbolic.errors import HoistcableError, ParameterError
from hoistcable.symbolic.integrators import (
    METHODS,
    NOT_FINITE,
    REACHED_END,
    Settings,
    Trip,
    default_method,
    ends_on_grid,
    gauss_step_s,
    motion_on_grid,
)
from hoistcable.symbolic.parameters import System

__all__ = [
    "INTEGRATORS",
    "SimulationError",
    "SimulationResult",
    "gauss_step_s",
    "initial_modal_state",
    "quartic_disturbance",
    "simulate",
    "whole_field_energy",
]

Shape = Callable[[np.ndarray], np.ndarray]

# the integrators of simulate(method=...) by the name its stats["method"] records: their labels
INTEGRATORS = {name: method.label for name, method in METHODS.items()}


class SimulationError(HoistcableError, RuntimeError):
    """A simulation that did not succeed, raised where the caller asks for it
    (``simulate(..., check=True)``, :meth:`SimulationResult.raise_for_status`); ``result``
    is the :class:`SimulationResult` with what was computed."""

    def __init__(self, message: str, result: SimulationResult | None = None) -> None:
        super().__init__(message)
        self.result = result


def quartic_disturbance(amplitude_m: float) -> Shape:
    """y(ξ) = 16 y_max ξ² (1 − ξ)², the initial displacement of Eqs. (62)-(63)."""
    return lambda xi: 16.0 * amplitude_m * xi**2 * (1.0 - xi) ** 2


@dataclass(frozen=True)
class SimulationResult:
    """The response on the output grid. q and q_dot are (N, n); the particle is the one
    ``particle_offset_m`` above the car (x = l − d).

    ``success``: the method reached the end of the grid with finite states; ``status`` its
    code (:data:`~symbolic.integrators.REACHED_END`, ``FAILED``, ``NOT_FINITE``) and
    ``message`` its account in its own words; after a failure every array holds what was
    computed (NaN where the method did not get). ``stats["method"]`` names the method,
    ``stats["backend"]`` the right-hand side CVODES ran."""

    success: bool
    status: int
    message: str
    modes: int
    basis: str
    time_s: np.ndarray
    q: np.ndarray
    q_dot: np.ndarray
    length_m: np.ndarray
    length_dot_m_s: np.ndarray
    length_ddot_m_s2: np.ndarray
    top_of_car_tension_N: np.ndarray
    energy_J: np.ndarray
    particle_offset_m: float
    particle_displacement_m: np.ndarray
    particle_local_velocity_m_s: np.ndarray
    particle_material_velocity_m_s: np.ndarray
    stats: dict[str, Any] = field(default_factory=dict)
    model: CableModel | None = field(default=None, repr=False, compare=False)
    end_motion: np.ndarray | None = None  # (6, N): END_INPUTS on the grid, or None

    def raise_for_status(self) -> SimulationResult:
        """This result if it succeeded, else a :class:`SimulationError` with its message."""
        if not self.success:
            raise SimulationError(self.message, self)
        return self

    def field(self, x_fraction: np.ndarray) -> np.ndarray:
        """y(x, t) at x = ``x_fraction`` l(t) (each in [0, 1]) for every output time, (N, M),
        Eqs. (54)-(55), with the shift of the moving ends when there are any."""
        y = self.model.field(self.q, self.length_m, x_fraction)
        if self.end_motion is not None:
            u = self.end_motion[[0, 3]].T  # (N, 2)
            y = y + u @ shift_functions(np.asarray(x_fraction, dtype=float)).T
        return y


def initial_modal_state(
    n: int, l0: float, v0: float, displacement: Shape, velocity: Shape | None
) -> np.ndarray:
    """q(0) and q̇(0) of Eqs. (59)-(60) in the clamped basis of n functions; see
    :meth:`CableModel.initial_state` for any basis."""
    return initial_state(make_basis("clamped", n), l0, v0, displacement, velocity)


def _remainder_start(
    displacement: Shape,
    velocity: Shape | None,
    ends0: np.ndarray,
    length_m: float,
    length_dot_m_s: float,
) -> tuple[Shape, Shape]:
    """The remainder w = y − s at the start from the whole cable's y(ξ, 0) and y_t(ξ, 0):
    s = u σ, s_t = u̇ σ − u σ' (l̇/l) ξ (the local rate at fixed x)."""
    u = np.array([ends0[0], ends0[3]])
    u_dot = np.array([ends0[1], ends0[4]])
    rate = length_dot_m_s / length_m

    def w(xi: np.ndarray) -> np.ndarray:
        return np.asarray(displacement(xi), dtype=float) - shift_functions(xi) @ u

    def w_t(xi: np.ndarray) -> np.ndarray:
        given = 0.0 if velocity is None else np.asarray(velocity(xi), dtype=float)
        s_t = shift_functions(xi) @ u_dot - rate * xi * (shift_functions(xi, 1) @ u)
        return given - s_t

    return w, w_t


def _shift_field(
    end_grid: np.ndarray, length_m: np.ndarray, length_dot_m_s: np.ndarray, xi: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """s, its local rate s_t and its material rate Ds/Dt at ξ(t) (one point per time)."""
    u, u_dot = end_grid[[0, 3]].T, end_grid[[1, 4]].T  # (N, 2)
    sigma, d1 = shift_functions(xi), shift_functions(xi, 1)
    rate = length_dot_m_s / length_m
    value = np.sum(u * sigma, 1)
    slope = np.sum(u * d1, 1)
    local = np.sum(u_dot * sigma, 1) - rate * xi * slope
    material = np.sum(u_dot * sigma, 1) + rate * (1 - xi) * slope
    return value, local, material


def whole_field_energy(
    model: CableModel,
    states: np.ndarray,
    motion_grid: np.ndarray,
    end_grid: np.ndarray,
    top_of_car_tension_N: np.ndarray,
) -> np.ndarray:
    """E = ½ ∫ [ρ (Dy/Dt)² + T y_x² + EI y_xx²] dx of y = s + w, by the basis's quadrature."""
    n = model.n
    xi, w = model.basis.nodes, model.basis.weights
    psi, dpsi, ddpsi = (model.basis.evaluate(xi, d) for d in range(3))
    sigma, d1, d2 = (shift_functions(xi, d) for d in range(3))
    l, l_dot, l_ddot = motion_grid
    q, q_dot = states[:n].T, states[n:].T  # (N, n)
    u, u_dot = end_grid[[0, 3]].T, end_grid[[1, 4]].T  # (N, 2)
    root = np.sqrt(l)[:, None]
    rate = (l_dot / l)[:, None]
    # remainder w = l^(-1/2) Σ q ψ; Dw/Dt = l^(-1/2)[Σ q̇ ψ + (l̇/l) ((1−ξ) Σ q ψ' − Σ q ψ / 2)]
    W, W_xi, W_xixi = q @ psi.T, q @ dpsi.T, q @ ddpsi.T
    material = (q_dot @ psi.T + rate * ((1 - xi) * W_xi - 0.5 * W)) / root
    material = material + u_dot @ sigma.T + rate * (1 - xi) * (u @ d1.T)
    slope = W_xi / root / l[:, None] + (u @ d1.T) / l[:, None]
    curvature = W_xixi / root / l[:, None] ** 2 + (u @ d2.T) / l[:, None] ** 2
    rho, EI = model.linear_density_kg_m, model.bending_stiffness_N_m2
    tension = model.tension_along(
        l[:, None], l_ddot[:, None], xi, top_of_car_tension_N=top_of_car_tension_N[:, None]
    )
    density = rho * material**2 + tension * slope**2 + EI * curvature**2
    return 0.5 * l * (density @ w)


def simulate(
    system: System | CableModel,
    motion: ca.Function,
    end_time_s: float,
    *,
    modes: int = 30,
    basis: str = "clamped",
    intervals: int = 1000,
    start_time_s: float = 0.0,
    initial_displacement: Shape | None = None,
    initial_velocity: Shape | None = None,
    rtol: float = 1e-8,
    atol: float | None = None,
    method: str | None = None,
    iteration: str | None = None,
    max_num_steps: int = 1_000_000,
    backend: str | None = None,
    step_s: float | None = None,
    reduced_modes: int | None = None,
    ends: ca.Function | None = None,
    check: bool = False,
) -> SimulationResult:
    """The lateral vibration of ``system``'s cable under a car motion.

    ``system`` is a :class:`System` (then the model has ``modes`` functions of the named
    ``basis``) or a :class:`CableModel` (then ``modes`` and ``basis`` are its own).

    ``initial_displacement`` and ``initial_velocity`` are functions of ξ = x/l0 [m],
    [m/s] (default: Eq. 62/63 with the system's amplitude, at rest).

    ``method`` is a key of :data:`~symbolic.integrators.METHODS` (default
    :func:`~symbolic.integrators.default_method`: CVODES on the reduced model for the
    stiff layered basis, CVODES Adams for the others):

    - ``adams``, ``bdf``: CVODES, with ``rtol``, ``atol`` (default 1e-2 rtol times the
      largest initial modal amplitude), ``iteration`` (``functional`` or ``newton``;
      default functional for adams, newton for bdf), ``max_num_steps`` per output
      interval, and the right-hand side ``backend``, a key of
      :data:`~symbolic.integrators.RIGHT_HAND_SIDES`: ``native`` (the compiled C kernel of
      :mod:`symbolic.native`; without a C compiler it says so in one line and runs ``mx``),
      ``mx`` (CasADi's virtual machine) or ``jit`` (all SX, compiled). The default is the
      first that can run the model (``native``, or ``mx`` with moving ends or damping); a
      ``backend`` that cannot is a ParameterError naming it. ``stats["backend"]`` says
      what ran.
    - ``gauss``: the fixed-step two-stage Gauss method (step ``step_s``, default
      :func:`gauss_step_s`), A-stable for the stiff basis; ``rtol`` and ``max_num_steps``
      do not apply to it. It integrates the model itself, stiff modes and all.
    - ``reduced``: CVODES (Adams, ``rtol``, ``atol``) on the model's lowest
      ``reduced_modes`` frozen modes (:mod:`symbolic.reduced`; default
      :func:`~symbolic.reduced.default_reduced_modes`), lifted back to the model's
      coordinates.
    - ``magnus``: the fourth-order Magnus method on the same reduced model, at a fixed step
      (``step_s``, default :func:`~symbolic.integrators.magnus_step_s`); no error control.

    An option a method does not read (``atol``, ``iteration``, ``backend`` for the Gauss
    method, ``step_s`` for CVODES) is a ParameterError naming it.

    ``ends`` (building sway): a Function of time giving the lateral motion of the two
    ends, ``(u_top, u̇_top, ü_top, u_car, u̇_car, ü_car)`` [m, m/s, m/s²]; the response is
    then y = s + w with the shift s of :mod:`symbolic.cable`, the initial displacement and
    velocity are those of the whole cable, and the energy is that of the whole field (by
    quadrature).

    A method that fails gives a result with ``success`` False, its ``status`` and
    ``message``, and what it computed; ``check=True`` raises :class:`SimulationError` then
    (as :meth:`SimulationResult.raise_for_status` does). Bad input is a ParameterError.
    """
    model = system if isinstance(system, CableModel) else CableModel(system, modes, basis)
    system = model.system
    check_instance("motion", motion, ca.Function)
    check_count("intervals", intervals)
    start_time_s = check_range("start_time_s", start_time_s, -1e9, 1e9, "s")
    end_time_s = check_range("end_time_s", end_time_s, -1e9, 1e9, "s")
    if not end_time_s > start_time_s:
        raise ParameterError("end_time_s", end_time_s, f"must be > start_time_s = {start_time_s}")
    rtol = check_range("rtol", rtol, 1e-15, 0.5)
    if atol is not None:
        atol = check_positive("atol", atol, "")
    if step_s is not None:
        step_s = check_positive("step_s", step_s, "s")
    if ends is not None:
        check_instance("ends", ends, ca.Function)
    method = default_method(model) if method is None else method
    if method not in METHODS:
        raise ParameterError("method", method, "must be one of " + ", ".join(METHODS))
    integrator = METHODS[method]
    given = {
        "atol": atol,
        "iteration": iteration,
        "backend": backend,
        "step_s": step_s,
        "reduced_modes": reduced_modes,
    }
    for name, value in given.items():
        if value is not None and name not in integrator.options:
            takers = [key for key, m in METHODS.items() if name in m.options]
            raise ParameterError(
                name,
                value,
                f"is not an option of {integrator.label}, the method of this run",
                f"an option of {', '.join(takers)}",
            )
    if ends is not None and not integrator.ends:
        raise ParameterError("method", method, f"{integrator.label} cannot take the moving ends")
    if model.damping_ratio and not integrator.damping:
        raise ParameterError("method", method, f"{integrator.label} cannot take the damping")
    n = model.n
    grid = np.linspace(start_time_s, end_time_s, intervals + 1)
    l_grid, ld_grid, ldd_grid = motion_on_grid(motion, grid)
    if np.any(l_grid <= system.disturbance.particle_offset_m):
        raise ParameterError(
            "motion",
            float(l_grid.min()),
            f"cable length must stay above the particle offset {system.disturbance.particle_offset_m} m",
        )
    shape = initial_displacement or quartic_disturbance(system.disturbance.amplitude_m)
    end_grid = None if ends is None else ends_on_grid(ends, grid)
    if end_grid is not None:
        shape, initial_velocity = _remainder_start(
            shape, initial_velocity, end_grid[:, 0], float(l_grid[0]), float(ld_grid[0])
        )
    x0 = model.initial_state(float(l_grid[0]), -float(ld_grid[0]), shape, initial_velocity)
    scale = float(np.max(np.abs(x0[:n]))) or 1.0
    atol = 1e-2 * rtol * scale if atol is None else atol
    settings = Settings(rtol, atol, iteration, max_num_steps, backend, step_s, reduced_modes)
    run = integrator.integrate(Trip(model, motion, grid, x0, ends), settings)

    states = run.states
    T0a_grid = np.asarray(model.top_of_car_tension(l_grid, ldd_grid), dtype=float) * np.ones_like(
        grid
    )
    motion_grid = np.vstack([l_grid, ld_grid, ldd_grid])
    if end_grid is None and run.energy_J is not None:
        energy = run.energy_J
    elif end_grid is None:
        energy = np.asarray(model.energy.map(grid.size)(states, motion_grid)).ravel()
    else:
        energy = whole_field_energy(model, states, motion_grid, end_grid, T0a_grid)
    q, qd = states[:n].T, states[n:].T
    d = system.disturbance.particle_offset_m
    xi_p = 1.0 - d / l_grid
    displacement, local, material = model.field_velocity(q, qd, l_grid, ld_grid, xi_p)
    if end_grid is not None:
        s_y, s_local, s_material = _shift_field(end_grid, l_grid, ld_grid, xi_p)
        displacement, local, material = displacement + s_y, local + s_local, material + s_material
    status, message = run.status, run.message
    outputs = np.vstack([energy, displacement, local, material])
    if status == REACHED_END and not np.all(np.isfinite(outputs)):
        t = float(grid[int(np.argmax(~np.all(np.isfinite(outputs), axis=0)))])
        status = NOT_FINITE
        message = f"{run.message}, but its energy or the particle's motion is not finite from t = {t:.6g} s"
    result = SimulationResult(
        success=status == REACHED_END,
        status=status,
        message=message,
        modes=n,
        basis=model.basis.name,
        time_s=grid,
        q=q,
        q_dot=qd,
        length_m=l_grid,
        length_dot_m_s=ld_grid,
        length_ddot_m_s2=ldd_grid,
        top_of_car_tension_N=T0a_grid,
        energy_J=energy,
        particle_offset_m=d,
        particle_displacement_m=displacement,
        particle_local_velocity_m_s=local,
        particle_material_velocity_m_s=material,
        stats=run.stats,
        model=model,
        end_motion=end_grid,
    )
    return result.raise_for_status() if check else result

"""Simulation of the cable with CasADi's CVODES interface (Sec. 7).

The car motion enters as a CasADi Function of time, ``motion(t) -> (l, l_dot, l_ddot)``,
so this module needs nothing from ``planning``; the tension at the top of the car
follows from the system (prototype: Eq. 53; model: the band loop of Sec. 5.2).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np

from symbolic.compiled import compiled
from symbolic.errors import HoistcableError, ParameterError
from symbolic.galerkin import energy_function, modal_ode
from symbolic.parameters import System
from symbolic.tension import top_of_car_tension
from symbolic.trial_functions import clamped_beam_modes, modal_integrals, quadrature_order

__all__ = [
    "SimulationError",
    "SimulationResult",
    "initial_modal_state",
    "quartic_disturbance",
    "simulate",
]

Shape = Callable[[np.ndarray], np.ndarray]


class SimulationError(HoistcableError, RuntimeError):
    """CVODES failed, or the solution is not finite."""


def quartic_disturbance(amplitude_m: float) -> Shape:
    """y(ξ) = 16 y_max ξ² (1 − ξ)², the initial displacement of Eqs. (62)-(63)."""
    return lambda xi: 16.0 * amplitude_m * xi**2 * (1.0 - xi) ** 2


@dataclass(frozen=True)
class SimulationResult:
    """The response on the output grid. q and q_dot are (N, n); the particle is the one
    ``particle_offset_m`` above the car (x = l − d)."""

    success: bool
    message: str
    modes: int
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

    def field(self, x_fraction: np.ndarray) -> np.ndarray:
        """y(x, t) at x = ``x_fraction`` l(t) (each in [0, 1]) for every output time, (N, M),
        Eqs. (54)-(55)."""
        xi = np.asarray(x_fraction, dtype=float)
        psi = clamped_beam_modes(xi, self.modes)  # (M, n)
        return (self.q @ psi.T) / np.sqrt(self.length_m)[:, None]


def initial_modal_state(
    n: int, l0: float, v0: float, displacement: Shape, velocity: Shape | None
) -> np.ndarray:
    """q(0) and q̇(0) of Eqs. (59)-(60) (with the prime of the ERRATA in Eq. 60)."""
    nodes, weights = np.polynomial.legendre.leggauss(quadrature_order(n))
    xi, w = 0.5 * (nodes + 1), 0.5 * weights
    psi = clamped_beam_modes(xi, n)
    q0 = np.sqrt(l0) * (psi.T @ (w * displacement(xi)))
    qd0 = np.zeros(n) if velocity is None else np.sqrt(l0) * (psi.T @ (w * velocity(xi)))
    X = modal_integrals(n).X  # X[k, i] = ∫ ξ ψ_k ψ_i'
    # Eq. (60): q̇_i += v/l Σ_k q_k ∫ ξ ψ_k ψ_i' + v/(2l) q_i, with v = −l̇
    qd0 = qd0 + v0 / l0 * (X.T @ q0) + v0 / (2 * l0) * q0
    return np.concatenate([q0, qd0])


def _motion_on_grid(
    motion: ca.Function, t: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    out = motion.map(t.size)(t.reshape(1, -1))
    return tuple(np.asarray(o).ravel() for o in out)  # type: ignore[return-value]


def simulate(
    system: System,
    motion: ca.Function,
    end_time_s: float,
    *,
    modes: int = 30,
    intervals: int = 1000,
    start_time_s: float = 0.0,
    initial_displacement: Shape | None = None,
    initial_velocity: Shape | None = None,
    rtol: float = 1e-8,
    atol: float | None = None,
    method: str = "adams",
    max_num_steps: int = 1_000_000,
    backend: str = "mx",
) -> SimulationResult:
    """The lateral vibration of ``system``'s cable under a car motion.

    ``initial_displacement`` and ``initial_velocity`` are functions of ξ = x/l0 [m],
    [m/s] (default: Eq. 62/63 with the system's amplitude, at rest). ``method`` is
    ``adams`` (with functional iteration; the cable oscillates and is not stiff at
    moderate n) or ``bdf`` (Newton). ``atol`` defaults to 1e-2 rtol times the largest
    initial modal amplitude. ``backend`` ``mx`` evaluates the right-hand side with
    CasADi's virtual machine (dense matrix-vector products, nothing to compile); ``jit``
    expands it to SX, compiles it to C and caches the library on disk (faster per step,
    a few seconds to compile, growing like n²: use it up to n of about 40). A CVODES
    failure raises :class:`SimulationError`.
    """
    if not isinstance(modes, int) or isinstance(modes, bool) or modes < 1:
        raise ParameterError("modes", modes, "must be a whole number >= 1")
    if not isinstance(intervals, int) or isinstance(intervals, bool) or intervals < 1:
        raise ParameterError("intervals", intervals, "must be a whole number >= 1")
    if not end_time_s > start_time_s:
        raise ParameterError("end_time_s", end_time_s, f"must be > start_time_s = {start_time_s}")
    if method not in ("adams", "bdf"):
        raise ParameterError("method", method, "must be 'adams' or 'bdf'")
    if backend not in ("mx", "jit"):
        raise ParameterError("backend", backend, "must be 'mx' or 'jit'")
    e = system.elevator
    n = modes
    grid = np.linspace(start_time_s, end_time_s, intervals + 1)
    l_grid, ld_grid, ldd_grid = _motion_on_grid(motion, grid)
    if np.any(l_grid <= system.disturbance.particle_offset_m):
        raise ParameterError(
            "motion",
            float(l_grid.min()),
            f"cable length must stay above the particle offset {system.disturbance.particle_offset_m} m",
        )
    shape = initial_displacement or quartic_disturbance(system.disturbance.amplitude_m)
    x0 = initial_modal_state(n, float(l_grid[0]), -float(ld_grid[0]), shape, initial_velocity)
    scale = float(np.max(np.abs(x0[:n]))) or 1.0
    atol = 1e-2 * rtol * scale if atol is None else atol

    p = ca.DM([e.linear_density_kg_m, e.bending_stiffness_N_m2, e.gravity_m_s2, e.gravity_sign])
    t = ca.MX.sym("t")
    x = ca.MX.sym("x", 2 * n)
    l, l_dot, l_ddot = motion(t)
    T0a = top_of_car_tension(system, l, l_ddot)
    rhs = modal_ode(n)(x, l, l_dot, l_ddot, T0a, p)
    if backend == "jit":
        rhs = compiled(ca.Function("cable_dae", [x, t], [rhs], ["x", "t"], ["ode"]))(x, t)
    options = {
        "abstol": atol,
        "reltol": rtol,
        "max_num_steps": max_num_steps,
        "linear_multistep_method": method,
        "nonlinear_solver_iteration": "functional" if method == "adams" else "newton",
        "disable_internal_warnings": True,
    }
    integrator = ca.integrator(
        "cable", "cvodes", {"x": x, "t": t, "ode": rhs}, float(grid[0]), grid[1:], options
    )
    started = time.perf_counter()
    try:
        out = integrator(x0=x0)
    except RuntimeError as error:
        text = str(error).strip().splitlines()
        detail = next(
            (line for line in text if "CV_" in line or "flag" in line), text[-1] if text else ""
        )
        raise SimulationError(f"CVODES failed for the {system.name} at n = {n}: {detail}") from None
    wall = time.perf_counter() - started
    states = np.hstack([x0[:, None], np.asarray(out["xf"])])
    if not np.all(np.isfinite(states)):
        raise SimulationError(f"the {system.name}'s solution at n = {n} is not finite")
    stats = {
        k: v
        for k, v in integrator.stats().items()
        if k in ("nsteps", "nfevals", "netfails", "nniters")
    }
    stats["wall_time_s"] = wall

    T0a_grid = np.asarray(top_of_car_tension(system, l_grid, ldd_grid), dtype=float) * np.ones_like(
        grid
    )
    P = np.tile(np.asarray(p), (1, grid.size))
    energy = np.asarray(
        energy_function(n).map(grid.size)(
            states, l_grid[None], ld_grid[None], ldd_grid[None], T0a_grid[None], P
        )
    ).ravel()
    q, qd = states[:n].T, states[n:].T
    d = system.disturbance.particle_offset_m
    xi_p = 1.0 - d / l_grid
    psi, dpsi = np.empty((grid.size, n)), np.empty((grid.size, n))
    for k, xk in enumerate(xi_p):  # one point a time: ξ of the particle moves
        psi[k], dpsi[k] = (
            clamped_beam_modes(np.array([xk]), n)[0],
            clamped_beam_modes(np.array([xk]), n, 1)[0],
        )
    w, w_t, w_xi = np.sum(q * psi, 1), np.sum(qd * psi, 1), np.sum(q * dpsi, 1)
    root = np.sqrt(l_grid)
    displacement = w / root  # Eq. (54)
    local = (w_t - ld_grid / l_grid * (0.5 * w + xi_p * w_xi)) / root  # Eq. (56)
    material = (w_t + ld_grid / l_grid * ((1 - xi_p) * w_xi - 0.5 * w)) / root  # Eq. (57)
    return SimulationResult(
        success=True,
        message="CVODES reached the end of the grid",
        modes=n,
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
        stats=stats,
    )

"""A Kalman filter of the rope's sway: the reduced cable model driven by the building's
first mode, observed through building and rope sensors.

The state is x = (η, η̇, b, ḃ): the rope in its m lowest frozen modes
(:class:`~symbolic.reduced.ReducedModel`, with the moving ends' force and the parent's
modal damping) and the building's first mode, b the lateral displacement at the machine
room. The building sways in its first mode,

    b̈ = −ω_b² b − 2 ζ_b ω_b ḃ + w,     w white, intensity q_b = 4 ζ_b ω_b³ σ_b²

(σ_b the stationary RMS of b: :class:`~symbolic.operation.Operation`), and moves the rope's
ends: u_top = b, u_car = r(z_car) b with r(z) = φ(z/H)/φ(z_top/H) the mode shape, z_car =
z_top − l; their rates carry ṙ = −r' l̇ and r̈ = r'' l̇² − r' l̈. Unmodelled forcing of the
rope is white noise on η̈ with the intensity that keeps an RMS σ_r of the rope's displacement
per mode (q_j = 4 ζ ω_j³ l σ_r², the rope's RMS along its length being l^(−1/2) |η_j|).

The sensors measure, each with white noise of its own RMS:

- ``acceleration`` at height h: the building's ü(h) = r(h) b̈ (the filter takes the mean
  b̈ = −ω_b² b − 2ζ_b ω_b ḃ; the white w and the building's higher modes are in the noise);
- ``displacement`` at height h: u(h) = r(h) b;
- ``rope`` at height h (on the shaft wall, while the car is below it): the rope's
  displacement relative to the wall, y(ξ) − u(h) at ξ = (z_top − h)/l, with
  y = u_top h0(ξ) + u_car h1(ξ) + l^(−1/2) ψ(ξ)ᵀ Φ(l) η (Eqs. 54-55 with the ends' shift).

The step from one sample to the next is explicit: classical RK4 on the (linear) joint model
in ``substeps`` equal parts, the car's acceleration constant over the step; its transition
A = ∂x_next/∂x propagates the covariance, P ← A P Aᵀ + G Q Gᵀ h per substep. The update is
the Joseph form with the sensors that reported (``available``); a sensor that did not report
leaves the estimate as predicted. No matrix exponential is formed per sample, and no gain is
stored: the covariance is propagated, so that a gap in a stream widens the estimate's
uncertainty as it should.

Observability: the building does not feel the rope (the joint model is block triangular),
so with building sensors alone no rope mode is observable; the estimate of each is a
prediction driven by the estimated building motion, and its initial error decays only at
the mode's own rate |Re λ_j| = ζ ω_j (:meth:`RopeEstimator.observability`).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from hoistcable.symbolic.building import Building
from hoistcable.symbolic.cable import shift_functions
from hoistcable.symbolic.chebyshev import fit_chebyshev
from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.operation import Operation
from hoistcable.symbolic.reduced import ReducedModel

__all__ = ["SENSOR_KINDS", "Observability", "RopeEstimator", "Sensor"]

SENSOR_KINDS = ("acceleration", "displacement", "rope")
_OUTPUT_POINTS = 81  # points along the rope for its largest displacement


@dataclass(frozen=True)
class Sensor:
    """One measured stream: its kind (:data:`SENSOR_KINDS`), height above floor 1's
    level [m] and noise RMS (in its own unit)."""

    kind: str
    height_m: float
    noise: float

    def __post_init__(self) -> None:
        if self.kind not in SENSOR_KINDS:
            raise ParameterError("sensor", self.kind, "must be one of " + ", ".join(SENSOR_KINDS))
        if not (math.isfinite(self.noise) and self.noise > 0):
            raise ParameterError(f"{self.kind} noise", self.noise, "must be a finite number > 0")


@dataclass(frozen=True)
class Observability:
    """Which of the rope's modes the sensors see at one rope length, and how long the
    others take to forget an initial error (1/|Re λ|, infinite without damping)."""

    length_m: float
    observable_modes: list[int]  # 1-based
    unobservable_modes: list[int]
    forgetting_time_s: dict[int, float]  # mode -> time constant of the unobservable ones
    building_observable: bool

    def as_dict(self) -> dict:
        return {
            "length_m": self.length_m,
            "observable_modes": self.observable_modes,
            "unobservable_modes": self.unobservable_modes,
            "forgetting_time_s": {str(k): v for k, v in self.forgetting_time_s.items()},
            "building_observable": self.building_observable,
        }

    def text(self, sensors: str) -> str:
        lines = [f"with {sensors}, at l = {self.length_m:.4g} m:"]
        if self.observable_modes:
            lines.append("  rope modes observable: " + _modes(self.observable_modes))
        if self.unobservable_modes:
            times = ", ".join(f"{self.forgetting_time_s[j]:.3g} s" for j in self.unobservable_modes)
            lines.append(
                "  rope modes not observable: "
                + _modes(self.unobservable_modes)
                + f"; their estimate forgets an initial error in {times} (1/ζω)"
            )
        if not self.building_observable:
            lines.append("  the building's motion is not observable: no building sensor")
        return "\n".join(lines)


def _modes(modes: list[int]) -> str:
    return ", ".join(str(j) for j in modes)


class RopeEstimator:
    """The Kalman filter of the module docstring for ``reduced`` (whose parent carries the
    rope's damping), ``building`` and ``sensors``, with the noise of ``operation``.

    ``max_step_s``: the longest step :attr:`step` takes in one call, in ``substeps``
    RK4 steps, each within the reduced model's stable step."""

    def __init__(
        self,
        reduced: ReducedModel,
        building: Building,
        operation: Operation,
        sensors: tuple[Sensor, ...],
        *,
        max_step_s: float = 0.1,
    ) -> None:
        self.reduced = reduced
        self.building = building
        self.operation = operation
        self.sensors = tuple(sensors)
        self.m = reduced.m
        self.size = 2 * self.m + 2
        self.max_step_s = float(max_step_s)
        self.substeps = max(1, math.ceil(self.max_step_s / reduced.stable_step_s()))
        self.omega_b = 2 * np.pi / building.period_s
        self.zeta_b = operation.building_damping_ratio
        self.z_top = building.machine_room_height_m
        self._phi_top = float(building.shape(self.z_top))
        longest = reduced.parent.system.elevator.initial_length_m
        reach = []
        for s in self.sensors:
            if not 0 <= s.height_m <= building.height_m:
                raise ParameterError(
                    f"--{'rope-sensor' if s.kind == 'rope' else 'building'}-height",
                    s.height_m,
                    f"must be in [0, {building.height_m:g}] m, within the building",
                )
            if s.kind != "rope":
                reach.append(0.0)
                continue
            length = self.z_top - s.height_m  # the rope reaches the sensor for l >= this
            if length <= 0:
                raise ParameterError(
                    "--rope-sensor-height",
                    s.height_m,
                    f"must be below the machine room ({self.z_top:g} m), where the rope runs",
                )
            if length >= longest:
                raise ParameterError(
                    "--rope-sensor-height",
                    s.height_m,
                    f"must be above the car's lowest position ({self.z_top - longest:g} m): "
                    "the rope never reaches it",
                )
            reach.append(length)
        # per sensor, the shortest rope length at which it can measure (0: always)
        self.reach_m = tuple(reach)

    # -- the model ---------------------------------------------------------------------
    def ratio(self, height: Any) -> Any:
        """r(z) = φ(z/H)/φ(z_top/H) (CasADi or numbers)."""
        return self.building.shape_expression(height) / self._phi_top

    def _ends(self, x: Any, motion: Any, w: Any) -> Any:
        """(u_top, u̇_top, ü_top, u_car, u̇_car, ü_car) of the building's state."""
        b, b_dot = x[2 * self.m], x[2 * self.m + 1]
        b_ddot = -(self.omega_b**2) * b - 2 * self.zeta_b * self.omega_b * b_dot + w
        l, l_dot, l_ddot = motion[0], motion[1], motion[2]
        height = ca.SX.sym("z")
        r = self.ratio(height)
        dr = ca.jacobian(r, height)
        d2r = ca.jacobian(dr, height)
        at = ca.Function("ratio", [height], [r, dr, d2r])
        r, dr, d2r = at(self.z_top - l)
        r_dot = -dr * l_dot
        r_ddot = d2r * l_dot**2 - dr * l_ddot
        u_car = r * b
        u_car_dot = r * b_dot + r_dot * b
        u_car_ddot = r * b_ddot + 2 * r_dot * b_dot + r_ddot * b
        return ca.vertcat(b, b_dot, b_ddot, u_car, u_car_dot, u_car_ddot), b_ddot

    def xdot(self, x: Any, motion: Any, w: Any = 0, v: Any = None) -> Any:
        """dx/dt of the joint model (module docstring), ``w`` the building's noise and
        ``v`` (m) the rope's, both 0 for the mean."""
        m = self.m
        ends, b_ddot = self._ends(x, motion, w)
        rope = self.reduced.xdot(x[: 2 * m], motion, ends)
        if v is not None:
            rope = rope + ca.vertcat(ca.SX.zeros(m), v)
        return ca.vertcat(rope, x[2 * m + 1], b_ddot)

    @functools.cached_property
    def joint(self) -> ca.Function:
        """``joint(motion) -> (F, G)``: ẋ = F x + G (w, v)."""
        x = ca.SX.sym("x", self.size)
        motion = ca.SX.sym("motion", 3)
        noise = ca.SX.sym("noise", 1 + self.m)
        xdot = self.xdot(x, motion, noise[0], noise[1:])
        F = ca.jacobian(xdot, x)
        G = ca.jacobian(xdot, noise)
        return ca.Function("joint", [motion], [ca.substitute(F, noise, 0 * noise), G])

    def noise_intensity(self, length: Any) -> Any:
        """diag Q of (w, v): q_b = 4 ζ_b ω_b³ σ_b², q_j = 4 ζ ω_j³ l σ_r² (CasADi)."""
        op = self.operation
        qb = 4 * self.zeta_b * self.omega_b**3 * op.building_sway_rms_m**2
        zeta = self.reduced.parent.damping_ratio
        lam = self.reduced.eigenvalue_expression(length)
        omega3 = ca.power(ca.fmax(lam, 0), 1.5)
        qr = 4 * zeta * omega3 * length * op.rope_process_rms_m**2
        return ca.vertcat(qb, qr)

    # -- the sensors -------------------------------------------------------------------
    @functools.cached_property
    def _rope_rows(self) -> dict[int, Any]:
        """For each rope sensor: the table of l^(−1/2) ψ(ξ)ᵀ Φ(l) over the lengths that
        reach it."""
        out = {}
        basis = self.reduced.parent.basis
        lo, hi = self.reduced.range_m
        for k, s in enumerate(self.sensors):
            if s.kind != "rope":
                continue
            reach = self.reach_m[k]
            start = max(lo, 1.0001 * reach)

            def row(ls: np.ndarray, reach: float = reach) -> np.ndarray:
                Phi, _ = self.reduced.lift_matrices(ls)
                xi = np.clip(reach / ls, 0.0, 1.0)
                psi = np.array([basis.evaluate(np.array([x]), 0)[0] for x in xi])
                return np.einsum("kn,knm->km", psi, Phi) / np.sqrt(ls)[:, None]

            out[k] = fit_chebyshev(row, (start, hi), cut=1e-10, log=True)
        return out

    def measurement(self, length: Any) -> tuple[Any, Any]:
        """(H, reach): the sensors' rows at rope length ``length`` and, per sensor, 1 where
        it can measure (a rope sensor only while the rope reaches it), CasADi."""
        m = self.m
        rows, reach = [], []
        for k, s in enumerate(self.sensors):
            if s.kind == "acceleration":
                r = float(self.ratio(s.height_m))
                row = ca.horzcat(
                    ca.DM.zeros(1, 2 * m),
                    r * ca.DM([[-(self.omega_b**2), -2 * self.zeta_b * self.omega_b]]),
                )
                ok = 1
            elif s.kind == "displacement":
                row = ca.horzcat(ca.DM.zeros(1, 2 * m), ca.DM([[float(self.ratio(s.height_m)), 0]]))
                ok = 1
            else:
                table = self._rope_rows[k]
                xi = (self.z_top - s.height_m) / length
                h1 = 3 * xi**2 - 2 * xi**3  # the shift's σ1 (shift_functions)
                car_ratio = self.ratio(self.z_top - length)
                b_row = (1 - h1) + car_ratio * h1 - float(self.ratio(s.height_m))
                row = ca.horzcat(
                    table.expression(ca.fmax(length, table.range_m[0])).T,
                    ca.SX.zeros(1, m),
                    b_row,
                    0,
                )
                ok = length >= self.reach_m[k]
            rows.append(row)
            reach.append(ok)
        return ca.vertcat(*rows), ca.vertcat(*reach)

    # -- the step ----------------------------------------------------------------------
    @functools.cached_property
    def step(self) -> ca.Function:
        """``monitor_step(x, P, z, available, car, dt) -> (x, P, innovation)``: predict over
        ``dt`` <= :attr:`max_step_s` from the car's (l, l̇, l̈) at the step's start (l̈ held),
        then update with the sensors whose ``available`` is 1 (SX, no allocation in C)."""
        N, k = self.size, len(self.sensors)
        inputs = [
            ca.SX.sym("x", N),
            ca.SX.sym("P", N, N),
            ca.SX.sym("z", k),
            ca.SX.sym("available", k),
            ca.SX.sym("car", 3),
            ca.SX.sym("dt"),
        ]
        x, P, z, available, car, dt = inputs
        h = dt / self.substeps
        joint = self.joint
        eye = ca.SX.eye(N)

        def car_at(tau: Any) -> Any:
            return ca.vertcat(
                car[0] + car[1] * tau + 0.5 * car[2] * tau**2, car[1] + car[2] * tau, car[2]
            )

        for i in range(self.substeps):
            t0 = i * h
            F0, G0 = joint(car_at(t0))
            F1, _ = joint(car_at(t0 + h / 2))
            F2, _ = joint(car_at(t0 + h))
            K1 = F0
            K2 = ca.mtimes(F1, eye + h / 2 * K1)
            K3 = ca.mtimes(F1, eye + h / 2 * K2)
            K4 = ca.mtimes(F2, eye + h * K3)
            A = eye + h / 6 * (K1 + 2 * K2 + 2 * K3 + K4)  # RK4 of ẋ = F(t) x
            Q = ca.diag(self.noise_intensity(car_at(t0)[0]))
            x = ca.mtimes(A, x)
            P = ca.mtimes([A, P, A.T]) + h * ca.mtimes([G0, Q, G0.T])
        if k:
            H, reach = self.measurement(car_at(dt)[0])
            mask = available * reach
            H = ca.diag(mask) @ H
            noise = ca.vertcat(*[s.noise**2 for s in self.sensors])
            R = ca.diag(mask * noise + (1 - mask))
            innovation = mask * (z - ca.mtimes(H, x))
            S = ca.mtimes([H, P, H.T]) + R
            gain = ca.mtimes(P, ca.solve(S, H).T)  # P Hᵀ S⁻¹ (S symmetric)
            x = x + ca.mtimes(gain, innovation)
            J = eye - ca.mtimes(gain, H)
            P = ca.mtimes([J, P, J.T]) + ca.mtimes([gain, R - ca.diag(1 - mask), gain.T])
            P = 0.5 * (P + P.T)
        else:
            innovation = ca.SX.zeros(0)
        return ca.Function(
            "monitor_step",
            inputs,
            [ca.densify(x), ca.densify(P), ca.densify(innovation)],
            ["x", "P", "z", "available", "car", "dt"],
            ["x_next", "P_next", "innovation"],
        )

    # -- states and outputs ------------------------------------------------------------
    def initial(self) -> tuple[np.ndarray, np.ndarray]:
        """The estimate at the start: all at rest, the rope's modes with RMS
        ``initial_rope_sway_m`` (per mode, as l^(−1/2) η at the longest rope) and the
        building's mode with its stationary covariance (σ_b², (ω_b σ_b)²)."""
        op = self.operation
        l_hi = self.reduced.range_m[1]
        P = np.zeros((self.size, self.size))
        m = self.m
        lam = self.reduced.tables(np.array([l_hi]))["lam"][0]
        P[:m, :m] = np.eye(m) * l_hi * op.initial_rope_sway_m**2
        P[m : 2 * m, m : 2 * m] = np.diag(lam) * l_hi * op.initial_rope_sway_m**2
        P[2 * m, 2 * m] = op.building_sway_rms_m**2
        P[2 * m + 1, 2 * m + 1] = (self.omega_b * op.building_sway_rms_m) ** 2
        return np.zeros(self.size), P

    def frozen_matrix(self, length_m: float) -> np.ndarray:
        """F of the joint model with the car standing at ``length_m``."""
        F, _ = self.joint(ca.DM([length_m, 0.0, 0.0]))
        return np.asarray(F)

    def observability(self, length_m: float) -> Observability:
        """PBH test of each rope mode at ``length_m`` with the car standing, with the
        sensors that can measure there."""
        F = self.frozen_matrix(length_m)
        H, reach = (np.asarray(v) for v in self.measurement_function(length_m))
        mask = reach[:, 0]
        H = H * mask[:, None]
        m = self.m
        lam, V = np.linalg.eig(F[: 2 * m, : 2 * m])  # the rope's block: its own modes
        order = np.argsort(np.abs(lam.imag), kind="stable")
        observable, hidden, forgetting = [], [], {}
        scale = np.linalg.norm(H) if H.size else 0.0
        # a rope mode's eigenvector of the joint F: the rope block's vector, building part 0
        for rank, pair in enumerate(range(0, 2 * m, 2)):
            j = order[pair] if lam[order[pair]].imag >= 0 else order[pair + 1]
            v = np.concatenate([V[:, j], np.zeros(2)])
            seen = scale > 0 and np.linalg.norm(H @ v) > 1e-8 * scale * np.linalg.norm(v)
            (observable if seen else hidden).append(rank + 1)
            if not seen:
                rate = -lam[j].real
                forgetting[rank + 1] = float(1 / rate) if rate > 0 else math.inf
        building = bool(np.any(mask[[s.kind != "rope" for s in self.sensors]])) if H.size else False
        return Observability(float(length_m), observable, hidden, forgetting, building)

    @functools.cached_property
    def measurement_function(self) -> ca.Function:
        """``measurement(l) -> (H, reach)`` of :meth:`measurement` (SX)."""
        length = ca.SX.sym("l")
        H, reach = self.measurement(length)
        return ca.Function("measurement", [length], [H, reach])

    @functools.cached_property
    def _xi(self) -> np.ndarray:
        return np.linspace(0.0, 1.0, _OUTPUT_POINTS)

    @functools.cached_property
    def _psi(self) -> np.ndarray:
        return self.reduced.parent.basis.evaluate(self._xi, 0)  # (points, n)

    def output_matrix(self, length_m: float) -> np.ndarray:
        """C (points x size): the rope's displacement relative to the shaft wall,
        y(ξ) − u(z_top − ξ l), at :data:`_OUTPUT_POINTS` points ξ along the rope."""
        l = float(length_m)
        m = self.m
        Phi, _ = self.reduced.lift_matrices(np.array([l]))
        h0, h1 = shift_functions(self._xi).T
        heights = self.z_top - self._xi * l
        wall = self.building.shape(heights) / self._phi_top
        car = float(self.building.shape(self.z_top - l)) / self._phi_top
        C = np.zeros((self._xi.size, self.size))
        C[:, :m] = self._psi @ Phi[0] / np.sqrt(l)
        C[:, 2 * m] = h0 + car * h1 - wall
        return C

    def largest(self, x: np.ndarray, P: np.ndarray, length_m: float) -> tuple[float, float, float]:
        """The largest |y − u_wall| along the rope [m], where (down from the sheave) [m],
        and its standard deviation there [m]."""
        C = self.output_matrix(length_m)
        y = C @ x
        k = int(np.argmax(np.abs(y)))
        std = float(np.sqrt(max(C[k] @ P @ C[k], 0.0)))
        return float(abs(y[k])), float(self._xi[k] * length_m), std

    def predicted_peak(
        self, x: np.ndarray, length_m: float, horizon_s: float
    ) -> tuple[float, float]:
        """The largest |y − u_wall| along the rope over the next ``horizon_s`` of the mean
        motion with the car standing at ``length_m`` (the building's mode decaying at its
        own damping) [m], and when [s]: x(t) = exp(F t) x by F's eigenvectors, sampled at
        an eighth of the shortest period."""
        F = self.frozen_matrix(length_m)
        lam, V = np.linalg.eig(F)
        z = np.linalg.solve(V, x.astype(complex))
        C = self.output_matrix(length_m)
        M = (C @ V) * z[None, :]  # (points, size): each mode's part of y
        keep = np.abs(M).max(axis=0) > 1e-12 * max(np.abs(M).max(), 1e-300)
        if not keep.any():
            return 0.0, 0.0
        lam, M = lam[keep], M[:, keep]
        step = 2 * np.pi / max(np.abs(lam.imag).max(), 2 * np.pi / horizon_s) / 8
        t = np.arange(0.0, horizon_s + step, step)
        y = (np.exp(np.outer(t, lam)) @ M.T).real  # (times, points)
        k = np.unravel_index(int(np.argmax(np.abs(y))), y.shape)
        return float(abs(y[k])), float(t[k[0]])

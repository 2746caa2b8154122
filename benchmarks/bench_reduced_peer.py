"""The reduced method against the peer a careful SciPy user would write: the same physics
without the stiff boundary layers, a pinned tensioned beam in sines under DOP853.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_reduced_peer.py
        [--target prototype] [--peer-modes 20,80] [--reduced-modes 12,16,20]
        [--methods reduced,magnus]

The peer. A clamped beam under tension T behaves, away from its ends, like a pinned one on a
span shortened by δ = √(EI/T) at each end (the width of the clamped boundary layer). So the
cable is a pinned beam on x in [δ0, l − δ1], δ0 = √(EI/T(0)) at the sheave and δ1 = √(EI/T0a)
at the car, of length L = l − δ0 − δ1, with y = L^(-1/2) Σ q_i √2 sin(iπξ'), ξ' = (x − δ0)/L.
Its Galerkin equations are Eq. (58) of the sine basis (the matrices of ``CableModel(system,
n, "sine", bending_stiffness_N_m2=0)``) with l → L, the top-of-car tension → the tension at
the span's lower end, T0a + ρ (e g − l̈) δ1, and the bending term diag((iπ)⁴) EI/(ρ L⁴). The
end layers are quasi-static: δ0 and δ1 follow the current tension (l and l̈), but their rates
are left out of the kinematics (l̇ and l̈ of the span are those of the cable; on the
prototype's trip δ0 + δ1 is about 0.027 m and its rate below 3e-4 of the top speed). The sines have no boundary-layer modes, so the system
is not stiff and an explicit method with error control integrates it: solve_ivp DOP853,
rtol 1e-8, atol 1e-10 times the largest initial modal amplitude, a vectorised numpy
right-hand side. Its initial state is Eq. (62) projected on the span's sines, its energy
Eq. (61) over the span (the layers' share is left out), its particle at x = l − d.

The project's side: ``simulate(..., method=M)`` for each of ``--methods`` (``reduced``:
CVODES at rtol 1e-6; ``magnus``: the Magnus method at its default step) on the layered
basis of 40 functions in its lowest ``--reduced-modes`` frozen modes, each m after a
warm-up call that builds and compiles the reduced model (its time is printed apart; a
model compiled by an earlier run is read from the disk cache, so the warm-up is then
short).

Accuracy of both against the converged reference of ``bench_convergence.py`` (layered n = 44,
the Gauss method at an eighth of its default step, computed once per run): max |Δy| / max |y|
of the observed particle and max |ΔE| / max E over the trip, on the 1000 output intervals
of ``simulate``; and the peer at its smallest n against its largest. Times are wall clock of
one call (this machine's timings scatter by tens of percent).
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

import casadi as ca
import numpy as np
import scipy
from bench_simulation import profile_motion
from scipy.integrate import solve_ivp

from hoistcable.planning.catalog import named_profile
from hoistcable.planning.motion import car_motion
from hoistcable.symbolic import cable as cable_module
from hoistcable.symbolic import paper_case
from hoistcable.symbolic.cable import CableModel, initial_state
from hoistcable.symbolic.integrators import METHODS
from hoistcable.symbolic.simulation import gauss_step_s, quartic_disturbance, simulate
from hoistcable.symbolic.tension import top_of_car_tension

REFERENCE_MODES = 44
REDUCED_PARENT_MODES = 40


class Peer:
    """The pinned beam on the shortened span in n sines (module docstring)."""

    def __init__(self, system, profile, n: int) -> None:
        e = system.elevator
        self.n = n
        self.sine = CableModel(system, n, "sine", bending_stiffness_N_m2=0.0)
        self.A, self.C, self.D, self.E = (self.sine.matrix(k) for k in "ACDE")
        self.k4 = np.asarray(self.sine.integrals.bending, dtype=float)  # (iπ)⁴
        self.rho, self.EI = e.linear_density_kg_m, e.bending_stiffness_N_m2
        self.eg = e.gravity_sign * e.gravity_m_s2
        self.l0 = e.initial_length_m
        # T0a(l, l̈) is quadratic in l and linear in l̈ (Sec. 5): its exact coefficients
        ls = np.array([e.final_length_m, 0.5 * (e.final_length_m + self.l0), self.l0])
        at = [float(top_of_car_tension(system, x, 0.0)) for x in ls]
        per = [float(top_of_car_tension(system, x, 1.0)) - a for x, a in zip(ls, at, strict=True)]
        self.base, self.slope = np.polyfit(ls, at, 2), np.polyfit(ls, per, 2)
        self.motion = profile_motion(profile, self.l0)

    def span(self, l, l_ddot):
        """δ0 (sheave), the span L and the tension at the span's lower end, for the
        current l and l̈ (numbers or arrays)."""
        T_car = np.polyval(self.base, l) + np.polyval(self.slope, l) * l_ddot
        gradient = self.rho * (self.eg - l_ddot)  # dT/d(l − x)
        d0 = np.sqrt(self.EI / (T_car + gradient * l))
        d1 = np.sqrt(self.EI / T_car)
        return d0, l - d0 - d1, T_car + gradient * d1

    def coefficients(self, l, l_dot, l_ddot):
        """The seven coefficients of Eq. (58) on the span (G, H, I, C, E, D, F) per ρ."""
        _, L, T_end = self.span(l, l_ddot)
        a = l_dot / L
        return (
            2 * a,
            l_ddot / L - a * a,
            0.25 * a * a,
            -a * a,
            (self.eg - l_ddot) / L,
            T_end / (self.rho * L * L),
            self.EI / (self.rho * L**4),
        )

    def rhs(self, t: float, x: np.ndarray) -> np.ndarray:
        n = self.n
        q, qd = x[:n], x[n:]
        cG, cH, cI, cC, cE, cD, cF = self.coefficients(*self.motion(t))
        acc = (
            cG * (self.A @ qd)
            + cH * (self.A @ q)
            + cI * q
            + cC * (self.C @ q)
            + cE * (self.E @ q)
            + cD * (self.D @ q)
            + cF * (self.k4 * q)
        )
        return np.concatenate([qd, -acc])

    def initial_state(self, shape) -> np.ndarray:
        """Eq. (62) on the whole cable projected on the span's sines (the car at rest or
        moving: Eq. 60 with l̇ of the cable)."""
        l, l_dot, l_ddot = self.motion(0.0)
        d0, L, _ = self.span(l, l_ddot)
        return initial_state(self.sine.basis, L, -l_dot, lambda xi: shape((d0 + xi * L) / l))

    def solve(self, grid, shape, offset_m):
        """The trip on ``grid``: wall time, solve_ivp's result, the particle displacement at
        x = l − offset and the energy (Eq. 61 over the span)."""
        started = time.perf_counter()
        x0 = self.initial_state(shape)
        scale = float(np.max(np.abs(x0[: self.n])))
        sol = solve_ivp(
            self.rhs,
            (grid[0], grid[-1]),
            x0,
            method="DOP853",
            t_eval=grid,
            rtol=1e-8,
            atol=1e-10 * scale,
        )
        wall = time.perf_counter() - started
        motion = np.array([self.motion(float(t)) for t in grid]).T
        l, l_dot, l_ddot = motion
        d0, L, _ = self.span(l, l_ddot)
        q, qd = sol.y[: self.n].T, sol.y[self.n :].T
        xi = (l - offset_m - d0) / L
        y = np.sum(q * self.sine.basis.evaluate(xi, 0), axis=1) / np.sqrt(L)
        cG, _, cI, cC, cE, cD, cF = self.coefficients(l, l_dot, l_ddot)
        Sq = (
            -cI[:, None] * q
            - cC[:, None] * (q @ self.C.T)
            + cE[:, None] * (q @ self.E.T)
            + cD[:, None] * (q @ self.D.T)
            + cF[:, None] * (self.k4 * q)
        )
        energy = (
            0.5
            * self.rho
            * (np.sum(qd * qd, 1) + cG * np.sum(qd * (q @ self.A.T), 1) + np.sum(q * Sq, 1))
        )
        return wall, sol, y, energy


def header(argv: list[str]) -> None:
    source = Path(cable_module.__file__).resolve().parent
    try:
        commit = subprocess.run(
            ["git", "describe", "--always", "--dirty"],
            capture_output=True,
            text=True,
            cwd=source,
            check=False,
        ).stdout.strip()
    except OSError:
        commit = ""
    affinity = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else "?"
    print(f"machine: {platform.platform()}, {platform.processor() or platform.machine()}")
    print(
        f"CPUs: {os.cpu_count()} (usable {affinity}), OPENBLAS_NUM_THREADS="
        f"{os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}"
    )
    print(
        f"Python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}, "
        f"casadi {ca.__version__}, hoistcable from {source.parent} at {commit or '?'}"
    )
    print("command: " + " ".join([sys.executable, *argv]))


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--target", default="prototype")
    parser.add_argument("--peer-modes", default="20,80")
    parser.add_argument("--reduced-modes", default="12,16,20")
    parser.add_argument("--methods", default="reduced,magnus")
    args = parser.parse_args()
    header(sys.argv)

    case = paper_case()
    system = case.target(args.target)
    e = system.elevator
    profile = named_profile(case, "quintic", args.target)
    motion = car_motion(profile, e.initial_length_m)
    end = profile.end_time_s
    d = system.disturbance.particle_offset_m
    shape = quartic_disturbance(system.disturbance.amplitude_m)
    print(
        f"{args.target}, quintic trip 0-{end:g} s, l {e.initial_length_m:g} -> "
        f"{e.final_length_m:g} m, particle at x = l - {d:g} m, EI {e.bending_stiffness_N_m2:g} N m2"
    )

    reference_model = CableModel(system, REFERENCE_MODES, "layered")
    h = gauss_step_s(reference_model, e.final_length_m) / 8
    started = time.perf_counter()
    reference = simulate(reference_model, motion, end, method="gauss", step_s=h)
    print(
        f"reference: layered n = {REFERENCE_MODES}, Gauss, step {h:.3g} s: "
        f"{time.perf_counter() - started:.1f} s",
        flush=True,
    )
    grid = reference.time_s

    def errors(y, energy, y_ref=reference.particle_displacement_m, E_ref=reference.energy_J):
        return (
            float(np.max(np.abs(y - y_ref)) / np.max(np.abs(y_ref))),
            float(np.max(np.abs(energy - E_ref)) / np.max(E_ref)),
        )

    rows = []  # (label, wall s, displacement error, energy error, note)
    peers = {}
    for n in (int(v) for v in args.peer_modes.split(",")):
        peer = Peer(system, profile, n)
        wall, sol, y, energy = peer.solve(grid, shape, d)
        if not sol.success:
            print(f"peer n = {n}: solve_ivp failed: {sol.message}")
            continue
        peers[n] = (y, energy)
        dy, dE = errors(y, energy)
        rows.append((f"peer, sines n = {n}, DOP853", wall, dy, dE, f"nfev {sol.nfev}"))
        print(f"peer n = {n}: {wall:.2f} s, nfev {sol.nfev}", flush=True)
    if len(peers) > 1:
        small, large = min(peers), max(peers)
        dy, dE = errors(*peers[small], *peers[large])
        rows.append((f"peer n = {small} against peer n = {large}", float("nan"), dy, dE, ""))

    parent = CableModel(system, REDUCED_PARENT_MODES, "layered")
    for method in args.methods.split(","):
        if method not in METHODS:
            print(f"this hoistcable has no {method} method: its rows are left out")
            continue
        options = {"rtol": 1e-6} if method == "reduced" else {}
        for m in (int(v) for v in args.reduced_modes.split(",")):
            started = time.perf_counter()
            simulate(parent, motion, end, method=method, reduced_modes=m, **options)
            warm = time.perf_counter() - started
            started = time.perf_counter()
            run = simulate(parent, motion, end, method=method, reduced_modes=m, **options)
            wall = time.perf_counter() - started
            dy, dE = errors(run.particle_displacement_m, run.energy_J)
            note = f"warm-up {warm:.2f} s, steps {run.stats.get('nsteps', '?')}"
            if not run.success:
                note += ", FAILED: " + run.message
            label = f"{method}, layered {REDUCED_PARENT_MODES} -> m = {m}"
            rows.append((label, wall, dy, dE, note))
            print(f"{label}: {wall:.2f} s ({note})", flush=True)

    peer_small = next((r[1] for r in rows if r[0].startswith("peer, sines")), float("nan"))
    print()
    print(f"{'method':42} {'time [s]':>9} {'displ.':>9} {'energy':>9} {'peer/this':>9}  notes")
    for label, wall, dy, dE, note in rows:
        ratio = peer_small / wall if np.isfinite(wall) else float("nan")
        t = f"{wall:9.2f}" if np.isfinite(wall) else f"{'':>9}"
        r = f"{ratio:9.1f}" if np.isfinite(ratio) else f"{'':>9}"
        print(f"{label:42} {t} {dy:9.2e} {dE:9.2e} {r}  {note}")
    print("errors: max |dy| / max |y| at the particle, max |dE| / max E, against the reference")
    print(
        f"peer/this: the time of the peer at n = {min(peers) if peers else '?'} over the row's time"
    )


if __name__ == "__main__":
    main()

"""Time to the converged accuracy, side by side: the layered basis with the Gauss method
against SciPy's solve_ivp with the paper's clamped basis at the n where the clamped basis
first reaches 1 % in displacement (n = 200 when it never does).

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_goal.py [--targets prototype,model]
        [--scipy DOP853|none]

Accuracy against the reference of ``bench_convergence.py`` (layered n = 44, an eighth of the
default Gauss step): max |Δy| / max |y| of the observed particle and max |ΔE| / max E.
"""

from __future__ import annotations

import argparse
import platform
import time

import numpy as np
from bench_simulation import numpy_rhs
from scipy.integrate import solve_ivp

from hoistcable.planning.catalog import named_profile
from hoistcable.planning.motion import car_motion
from hoistcable.symbolic import paper_case
from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.simulation import (
    gauss_step_s,
    initial_modal_state,
    quartic_disturbance,
    simulate,
)

OURS = {"prototype": 22, "model": 18}
CLAMPED = {"prototype": 200, "model": 100}  # bench_convergence.py: first n within 1 %


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--targets", default="prototype,model")
    parser.add_argument("--scipy", default="DOP853", help="SciPy's method, or none to skip it")
    args = parser.parse_args()
    case = paper_case()
    print(f"machine: {platform.machine()}, Python {platform.python_version()}")
    for target in args.targets.split(","):
        system = case.target(target)
        e = system.elevator
        profile = named_profile(case, "quintic", target)
        motion = car_motion(profile, e.initial_length_m)
        end = profile.end_time_s
        reference_model = CableModel(system, 44, "layered")
        h = gauss_step_s(reference_model, e.final_length_m) / 8
        reference = simulate(reference_model, motion, end, method="gauss", step_s=h)

        def errors(y, energy):
            y_ref, E_ref = reference.particle_displacement_m, reference.energy_J
            return (
                np.max(np.abs(y - y_ref)) / np.max(np.abs(y_ref)),
                np.max(np.abs(energy - E_ref)) / np.max(E_ref),
            )

        model = CableModel(system, OURS[target], "layered")
        simulate(model, motion, end, intervals=10)  # the one-time build
        started, cpu = time.perf_counter(), time.process_time()
        ours = simulate(model, motion, end)
        ours_s, cpu = time.perf_counter() - started, time.process_time() - cpu
        dy, dE = errors(ours.particle_displacement_m, ours.energy_J)
        print(
            f"{target:10} layered n = {OURS[target]}, Gauss: {ours_s:8.2f} s ({cpu:.2f} s CPU), "
            f"displacement {dy:.2e}, energy {dE:.2e}",
            flush=True,
        )
        if args.scipy == "none":
            continue

        n = CLAMPED[target]
        clamped = CableModel(system, n)
        f = numpy_rhs(system, profile, n)
        x0 = initial_modal_state(
            n, e.initial_length_m, 0.0, quartic_disturbance(system.disturbance.amplitude_m), None
        )
        grid = ours.time_s
        scale = float(np.max(np.abs(x0[:n])))
        started = time.perf_counter()
        sol = solve_ivp(
            f, (0.0, end), x0, method=args.scipy, t_eval=grid, rtol=1e-6, atol=1e-8 * scale
        )
        scipy_s = time.perf_counter() - started
        q, qd = sol.y[:n].T, sol.y[n:].T
        xi = 1 - system.disturbance.particle_offset_m / ours.length_m
        y, _, _ = clamped.field_velocity(q, qd, ours.length_m, ours.length_dot_m_s, xi)
        motion_grid = np.vstack([ours.length_m, ours.length_dot_m_s, ours.length_ddot_m_s2])
        energy = np.asarray(clamped.energy.map(grid.size)(sol.y, motion_grid)).ravel()
        dy, dE = errors(y, energy)
        print(
            f"{target:10} clamped n = {n}, SciPy {args.scipy}: {scipy_s:8.2f} s, "
            f"displacement {dy:.2e}, energy {dE:.2e}, nfev {sol.nfev}; "
            f"time ratio {scipy_s / ours_s:.0f}x",
            flush=True,
        )


if __name__ == "__main__":
    main()

"""The cable simulation: hoistcable's CVODES (CasADi) against SciPy's solve_ivp with a
vectorised numpy right-hand side, at tolerances where both give the energy curve to 1e-6.

    python benchmarks/bench_simulation.py [--modes 10,30,60] [--targets prototype,model]

Prototype over its 38 s flight, model over the corresponding 0.79 s, 1000 output intervals.
The accuracy of every run is measured against a CVODES reference at rtol 1e-11. Times
are the best of ``--repeat`` wall-clock solves (this machine's timings scatter by up to
50 %), ours after a first solve that pays the symbolic build and any compilation.
"""

from __future__ import annotations

import argparse
import bisect
import os
import platform
import time

import casadi as ca
import numpy as np
from scipy.integrate import solve_ivp

from hoistcable.planning.catalog import named_profile
from hoistcable.planning.motion import car_motion
from hoistcable.symbolic.config import paper_case
from hoistcable.symbolic.scaling import Similarity
from hoistcable.symbolic.simulation import initial_modal_state, quartic_disturbance, simulate
from hoistcable.symbolic.tension import top_of_car_tension
from hoistcable.symbolic.trial_functions import modal_integrals

TARGET_ACCURACY = 1e-6


def profile_motion(profile, l0):
    """(l, l̇, l̈) at a time, in plain Python over the profile's polynomial pieces."""
    breaks = profile.breakpoints_s.tolist()
    coeffs = [profile._derivatives[k].tolist() for k in range(3)]
    end = profile.end_position_m

    def motion(t: float) -> tuple[float, float, float]:
        if t >= breaks[-1]:
            return l0 - end, 0.0, 0.0
        i = max(0, min(bisect.bisect_right(breaks, t) - 1, len(breaks) - 2))
        tau = t - breaks[i]
        out = []
        for k in range(3):
            acc = 0.0
            for c in reversed(coeffs[k][i]):
                acc = acc * tau + c
            out.append(acc)
        return l0 - out[0], -out[1], -out[2]

    return motion


def numpy_rhs(system, profile, n):
    """Right-hand side of Eq. (58) in numpy: five dense products, scalar coefficients."""
    m = modal_integrals(n)
    A, C, D, E = m.A, m.C, m.D, m.E
    z4 = m.roots**4
    e = system.elevator
    rho, EI, g, sign, l0 = (
        e.linear_density_kg_m,
        e.bending_stiffness_N_m2,
        e.gravity_m_s2,
        e.gravity_sign,
        e.initial_length_m,
    )
    # T0a(l, l̈) is quadratic in l and linear in l̈ (Sec. 5): its exact coefficients
    ls = np.array([e.final_length_m, 0.5 * (e.final_length_m + l0), l0])
    base = np.polyfit(ls, [float(top_of_car_tension(system, x, 0.0)) for x in ls], 2)
    slope = np.polyfit(
        ls,
        [
            float(top_of_car_tension(system, x, 1.0) - top_of_car_tension(system, x, 0.0))
            for x in ls
        ],
        2,
    )
    motion = profile_motion(profile, l0)

    def f(t: float, x: np.ndarray) -> np.ndarray:
        l, ld, ldd = motion(t)
        T0a = np.polyval(base, l) + np.polyval(slope, l) * ldd
        q, qd = x[:n], x[n:]
        alpha = ld / l
        force = (
            2 * rho * alpha * (A @ qd)
            + rho * (ldd / l - alpha**2) * (A @ q)
            + rho * alpha**2 * (0.25 * q - C @ q)
            + rho * (sign * g - ldd) / l * (E @ q)
            + T0a / l**2 * (D @ q)
            + EI / l**4 * (z4 * q)
        )
        return np.concatenate([qd, -force / rho])

    return f


TOLERANCES = (1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10)


def loosest(run, limit_s: float, tolerances=TOLERANCES) -> tuple[float, float, int, float]:
    """(rtol, seconds, steps, error) at the loosest tolerance whose energy error is within
    TARGET_ACCURACY, scanning from loose to tight; nan where none is (or time runs out)."""
    for rtol in tolerances:
        seconds, steps, error = run(rtol)
        if error <= TARGET_ACCURACY:
            return rtol, seconds, steps, error
        if seconds > limit_s:
            break
    return np.nan, np.nan, 0, np.nan


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--modes", default="10,30")
    parser.add_argument("--targets", default="prototype,model")
    parser.add_argument(
        "--limit", type=float, default=120.0, help="give a solver up beyond this [s]"
    )
    parser.add_argument("--repeat", type=int, default=2, help="best of this many solves")
    parser.add_argument("--scipy", default="DOP853,LSODA,BDF", help="SciPy methods to run")
    parser.add_argument(
        "--tolerances",
        default=",".join(f"{x:g}" for x in TOLERANCES),
        help="rtol values to scan, loose to tight (shorten it for large n)",
    )
    args = parser.parse_args()
    tolerances = tuple(float(x) for x in args.tolerances.split(","))
    case = paper_case()
    s = Similarity.between(case.prototype, case.model)
    print(
        f"machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, casadi {ca.__version__}"
    )
    print(
        f"each solver at the loosest rtol of {tolerances} that gives the energy to {TARGET_ACCURACY:g}"
    )
    print(
        f"{'target':10}{'n':>5}  {'method':26}{'rtol':>8}{'time [s]':>10}{'steps':>9}{'energy err':>12}{'speed-up':>10}"
    )
    from hoistcable.symbolic.galerkin import energy_function

    for target in args.targets.split(","):
        system = case.target(target)
        e = system.elevator
        profile = named_profile(case, "quintic", target)
        motion = car_motion(profile, e.initial_length_m)
        end = s.to_model("time", 38.0) if target == "model" else 38.0
        for n in (int(x) for x in args.modes.split(",")):
            ref = simulate(system, motion, end, modes=n, rtol=1e-11, backend="native")
            scale = np.max(np.abs(ref.energy_J))
            P = np.tile(
                [
                    [e.linear_density_kg_m],
                    [e.bending_stiffness_N_m2],
                    [e.gravity_m_s2],
                    [e.gravity_sign],
                ],
                (1, ref.time_s.size),
            )
            energy = energy_function(n).map(ref.time_s.size)

            def ours(backend: str):
                def run(rtol: float) -> tuple[float, int, float]:
                    simulate(
                        system, motion, end, modes=n, rtol=rtol, backend=backend
                    )  # builds once
                    best = np.inf
                    for _ in range(args.repeat):
                        t0 = time.perf_counter()
                        r = simulate(system, motion, end, modes=n, rtol=rtol, backend=backend)
                        best = min(best, time.perf_counter() - t0)
                    return (
                        best,
                        r.stats["nsteps"],
                        np.max(np.abs(r.energy_J - ref.energy_J)) / scale,
                    )

                return run

            x0 = initial_modal_state(
                n,
                e.initial_length_m,
                0.0,
                quartic_disturbance(system.disturbance.amplitude_m),
                None,
            )
            f = numpy_rhs(system, profile, n)

            def scipy_run(method: str):
                def run(rtol: float) -> tuple[float, int, float]:
                    seconds = np.inf
                    for _ in range(args.repeat):
                        t0 = time.perf_counter()
                        sol = solve_ivp(
                            f,
                            (0.0, end),
                            x0,
                            method=method,
                            t_eval=ref.time_s,
                            rtol=rtol,
                            atol=1e-2 * rtol * np.max(np.abs(x0[:n])),
                        )
                        seconds = min(seconds, time.perf_counter() - t0)
                        if seconds > args.limit:
                            break
                    if not sol.success:
                        return seconds, sol.nfev, np.inf
                    E = np.asarray(
                        energy(
                            sol.y,
                            ref.length_m[None],
                            ref.length_dot_m_s[None],
                            ref.length_ddot_m_s2[None],
                            ref.top_of_car_tension_N[None],
                            P,
                        )
                    ).ravel()
                    return seconds, sol.nfev, np.max(np.abs(E - ref.energy_J)) / scale

                return run

            rows = [("hoistcable CVODES, native", loosest(ours("native"), args.limit, tolerances))]
            if n <= 60:
                rows.append(("hoistcable CVODES, mx", loosest(ours("mx"), args.limit, tolerances)))
            if n <= 30:
                rows.append(
                    ("hoistcable CVODES, jit", loosest(ours("jit"), args.limit, tolerances))
                )
            for method in args.scipy.split(","):
                rows.append((f"scipy {method}", loosest(scipy_run(method), args.limit, tolerances)))
            scipy_times = [
                r[1][1] for r in rows if r[0].startswith("scipy") and np.isfinite(r[1][1])
            ]
            baseline = min(scipy_times) if scipy_times else np.nan
            for name, (rtol, seconds, steps, err) in rows:
                print(
                    f"{target:10}{n:>5}  {name:26}{rtol:>8.0e}{seconds:>10.3f}{steps:>9}{err:>12.1e}{baseline / seconds:>10.1f}",
                    flush=True,
                )


if __name__ == "__main__":
    main()

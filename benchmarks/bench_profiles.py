"""Evaluating movement profiles: the profile interface (vectorised numpy, and CasADi) against
sampling a ruckig trajectory point by point from Python (the baseline).

    python benchmarks/bench_profiles.py [--samples 1000000]

Prints one table; times are the best of 5 repeats, per million samples.
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import numpy as np
import ruckig

from hoistcable.planning.quintic import plan_quintic
from hoistcable.planning.ruckig_trajectory import plan_ruckig


def best_of(fn, repeats: int = 5) -> float:
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=1_000_000)
    n = parser.parse_args().samples
    quintic = plan_quintic(150.0, 5.0, 0.75, 1 / 6)
    cubic = plan_ruckig(150.0, 5.0, 0.75, 0.84375)
    t = np.linspace(0.0, 38.0, n)
    shuffled = np.random.default_rng(0).permutation(t)

    inp = ruckig.InputParameter(1)
    inp.current_position, inp.target_position = [0.0], [150.0]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [5.0], [0.75], [0.84375]
    trajectory = ruckig.Trajectory(1)
    ruckig.Ruckig(1).calculate(inp, trajectory)
    m = min(n, 100_000)
    baseline_t = t[:: max(1, n // m)][:m]

    def ruckig_loop() -> None:
        for tk in baseline_t:
            trajectory.at_time(float(tk))

    def all_four(profile, times):
        return lambda: profile.sample(times)

    f = quintic.casadi_function.map(n, "serial")
    rows = [
        ("ruckig at_time, Python loop (baseline; p, v, a)", best_of(ruckig_loop, 3) * n / m),
        ("quintic, numpy, sorted times (p, v, a, j)", best_of(all_four(quintic, t))),
        ("quintic, numpy, unsorted times (p, v, a, j)", best_of(all_four(quintic, shuffled))),
        ("ruckig as profile, numpy, sorted (p, v, a, j)", best_of(all_four(cubic, t))),
        ("quintic, casadi Function.map (p, v, a, j)", best_of(lambda: f(t.reshape(1, -1)), 3)),
    ]
    base = rows[0][1]
    print(
        f"machine: {platform.machine()}, {os.cpu_count()} cores, Python "
        f"{platform.python_version()}, numpy {np.__version__}, ruckig {ruckig.__version__}"
    )
    print(f"{n} samples\n")
    print(f"{'method':52}{'time [ms]':>12}{'speed-up':>10}")
    for name, seconds in rows:
        print(f"{name:52}{seconds * 1e3:12.1f}{base / seconds:10.1f}")


if __name__ == "__main__":
    main()

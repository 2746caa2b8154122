"""The design search of ``design --optimize``: how many candidates it screens and simulates
in how long, against the baseline of simulating every candidate (prototype and model,
as one ``compare`` per design would).

    HOISTCABLE_CACHE=$(mktemp -d) python benchmarks/bench_design_search.py [--config F]

With an empty cache (as above) every model's native library is compiled in the run, as a
user's first search of a new case does. The baseline is not run: it is the measured mean
time of one prototype and one model simulation times the number of candidates.
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import casadi as ca
import numpy as np

from hoistcable.analysis.comparison import simulate_prototype
from hoistcable.analysis.design_search import optimize_design
from hoistcable.symbolic.config import load_case, load_lab


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default=None)
    parser.add_argument("--modes", type=int, default=30)
    parser.add_argument("--max-simulations", type=int, default=200)
    args = parser.parse_args()
    case, lab = load_case(args.config), load_lab(args.config)
    print(
        f"machine: {platform.machine()}, {os.cpu_count()} cores, Python "
        f"{platform.python_version()}, numpy {np.__version__}, casadi {ca.__version__}"
    )
    print(f"case: {case.name}, n = {args.modes}")
    t0 = time.perf_counter()
    prototype = simulate_prototype(case, modes=args.modes)
    proto_s = time.perf_counter() - t0
    result = optimize_design(
        case, lab, modes=args.modes, max_simulations=args.max_simulations, prototype=prototype
    )
    simulating = result.wall_time_s - result.screening_time_s
    per_model = simulating / max(len(result.simulated), 1)
    baseline = result.screened * (proto_s + per_model)
    print(f"candidates screened by the checks  {result.screened}")
    print(f"feasible / simulated               {result.feasible} / {len(result.simulated)}")
    print(f"screening [s]                      {result.screening_time_s:.1f}")
    print(f"simulating [s]                     {simulating:.1f} ({per_model:.2f} s per design)")
    print(f"prototype, once [s]                {proto_s:.2f}")
    print(f"search in all [s]                  {result.wall_time_s + proto_s:.1f}")
    print(f"baseline, every candidate compared {baseline:.0f} s (estimated)")
    print(f"speed-up against the baseline      {baseline / (result.wall_time_s + proto_s):.1f}")
    if result.best is not None:
        print(f"best ε [%]                         {result.best.error_percent:.3f}")


if __name__ == "__main__":
    main()

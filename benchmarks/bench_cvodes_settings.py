"""CVODES settings for the cable, each against the kept one (Adams, functional iteration,
native kernel, atol = 1e-2 rtol max|q(0)|), on both targets at the same n.

    python benchmarks/bench_cvodes_settings.py [--modes 30] [--rtol 1e-7]

Energy errors are relative to the largest energy, against a run at rtol 1e-11. Times are
the best of two solves after a first one that pays the symbolic build and compilation.
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import casadi as ca
import numpy as np

from hoistcable.planning.catalog import named_profile
from hoistcable.planning.motion import car_motion
from hoistcable.symbolic.config import paper_case
from hoistcable.symbolic.scaling import Similarity
from hoistcable.symbolic.simulation import simulate

SETTINGS = (  # (label, keyword arguments, atol / (rtol max|q(0)|))
    ("adams, functional, native (kept)", {}, 1e-2),
    ("adams, functional, mx", {"backend": "mx"}, 1e-2),
    ("adams, functional, jit", {"backend": "jit"}, 1e-2),
    ("adams, newton, native", {"iteration": "newton"}, 1e-2),
    ("bdf, newton, native", {"method": "bdf"}, 1e-2),
    ("adams, functional, native, atol x100", {}, 1.0),
    ("bdf, newton, native, atol x100", {"method": "bdf"}, 1.0),
)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--modes", type=int, default=30)
    parser.add_argument("--rtol", type=float, default=1e-7)
    args = parser.parse_args()
    case = paper_case()
    s = Similarity.between(case.prototype, case.model)
    print(
        f"machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, casadi {ca.__version__}"
    )
    print(f"n = {args.modes}, rtol = {args.rtol:g}")
    print(
        f"{'target':10}  {'setting':38}{'time [s]':>9}{'steps':>9}{'f evals':>9}{'energy err':>12}{'ratio':>7}"
    )
    for target in ("prototype", "model"):
        system = case.target(target)
        motion = car_motion(
            named_profile(case, "quintic", target), system.elevator.initial_length_m
        )
        end = s.to_model("time", 38.0) if target == "model" else 38.0
        ref = simulate(system, motion, end, modes=args.modes, rtol=1e-11)
        scale = np.max(np.abs(ref.energy_J))
        q0 = np.max(np.abs(ref.q[0]))
        kept = None
        for label, kw, ratio in SETTINGS:
            opts = dict(modes=args.modes, rtol=args.rtol, atol=ratio * args.rtol * q0, **kw)
            simulate(system, motion, end, **opts)
            best = np.inf
            for _ in range(2):
                t0 = time.perf_counter()
                r = simulate(system, motion, end, **opts)
                best = min(best, time.perf_counter() - t0)
            kept = kept or best
            err = np.max(np.abs(r.energy_J - ref.energy_J)) / scale
            print(
                f"{target:10}  {label:38}{best:>9.3f}{r.stats['nsteps']:>9}{r.stats['nfevals']:>9}{err:>12.1e}{best / kept:>7.2f}",
                flush=True,
            )


if __name__ == "__main__":
    main()

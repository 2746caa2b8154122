"""The vibration-optimal profile (objective 1, E(T) at the quintic's 38 s): cost and gain
against n (cable modes in the NLP) and N (jerk intervals), the gain re-checked by CVODES
with more modes.

    python benchmarks/bench_optimal.py [--modes 10,30] [--intervals 40,80] [--check 60,100]

Times: the first solve of each (n, N) includes compiling the interval function (cached on
disk afterwards); a second solve shows the cached cost.
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import casadi as ca

from hoistcable.planning.optimal import optimize_profile, verify_optimal
from hoistcable.symbolic.config import paper_case


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--modes", default="10,30")
    parser.add_argument("--intervals", default="40,80")
    parser.add_argument("--check", default="60,100")
    args = parser.parse_args()
    system = paper_case().prototype
    checks = [int(x) for x in args.check.split(",")]
    print(
        f"machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, casadi {ca.__version__}"
    )
    head = (
        f"{'n':>4}{'N':>5}{'first [s]':>11}{'again [s]':>11}{'iters':>7}{'gain NLP':>10}"
        + "".join(f"{'gain n=' + str(c):>12}" for c in checks)
    )
    print(head)
    for n in (int(x) for x in args.modes.split(",")):
        for N in (int(x) for x in args.intervals.split(",")):
            t0 = time.perf_counter()
            optimize_profile(system, modes=n, intervals=N)
            first = time.perf_counter() - t0
            t0 = time.perf_counter()
            result = optimize_profile(system, modes=n, intervals=N)
            again = time.perf_counter() - t0
            gains = [verify_optimal(result, system, modes=c)["gain_percent"] for c in checks]
            nlp = result.summary()["gain_nlp_percent"]
            print(
                f"{n:>4}{N:>5}{first:>11.1f}{again:>11.1f}{result.iterations:>7}{nlp:>9.2f}%"
                + "".join(f"{g:>11.2f}%" for g in gains),
                flush=True,
            )


if __name__ == "__main__":
    main()

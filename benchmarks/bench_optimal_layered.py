"""The optimal profile at the paper's 38 s planned on the layered basis: IPOPT time and the
gain over the quintic, planned and re-simulated at twice the modes.

    .venv/bin/python benchmarks/bench_optimal_layered.py [--modes 12,18] [--intervals 40]
"""

from __future__ import annotations

import argparse

from hoistcable.planning.optimal import optimize_profile, verify_optimal
from hoistcable.symbolic import paper_case


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--modes", default="12,18")
    parser.add_argument("--intervals", type=int, default=40)
    args = parser.parse_args()
    case = paper_case()
    print("n  substeps  iterations  solve [s]  E(T) NLP [J]  gain planned  gain re-simulated")
    for n in (int(x) for x in args.modes.split(",")):
        r = optimize_profile(
            case.prototype, modes=n, basis="layered", intervals=args.intervals, max_iter=200
        )
        v = verify_optimal(r, case.prototype, modes=2 * n)
        print(
            f"{n:2d} {r.substeps:9d} {r.iterations:11d} {r.solve_time_s:10.1f} "
            f"{r.residual_energy_nlp_J:13.4f} {v['gain_nlp_percent']:12.2f} % "
            f"{v['gain_percent']:16.2f} %",
            flush=True,
        )


if __name__ == "__main__":
    main()

"""What shaping can and cannot do, measured: the time of the shaping account at the report's
settings, and the search for a comfortable optimum at 38 s whose residual energy for the
paper's disturbance, re-simulated at twice the modes, is 10 % below the quintic's with the
cruise's peak-to-peak acceleration (ISO 18738-1 as planning/metrics.py computes it) within
the default 0.1 m/s².

    python benchmarks/bench_shaping.py account [--modes 12] [--intervals 40]
    python benchmarks/bench_shaping.py goal --modes 12 --intervals 80 --jerk-variation 4 \\
        [--cruise-bound 0.1] [--acceleration-phase 10] [--max-iter 1500] [--save F.json]

``goal`` also prints the comfortable optimum's amplification over the states of the lowest
modes (best, mean, worst) beside the adiabatic ratio: the paper's disturbance can gain at
most what the best initial state gains.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time

import casadi as ca

from hoistcable.analysis.studies.shaping import residual_split, shaping_account
from hoistcable.planning.optimal import Comfort, optimize_profile, verify_optimal
from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.config import paper_case


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("what", choices=("account", "goal"))
    parser.add_argument("--modes", type=int, default=12)
    parser.add_argument("--intervals", type=int, default=40)
    parser.add_argument("--basis", default="layered")
    parser.add_argument("--cruise-bound", type=float, default=0.1, help="the NLP's, m/s²")
    parser.add_argument("--jerk-variation", type=float, default=2.0)
    parser.add_argument("--acceleration-phase", type=float, default=None)
    parser.add_argument("--max-iter", type=int, default=1500)
    parser.add_argument("--save", default=None)
    args = parser.parse_args()
    case = paper_case()
    print(
        f"machine: {platform.machine()}, {os.cpu_count()} cores, load "
        f"{os.getloadavg()[0]:.1f}, Python {platform.python_version()}, casadi {ca.__version__}"
    )
    if args.what == "account":
        started = time.perf_counter()
        data = shaping_account(
            case,
            modes=args.modes,
            basis=args.basis,
            intervals=args.intervals,
            progress=lambda s: print(f"{time.perf_counter() - started:7.1f} s  {s}", flush=True),
        )
        print(
            f"shaping_account: {time.perf_counter() - started:.1f} s wall, "
            f"{data['cpu_time_s']:.1f} s CPU"
        )
        for row in data["profiles"]:
            a = row["amplification_low_modes"]
            print(
                f"{row['key']:>12}  E(T) {row['residual_energy_J']:.4f} J  ratio "
                f"{row['ratio_simulated']:.4f} (adiabatic {row['ratio_adiabatic']:.4f}, profile "
                f"{row['profile_part_percent']:+.2f} %)  gain {row['gain_percent']:+.2f} %  "
                f"amplification mean {a['mean']:.4f} worst {a['worst']:.4f} best {a['best']:.4f}"
                f"  ε {row['epsilon_percent']:.2f} %  lab gain {row['lab_predicted_gain_percent']:+.2f}"
                f" % (prototype {row['lab_prototype_gain_percent']:+.2f} %)"
            )
        print(json.dumps({"lab": data["lab"], "adiabatic": data["adiabatic"]}))
        return
    comfort = Comfort(args.cruise_bound, args.jerk_variation, args.acceleration_phase)
    started = time.perf_counter()
    result = optimize_profile(
        case.prototype,
        modes=args.modes,
        basis=args.basis,
        intervals=args.intervals,
        comfort=comfort,
        max_iter=args.max_iter,
    )
    solve = time.perf_counter() - started
    check = verify_optimal(result, case.prototype)
    split = residual_split(CableModel(case.prototype, 2 * args.modes, args.basis), result.profile)
    a = split["amplification_low_modes"]
    if args.save:
        result.profile.save(args.save, force=True)
    print(
        json.dumps(
            {
                "modes": args.modes,
                "intervals": args.intervals,
                "cruise_bound_nlp_m_s2": args.cruise_bound,
                "jerk_variation": args.jerk_variation,
                "acceleration_phase_s": args.acceleration_phase,
                "iterations": result.iterations,
                "solve_s": round(solve, 1),
                "gain_nlp_percent": round(result.summary()["gain_nlp_percent"], 3),
                "gain_percent": round(check["gain_percent"], 3),
                "cruise_peak_to_peak_m_s2": round(
                    check["ride_quality"]["cruise_peak_to_peak_m_s2"], 4
                ),
                "ratio": round(split["ratio_simulated"], 4),
                "adiabatic_ratio": round(split["ratio_adiabatic"], 4),
                "best_state": round(a["best"], 4),
                "mean": round(a["mean"], 4),
                "worst": round(a["worst"], 4),
            }
        )
    )


if __name__ == "__main__":
    main()

"""The comfortable optimum against the unconstrained one and the structured optimum (the
seven-region family) at the paper's 38 s: residual
energy for the paper's disturbance in the NLP and re-simulated by CVODES at twice the
modes, against the quintic's, with the ride quality (ISO 18738-1) of each.

    python benchmarks/bench_comfort.py [--modes 10] [--intervals 40] [--objective final-energy]
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import casadi as ca

from hoistcable.planning.optimal import COMFORT, OBJECTIVES, optimize_profile, verify_optimal
from hoistcable.planning.structured import optimize_structured
from hoistcable.symbolic.config import paper_case


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--modes", type=int, default=10)
    parser.add_argument("--intervals", type=int, default=40)
    parser.add_argument("--objective", choices=OBJECTIVES, default="final-energy")
    args = parser.parse_args()
    system = paper_case().prototype
    print(
        f"machine: {platform.machine()}, {os.cpu_count()} cores, Python "
        f"{platform.python_version()}, casadi {ca.__version__}; objective {args.objective}, "
        f"n = {args.modes}, N = {args.intervals}, T = 38 s, check at n = {2 * args.modes}"
    )
    head = (
        f"{'profile':>22}{'solve [s]':>11}{'E NLP [J]':>12}{'quintic':>12}{'gain NLP':>10}"
        f"{'E check [J]':>13}{'quintic':>12}{'gain':>9}{'cruise p-p':>12}{'A95 acc':>9}"
        f"{'max j':>8}"
    )
    print(head)
    common = {"objective": args.objective, "modes": args.modes, "intervals": args.intervals}
    if args.objective == "min-time":
        raise SystemExit("min-time needs an energy bound; this benchmark compares at 38 s")
    runs = [
        ("free, comfort off", lambda: optimize_profile(system, **common)),
        ("free, comfort on", lambda: optimize_profile(system, comfort=COMFORT, **common)),
        ("structured", lambda: optimize_structured(system, **common)),
        (
            "structured, |j|<=1.5",
            lambda: optimize_structured(system, max_jerk_m_s3=1.5, **common),
        ),
    ]
    for label, solve in runs:
        started = time.perf_counter()
        r = solve()
        elapsed = time.perf_counter() - started
        c = verify_optimal(r, system)
        q = c["ride_quality"]
        print(
            f"{label:>22}{elapsed:>11.1f}{r.residual_energy_nlp_J:>12.4e}"
            f"{r.quintic_residual_energy_nlp_J:>12.4e}{r.summary()['gain_nlp_percent']:>9.2f}%"
            f"{c['residual_energy_J']:>13.4e}{c['quintic_residual_energy_J']:>12.4e}"
            f"{c['gain_percent']:>8.2f}%{q['cruise_peak_to_peak_m_s2']:>12.4f}"
            f"{q['a95_acceleration_m_s2']:>9.4f}{q['max_jerk_m_s3']:>8.4f}"
        )
    print(
        f"quintic: cruise p-p {c['quintic_ride_quality']['cruise_peak_to_peak_m_s2']:.4f} m/s²; "
        f"comfort bound {COMFORT.cruise_peak_to_peak_m_s2} m/s², jerk variation "
        f"<= {COMFORT.jerk_variation} x the quintic's"
    )


if __name__ == "__main__":
    main()

"""Re-planning from a measured rope state: the paper's prototype at 38 s on the layered basis,
comfort on. The first plan of the run (build and solve, from the quintic) is the baseline;
then the same built problem plans for other measured states, warm-started from the quintic
and from the last solution. Each state is estimated from displacements at three points.
Last, a family of optima planned once for the lowest three natural modes alone (and the
quintic) chooses a plan for each state from the exact E(T) of each member; its gain is set
beside the NLP optimum's for the same state.

    .venv/bin/python benchmarks/bench_measured_state.py [--modes 12] [--intervals 40]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from hoistcable.planning.measured_state import RopeMeasurement, estimate_modal_state, modal_state
from hoistcable.planning.optimal import COMFORT, optimize_profile, plan_family
from hoistcable.symbolic import paper_case
from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.simulation import quartic_disturbance


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--modes", type=int, default=12)
    parser.add_argument("--intervals", type=int, default=40)
    parser.add_argument("--max-iter", type=int, default=300)
    parser.add_argument("--warm-last", action="store_true", help="also warm-start from the last")
    args = parser.parse_args()
    system = paper_case().prototype
    l0 = system.elevator.initial_length_m
    model = CableModel(system, args.modes, "layered")
    x = np.array([0.25, 0.5, 0.8]) * l0
    xi = x / l0
    amplitude = system.disturbance.amplitude_m
    shapes = {
        "Eq. 62 at 3 points": quartic_disturbance(amplitude)(xi),
        "mode 2 + mode 3": amplitude * (np.sin(2 * np.pi * xi) + 0.5 * np.sin(3 * np.pi * xi)),
        "mode 1 - mode 2": amplitude * (np.sin(np.pi * xi) - 0.7 * np.sin(2 * np.pi * xi)),
    }
    states = {
        name: estimate_modal_state(model, RopeMeasurement(x, y)) for name, y in shapes.items()
    }
    common = {
        "modes": args.modes,
        "basis": "layered",
        "intervals": args.intervals,
        "duration_s": 38.0,
        "comfort": COMFORT,
        "max_iter": args.max_iter,
    }
    print(
        f"prototype, layered n = {args.modes}, N = {args.intervals}, T = 38 s, comfort on; "
        "states from 3 points"
    )
    print(
        f"{'state':22s} {'warm start':10s} {'build [s]':>9s} {'solve [s]':>9s} {'wall [s]':>9s} "
        f"{'iter':>5s} {'cond':>6s} {'gain NLP':>9s}"
    )
    plans = [(name, "quintic") for name in states]
    plans += [(name, "last") for name in states] if args.warm_last else []
    baseline = None
    gains = {}
    for name, warm in plans:
        started = time.perf_counter()
        r = optimize_profile(system, initial_state=states[name], warm_start=warm, **common)
        wall = time.perf_counter() - started
        baseline = baseline or wall
        gains.setdefault(name, r.summary()["gain_nlp_percent"])
        print(
            f"{name:22s} {r.info['warm_start']:10s} {r.build_time_s:9.2f} {r.solve_time_s:9.2f} "
            f"{wall:9.2f} {r.iterations:5d} {states[name].condition_number:6.2f} "
            f"{r.summary()['gain_nlp_percent']:8.2f} %  ({wall / baseline:.2f} of the cold plan)",
            flush=True,
        )
    V = model.frozen_modes(l0)[1]
    members = {f"mode {i + 1}": modal_state(model, 0.01 * V[:, i]) for i in range(3)}
    started = time.perf_counter()
    family = plan_family(system, members, **common)
    print(f"family of {len(family.names)} built in {time.perf_counter() - started:.1f} s")
    print(f"{'state':22s} {'choice':10s} {'plan [s]':>9s} {'gain family':>11s} {'gain NLP':>9s}")
    for name, state in states.items():
        started = time.perf_counter()
        r = family.plan(state)
        wall = time.perf_counter() - started
        choice = r.status.removeprefix("family member ").strip("'")
        print(
            f"{name:22s} {choice:10s} {wall:9.4f} "
            f"{r.summary()['gain_nlp_percent']:10.2f} % {gains[name]:8.2f} %  "
            f"({wall / baseline:.1e} of the cold plan)",
            flush=True,
        )


if __name__ == "__main__":
    main()

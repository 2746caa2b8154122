"""100 trips of different profiles through one built reduced model, in one process.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_reduced_trips.py [--trips 100]

The prototype's layered model (n = 40) in its lowest 12 frozen modes, built and compiled
by one warm-up trip; then quintics of the paper's travel whose β (the share of the
acceleration phases, Eq. 48) runs from 0.05 to 0.5, each simulated by ``simulate(...,
method="reduced")`` on 200 output intervals. The wall time of all of them and of one.
"""

from __future__ import annotations

import argparse
import platform
import time

import numpy as np

from hoistcable.planning.motion import car_motion
from hoistcable.planning.quintic import plan_quintic
from hoistcable.symbolic import paper_case
from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.simulation import simulate


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--trips", type=int, default=100)
    args = parser.parse_args()
    print(f"machine: {platform.machine()}, Python {platform.python_version()}")
    system = paper_case().prototype
    e = system.elevator
    model = CableModel(system, 40, "layered")
    profiles = [
        plan_quintic(e.travel_m, e.max_velocity_m_s, e.max_acceleration_m_s2, beta)
        for beta in np.linspace(0.05, 0.5, args.trips)
    ]

    def trip(profile) -> float:
        motion = car_motion(profile, e.initial_length_m)
        r = simulate(model, motion, profile.end_time_s, intervals=200, method="reduced", check=True)
        return float(r.energy_J[-1])

    started = time.perf_counter()
    trip(profiles[0])
    print(
        f"warm-up (tables and compilation, or the disk cache): {time.perf_counter() - started:.2f} s"
    )
    started = time.perf_counter()
    energies = [trip(p) for p in profiles]
    wall = time.perf_counter() - started
    print(
        f"{args.trips} trips: {wall:.2f} s, {wall / args.trips * 1e3:.0f} ms a trip; "
        f"arrival energy from {min(energies):.4g} to {max(energies):.4g} J"
    )


if __name__ == "__main__":
    main()

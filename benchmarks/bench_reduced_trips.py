"""100 trips of different profiles through one built reduced model, in one process.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_reduced_trips.py [--trips 100]
        [--methods reduced,magnus] [--reduced-modes 12,20]

The prototype's layered model (n = 40) in its lowest m frozen modes, built and compiled
by one warm-up trip; then quintics of the paper's travel whose β (the share of the
acceleration phases, Eq. 48) runs from 0.05 to 0.5, each simulated by ``simulate(...,
method=M)`` on 200 output intervals (the Magnus method at its default step). The wall
time of all of them and of one, for each method and m.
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
    parser.add_argument("--methods", default="reduced,magnus")
    parser.add_argument("--reduced-modes", default="12,20")
    args = parser.parse_args()
    print(f"machine: {platform.machine()}, Python {platform.python_version()}")
    system = paper_case().prototype
    e = system.elevator
    model = CableModel(system, 40, "layered")
    profiles = [
        plan_quintic(e.travel_m, e.max_velocity_m_s, e.max_acceleration_m_s2, beta)
        for beta in np.linspace(0.05, 0.5, args.trips)
    ]

    for method in args.methods.split(","):
        for m in (int(v) for v in args.reduced_modes.split(",")):

            def trip(profile, method=method, m=m) -> float:
                motion = car_motion(profile, e.initial_length_m)
                r = simulate(
                    model,
                    motion,
                    profile.end_time_s,
                    intervals=200,
                    method=method,
                    reduced_modes=m,
                    check=True,
                )
                return float(r.energy_J[-1])

            started = time.perf_counter()
            trip(profiles[0])
            warm = time.perf_counter() - started
            started = time.perf_counter()
            energies = [trip(p) for p in profiles]
            wall = time.perf_counter() - started
            print(
                f"{method}, m = {m}: warm-up {warm:.2f} s (tables and compilation, or the disk "
                f"cache); {args.trips} trips: {wall:.2f} s, {wall / args.trips * 1e3:.0f} ms a "
                f"trip; arrival energy from {min(energies):.4g} to {max(energies):.4g} J",
                flush=True,
            )


if __name__ == "__main__":
    main()

"""A trip under building sway against the same trip without it (the paper's prototype,
layered basis, Gauss method): the sheave end sways harmonically at the building's first
period T = 0.025 H (H = l0, the machine room at the top of the rope) with a linear mode
shape, so the car end moves by u_top (1 − l/H). Wall time of the integration after the
one-time build, best of three. ``--damping ZETA`` runs both with the modal damping of the
cable model (the damped Gauss step).

    .venv/bin/python benchmarks/bench_sway_trip.py [--modes 22] [--amplitude 0.1] [--damping 0]
"""

from __future__ import annotations

import argparse
import platform
import time

import casadi as ca
import numpy as np

from hoistcable.planning.catalog import named_profile
from hoistcable.planning.motion import car_motion
from hoistcable.symbolic import paper_case
from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.simulation import simulate


def sway(motion: ca.Function, height_m: float, amplitude_m: float) -> ca.Function:
    """(u_top, u̇_top, ü_top, u_car, u̇_car, ü_car) of a harmonic sway, linear mode shape."""
    t = ca.SX.sym("t")
    omega = 2 * np.pi / (0.025 * height_m)
    l = motion(t)[0]
    top = amplitude_m * ca.sin(omega * t)
    car = top * (1 - l / height_m)
    rows = []
    for u in (top, car):
        u_dot = ca.jacobian(u, t)
        rows += [u, u_dot, ca.jacobian(u_dot, t)]
    return ca.Function("sway", [t], [ca.vertcat(*rows)])


def best(run, repeat: int = 3) -> tuple[float, object]:
    times, result = [], None
    for _ in range(repeat):
        started = time.perf_counter()
        result = run()
        times.append(time.perf_counter() - started)
    return min(times), result


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--modes", type=int, default=22)
    parser.add_argument("--amplitude", type=float, default=0.1)
    parser.add_argument("--damping", type=float, default=0.0)
    args = parser.parse_args()
    case = paper_case()
    system = case.prototype
    e = system.elevator
    profile = named_profile(case, "quintic", "prototype")
    motion = car_motion(profile, e.initial_length_m)
    ends = sway(motion, e.initial_length_m, args.amplitude)
    model = CableModel(system, args.modes, "layered", damping_ratio=args.damping)
    end = profile.end_time_s
    simulate(model, motion, end, intervals=10)
    simulate(model, motion, end, intervals=10, ends=ends)
    plain_s, plain = best(lambda: simulate(model, motion, end))
    sway_s, swayed = best(lambda: simulate(model, motion, end, ends=ends))
    print(
        f"machine: {platform.machine()}, Python {platform.python_version()}, ζ = {args.damping:g}"
    )
    print(
        f"without sway: {plain_s:.3f} s (integration {plain.stats['wall_time_s']:.3f} s), "
        f"peak particle displacement {np.max(np.abs(plain.particle_displacement_m)):.4f} m"
    )
    print(
        f"with sway   : {sway_s:.3f} s (integration {swayed.stats['wall_time_s']:.3f} s), "
        f"peak particle displacement {np.max(np.abs(swayed.particle_displacement_m)):.4f} m, "
        f"energy at arrival {swayed.energy_J[-1]:.3g} J"
    )
    print(f"ratio {sway_s / plain_s:.2f}")


if __name__ == "__main__":
    main()

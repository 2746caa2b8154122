"""Convergence of the simulated trip in the basis and its size, and the time it takes.

The paper's trip (quintic, Eq. 62/63 start) with each basis and n; errors against a
reference: max over the trip of |Δy| of the observed particle over max |y|, and of |ΔE| over
max E. The reference is the layered basis at the largest n with an eighth of the default
Gauss step. Times are the integration's wall time after the one-time build.

    .venv/bin/python benchmarks/bench_convergence.py [--targets prototype,model]
"""

from __future__ import annotations

import argparse
import platform

import numpy as np

from hoistcable.planning.catalog import named_profile
from hoistcable.planning.motion import car_motion
from hoistcable.symbolic import paper_case
from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.simulation import gauss_step_s, simulate

RUNS = (
    ("layered", "gauss", (12, 18, 22, 26, 34)),
    ("clamped", "adams", (30, 60, 100)),
)
REFERENCE_N = 44


def errors(result, reference) -> tuple[float, float]:
    y, y_ref = result.particle_displacement_m, reference.particle_displacement_m
    E, E_ref = result.energy_J, reference.energy_J
    return (
        float(np.max(np.abs(y - y_ref)) / np.max(np.abs(y_ref))),
        float(np.max(np.abs(E - E_ref)) / np.max(E_ref)),
    )


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--targets", default="prototype,model")
    args = parser.parse_args()
    case = paper_case()
    print(f"machine: {platform.machine()}, Python {platform.python_version()}")
    print(
        f"{'target':10} {'basis':8} {'method':6} {'n':>4} {'disp err':>9} {'energy err':>10}"
        f" {'time [s]':>9} {'steps':>8}"
    )
    for target in args.targets.split(","):
        system = case.target(target)
        e = system.elevator
        profile = named_profile(case, "quintic", target)
        motion = car_motion(profile, e.initial_length_m)
        ref_model = CableModel(system, REFERENCE_N, "layered")
        h = gauss_step_s(ref_model, e.final_length_m) / 8
        reference = simulate(ref_model, motion, profile.end_time_s, method="gauss", step_s=h)
        print(
            f"{target:10} reference: layered n = {REFERENCE_N}, Gauss step {h:.3g} s, "
            f"{reference.stats['wall_time_s']:.2f} s",
            flush=True,
        )
        for basis, method, sizes in RUNS:
            for n in sizes:
                model = CableModel(system, n, basis)
                options = {"method": method}
                if method != "gauss":
                    options["rtol"] = 1e-8
                simulate(model, motion, profile.end_time_s, intervals=10, **options)  # build
                result = simulate(model, motion, profile.end_time_s, **options)
                dy, dE = errors(result, reference)
                print(
                    f"{target:10} {basis:8} {method:6} {n:4d} {dy:9.2e} {dE:10.2e}"
                    f" {result.stats['wall_time_s']:9.3f} {result.stats['nsteps']:8d}",
                    flush=True,
                )


if __name__ == "__main__":
    main()

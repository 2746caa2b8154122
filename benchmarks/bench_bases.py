"""Convergence of the trial-function bases in n at frozen length, and what they cost.

For each basis and n: the largest relative error of the first five frequencies against the
clamped tensioned beam of Appendix A (Eq. A.2, uniform T = T0, no gravity) at l_end, at the
geometric mean length and at l0; the highest frequency of the model (which sets an explicit
integrator's step); how far the basis is from orthonormal (max |∫ψ_k ψ_i − δ_ki| by its
quadrature; the model assumes the identity mass matrix); and, with --simulate, the wall time and step count of the paper's trip.

    .venv/bin/python benchmarks/bench_bases.py [--simulate]
"""

from __future__ import annotations

import argparse
import platform
import time

import numpy as np

from hoistcable.planning.catalog import named_profile
from hoistcable.planning.motion import car_motion
from hoistcable.symbolic import paper_case
from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.frequencies import fixed_beam_frequencies
from hoistcable.symbolic.simulation import simulate

SIZES = {
    "clamped": (10, 20, 30, 60, 100),
    "layered": (12, 18, 22, 26, 30, 34, 38, 44, 52),
    "legendre": (20, 40, 60, 90, 120),
}


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--simulate", action="store_true")
    args = parser.parse_args()
    case = paper_case()
    print(f"machine: {platform.machine()}, Python {platform.python_version()}")
    print(
        f"{'target':10} {'basis':8} {'n':>4} {'err l_end':>10} {'err mid':>10} {'err l0':>10}"
        f" {'ω_max l_end':>12} {'orthonormal':>11}" + ("  sim [s]  steps" if args.simulate else "")
    )
    for target in ("prototype", "model"):
        system = case.target(target)
        e = system.elevator
        lengths = (
            e.final_length_m,
            np.sqrt(e.final_length_m * e.initial_length_m),
            e.initial_length_m,
        )
        profile = named_profile(case, "quintic", target)
        motion = car_motion(profile, e.initial_length_m)
        for basis, sizes in SIZES.items():
            for n in sizes:
                model = CableModel(system, n, basis)
                errors = []
                for l in lengths:
                    got = model.frozen_frequencies_Hz(l, tension_N=e.nominal_tension_N)
                    exact = fixed_beam_frequencies(
                        e.nominal_tension_N, e.linear_density_kg_m, e.bending_stiffness_N_m2, l, 5
                    )
                    errors.append(np.max(np.abs(got[:5] / exact - 1)))
                top = 2 * np.pi * model.frozen_frequencies_Hz(e.final_length_m)[-1]
                line = f"{target:10} {basis:8} {n:4d} " + " ".join(f"{x:10.1e}" for x in errors)
                b = model.basis
                psi = b.evaluate(b.nodes, 0)
                gram = psi.T @ (b.weights[:, None] * psi)
                line += f" {top:12.3g} {np.max(np.abs(gram - np.eye(n))):11.1e}"
                if args.simulate and n <= 30:
                    simulate(model, motion, profile.end_time_s, intervals=10)  # build
                    started = time.perf_counter()
                    r = simulate(model, motion, profile.end_time_s, rtol=1e-7)
                    line += f"  {time.perf_counter() - started:7.2f}  {r.stats['nsteps']}"
                print(line, flush=True)


if __name__ == "__main__":
    main()

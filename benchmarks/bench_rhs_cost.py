"""Cost of one right-hand side inside CVODES against n: the native kernel, CasADi's VM
(mx) and, for scale, the numpy right-hand side of the SciPy baseline outside any solver.

    python benchmarks/bench_rhs_cost.py [--modes 2,10,30,60,100,150]

CVODES integrates the frozen prototype at its final length (constant coefficients) with
Adams and functional iteration; "per f eval" is the solve time over the number of
right-hand sides, so it includes CVODES's own work and CasADi's call overhead. n = 2
shows that floor. numpy: the six products and the coefficients of benchmarks'
bench_simulation.numpy_rhs, per call from Python.
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import casadi as ca
import numpy as np

from hoistcable.symbolic.config import paper_case
from hoistcable.symbolic.galerkin import modal_ode
from hoistcable.symbolic.native import coefficients, kernel
from hoistcable.symbolic.trial_functions import modal_integrals


def per_feval_us(rhs: ca.MX, x: ca.MX, t: ca.MX, x0: np.ndarray, end_s: float) -> tuple[float, int]:
    options = {
        "reltol": 1e-7,
        "abstol": 1e-11,
        "nonlinear_solver_iteration": "functional",
        "linear_multistep_method": "adams",
        "max_num_steps": 10**7,
    }
    grid = np.linspace(0, end_s, 11)[1:]
    integrator = ca.integrator("probe", "cvodes", {"x": x, "t": t, "ode": rhs}, 0.0, grid, options)
    best = np.inf
    for _ in range(3):
        t0 = time.perf_counter()
        integrator(x0=x0)
        best = min(best, time.perf_counter() - t0)
    fevals = integrator.stats()["nfevals"]
    return 1e6 * best / fevals, fevals


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--modes", default="2,10,30,60,100,150")
    args = parser.parse_args()
    e = paper_case().prototype.elevator
    p = [e.linear_density_kg_m, e.bending_stiffness_N_m2, e.gravity_m_s2, e.gravity_sign]
    state = (e.final_length_m, 0.0, 0.0, e.nominal_tension_N)
    c = ca.DM([float(v) for v in coefficients(*state, p)])
    print(
        f"machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, casadi {ca.__version__}"
    )
    print(
        f"{'n':>5}{'f evals':>10}{'native [us]':>13}{'mx [us]':>10}{'numpy [us]':>12}{'mx/native':>11}"
    )
    for n in (int(v) for v in args.modes.split(",")):
        x, t = ca.MX.sym("x", 2 * n), ca.MX.sym("t")
        x0 = np.zeros(2 * n)
        x0[0] = 0.01
        end = 2.0  # seconds of the frozen cable; enough steps to time
        native_us, fevals = per_feval_us(kernel(n)(x, c), x, t, x0, end)
        mx_us, _ = per_feval_us(modal_ode(n)(x, *state, ca.DM(p)), x, t, x0, end)
        m = modal_integrals(n)
        A, C, D, E, z4 = m.A, m.C, m.D, m.E, m.roots**4
        k = np.asarray(c).ravel()
        xv = np.random.default_rng(0).normal(size=2 * n)

        def f(xv=xv, A=A, C=C, D=D, E=E, z4=z4, k=k, n=n):
            q, qd = xv[:n], xv[n:]
            force = (
                k[0] * (A @ qd)
                + k[1] * (A @ q)
                + k[2] * q
                + k[3] * (C @ q)
                + k[4] * (E @ q)
                + k[5] * (D @ q)
                + k[6] * (z4 * q)
            )
            return np.concatenate([qd, -force])

        calls = 20000
        t0 = time.perf_counter()
        for _ in range(calls):
            f()
        numpy_us = 1e6 * (time.perf_counter() - t0) / calls
        print(
            f"{n:>5}{fevals:>10}{native_us:>13.2f}{mx_us:>10.2f}{numpy_us:>12.2f}{mx_us / native_us:>11.1f}",
            flush=True,
        )


if __name__ == "__main__":
    main()

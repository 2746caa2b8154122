"""What an optimal-profile NLP on the reduced model would pay an iteration: E(T) of the
paper's trip and its gradient in the motion through a chain of explicit RK4 steps of the
reduced model (layered n = 40 in m frozen modes), compiled once, in one call each.

    cd benchmarks && OPENBLAS_NUM_THREADS=1 ../.venv/bin/python bench_reduced_nlp_cost.py

The gradient in the motion data stands for the gradient in the controls, which reach the
cable only through the motion. The NLP on the model itself (layered n = 12, Gauss steps,
N = 40) takes about 4 s a whole solve (benchmarks/RESULTS.md, optimal profiles on the layered
basis), so one figure here against that says whether the reduced model can make the NLP
faster.
"""

import time

import casadi as ca
import numpy as np
from bench_simulation import profile_motion

from hoistcable.planning.catalog import named_profile
from hoistcable.symbolic import paper_case
from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.compiled import compiled
from hoistcable.symbolic.reduced import reduced_model

MODES, STEP_S = 10, 0.019  # RK4 is stable at m = 10 up to 22 ms on the prototype


def main() -> None:
    case = paper_case()
    system = case.prototype
    e = system.elevator
    profile = named_profile(case, "quintic", "prototype")
    plain = profile_motion(profile, e.initial_length_m)
    reduced = reduced_model(CableModel(system, 40, "layered"), MODES)
    count = round(profile.end_time_s / STEP_S)
    h = profile.end_time_s / count
    x, columns, hs = ca.SX.sym("x", 2 * MODES), ca.SX.sym("motion", 3, 3), ca.SX.sym("h")
    step = ca.Function("step", [x, columns, hs], [reduced.rk4_expression(x, columns, hs)])
    x0, data = ca.MX.sym("x0", 2 * MODES), ca.MX.sym("d", 3, 3 * count)
    final = step.mapaccum("trip", count)(x0, data, ca.DM.ones(1, count) * h)[:, -1]
    energy = reduced.energy(final, ca.DM([e.final_length_m, 0, 0]))
    started = time.perf_counter()
    value = compiled(ca.Function("f", [x0, data], [energy]), expand=False, derivatives=())
    gradient = compiled(
        ca.Function("g", [x0, data], [energy, ca.gradient(energy, data)]),
        expand=False,
        derivatives=(),
    )
    build = time.perf_counter() - started
    t = np.arange(count) * h
    samples = np.array([plain(v) for v in np.concatenate([t, t + h / 2, t + h])])
    motion = samples.reshape(3, count, 3).transpose(2, 1, 0).reshape(3, 3 * count)
    start = np.zeros(2 * MODES)
    start[0] = 0.01
    walls = {}
    for name, function in (("E(T)", value), ("E(T) and its gradient", gradient)):
        function(start, motion)
        started = time.perf_counter()
        for _ in range(3):
            function(start, motion)
        walls[name] = (time.perf_counter() - started) / 3
    print(
        f"reduced m = {MODES}, RK4 at {h * 1e3:.3g} ms, {count} steps: build {build:.1f} s; "
        + ", ".join(f"{k} {v * 1e3:.1f} ms" for k, v in walls.items())
    )


if __name__ == "__main__":
    main()

"""The reduced model by a fixed-step RK4 over the whole trip in one compiled call, against
CVODES (the reduced method) in the same run: how far an explicit step at a controller's
step size goes towards the speed goals (a trip in 50 ms, 100 trips in 2 s).

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_reduced_rk4.py
        [--reduced-modes 12,16] [--steps-ms 17,5,2]

The prototype's quintic trip (0-38 s). The parent: layered n = 40. For each m the exported
form's step, :meth:`symbolic.reduced.ReducedModel.rk4_expression` (the motion at t, t + h/2
and t + h), accumulated over the trip by CasADi's ``mapaccum`` and compiled once (the
motion on the fine grid is data, evaluated in numpy); its time is one call after the
build (the least of three). Accuracy of both against the converged reference of ``bench_reduced_peer.py``
(layered n = 44, Gauss at an eighth of its default step): max |Δy| / max |y| of the
observed particle on 1000 output intervals, and max |ΔE| / max E.
"""

from __future__ import annotations

import argparse
import platform
import time

import casadi as ca
import numpy as np
from bench_simulation import profile_motion

from hoistcable.planning.catalog import named_profile
from hoistcable.planning.motion import car_motion
from hoistcable.symbolic import paper_case
from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.compiled import compiled
from hoistcable.symbolic.reduced import reduced_model
from hoistcable.symbolic.simulation import gauss_step_s, quartic_disturbance, simulate

REFERENCE_MODES = 44
PARENT_MODES = 40
OUTPUTS = 1000


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--reduced-modes", default="12,16")
    parser.add_argument("--steps-ms", default="17,5,2")
    args = parser.parse_args()
    print(f"machine: {platform.machine()}, Python {platform.python_version()}")
    case = paper_case()
    system = case.prototype
    e = system.elevator
    profile = named_profile(case, "quintic", "prototype")
    motion = car_motion(profile, e.initial_length_m)
    end = profile.end_time_s
    d = system.disturbance.particle_offset_m

    reference_model = CableModel(system, REFERENCE_MODES, "layered")
    h_ref = gauss_step_s(reference_model, e.final_length_m) / 8
    reference = simulate(
        reference_model, motion, end, method="gauss", step_s=h_ref, intervals=OUTPUTS
    )
    grid = reference.time_s
    y_ref, E_ref = reference.particle_displacement_m, reference.energy_J
    plain = profile_motion(profile, e.initial_length_m)
    parent = CableModel(system, PARENT_MODES, "layered")
    shape = quartic_disturbance(system.disturbance.amplitude_m)
    x0 = parent.initial_state(e.initial_length_m, 0.0, shape)

    print(f"{'run':34} {'time [ms]':>10} {'displ.':>9} {'energy':>9}  notes")
    for m in (int(v) for v in args.reduced_modes.split(",")):
        reduced = reduced_model(parent, m)
        run = simulate(parent, motion, end, method="reduced", reduced_modes=m, rtol=1e-6,
                       intervals=OUTPUTS)  # fmt: skip
        started = time.perf_counter()
        run = simulate(parent, motion, end, method="reduced", reduced_modes=m, rtol=1e-6,
                       intervals=OUTPUTS)  # fmt: skip
        wall = time.perf_counter() - started
        dy = np.max(np.abs(run.particle_displacement_m - y_ref)) / np.max(np.abs(y_ref))
        dE = np.max(np.abs(run.energy_J - E_ref)) / np.max(E_ref)
        print(f"{f'CVODES reduced m = {m}':34} {wall * 1e3:10.1f} {dy:9.2e} {dE:9.2e}")
        stable = reduced.stable_step_s()
        start = reduced.project(x0, e.initial_length_m, 0.0).state
        x = ca.SX.sym("x", 2 * m)
        columns = ca.SX.sym("motion", 3, 3)
        h = ca.SX.sym("h")
        step = ca.Function("step", [x, columns, h], [reduced.rk4_expression(x, columns, h)])
        for h_ms in (float(v) for v in args.steps_ms.split(",")):
            count = int(np.ceil(end / (h_ms * 1e-3) / OUTPUTS)) * OUTPUTS  # whole steps per output
            hh = end / count
            if hh > stable:
                print(
                    f"{f'RK4 m = {m}, h = {hh * 1e3:.3g} ms':34} {'':>10} unstable (> {stable * 1e3:.3g} ms)"
                )
                continue
            trip = compiled(step.mapaccum("trip", count, [0], [0]), expand=False, derivatives=())
            t = np.arange(count) * hh
            samples = np.array([plain(v) for v in np.concatenate([t, t + hh / 2, t + hh])])
            data = samples.reshape(3, count, 3).transpose(2, 1, 0).reshape(3, 3 * count)
            steps = np.full((1, count), hh)
            trip(start, data, steps)  # warm
            walls = []
            for _ in range(3):  # the least of three calls
                started = time.perf_counter()
                states = np.asarray(trip(start, data, steps))
                walls.append(time.perf_counter() - started)
            wall = min(walls)
            states = np.hstack([start[:, None], states])[:, :: count // OUTPUTS]
            l, ld, ldd = (np.array(v) for v in zip(*(plain(v) for v in grid), strict=True))
            q = reduced.lift(states, l, ld)
            n = parent.n
            y, _, _ = parent.field_velocity(q[:n].T, q[n:].T, l, ld, 1.0 - d / l)
            E = reduced.energy_J(states, np.vstack([l, ld, ldd]))
            dy = np.max(np.abs(y - y_ref)) / np.max(np.abs(y_ref))
            dE = np.max(np.abs(E - E_ref)) / np.max(E_ref)
            label = f"RK4 m = {m}, h = {hh * 1e3:.3g} ms"
            print(f"{label:34} {wall * 1e3:10.1f} {dy:9.2e} {dE:9.2e}  {count} steps")


if __name__ == "__main__":
    main()

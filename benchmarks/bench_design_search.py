"""The design search of ``design --optimize``: candidates screened and simulated, the wall
time of the search through the sweep engine (two local workers) against the same search
run serially in this process in the same run, and with ``--check-modes`` how well the
search's ε (layered basis, its n, the prototype's step) ranks the designs against a finer
simulation. ``--objective`` searches for any objective of the registry (every design's
model built in its call, as in ``design --optimize``); each time is printed with the load
average of the machine at its end, which is shared with other jobs.

    HOISTCABLE_CACHE=$(mktemp -d) python benchmarks/bench_design_search.py [--config F]
        [--objective epsilon|gain|sway|frequency] [--speed-samples N] [--no-serial]

``--space N`` scores instead every set of hardware of the lab (the pulley and gear aside:
they change the checks, not the dynamics) at N car speeds from the fully scaled model's up
to the lab's fastest, the checks ignored (only designs whose band goes slack or whose
particle leaves the band are left out): what the lab's design space can reach on every
objective at all, and which checks stand in the way.

With an empty cache (as above) every design's compiled Gauss step is built in the run, as
on a user's first search of a new case; the serial run comes second and finds them built,
so the ratio is against the serial search with a warm cache (the harder baseline).
``--check-modes N`` re-simulates every simulated design at N modes with the same step
rule, and the best few and the references also with the default Gauss step
(:func:`~symbolic.simulation.gauss_step_s`).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import platform
import sys
import time

import casadi as ca
import numpy as np

from hoistcable.analysis.design.checks import (
    check_design,
    design_from_case_model,
    design_profile,
    model_system,
)
from hoistcable.analysis.design.objectives import OBJECTIVES, Setting, prepare
from hoistcable.analysis.design.search import (
    SEARCH_BASIS,
    SEARCH_MODES,
    SPEED_SAMPLES,
    DesignChoice,
    Scoring,
    fully_scaled_speed_m_s,
    hardware,
    not_runnable,
    optimize_design,
    predicted_error_percent,
    score_design,
    speed_range_m_s,
)
from hoistcable.analysis.studies.comparison import compare_with_prototype_result, simulate_prototype
from hoistcable.analysis.sweeps.fanout import fan_out
from hoistcable.symbolic.config import load_case, load_lab
from hoistcable.symbolic.scaling import practical_model


def _ranks(values: list[float]) -> np.ndarray:
    return np.argsort(np.argsort(values)).astype(float)


def _rescore(task: tuple) -> float:
    """ε of a system against a prototype run; step None: the default Gauss step."""
    case, system, prototype, modes, default_step = task
    if not default_step:
        return predicted_error_percent(case, system, prototype, modes=modes)
    comparison = compare_with_prototype_result(
        dataclasses.replace(case, model=system),
        prototype,
        modes=modes,
        model_profile=design_profile(case, system),
    )
    return comparison.energy_error_percent


def _space(case, lab, setting, prepared, speeds: int, workers: int) -> None:
    """Every set of hardware at ``speeds`` speeds, checks ignored (module docstring)."""
    fastest: dict[tuple, DesignChoice] = {}  # the dynamics' parameters -> the fastest drive
    for h in hardware(lab):
        key = (h.material, h.band_width_m, h.band_thickness_m, h.initial_length_m, h.car_mass_kg)
        top = speed_range_m_s(case, lab, h)[1]
        if key not in fastest or top > speed_range_m_s(case, lab, fastest[key])[1]:
            fastest[key] = h
    tasks, rows = [], []
    for h in fastest.values():
        top = speed_range_m_s(case, lab, h)[1]
        slowest = fully_scaled_speed_m_s(case, h.initial_length_m)
        for v in np.geomspace(slowest, top, speeds):
            choice = dataclasses.replace(h, car_speed_m_s=float(v))
            design = choice.build(case, lab)
            if not_runnable(case, design, lab):
                continue
            checks = check_design(case, design, lab)
            rows.append((choice, [c.name for c in checks if not c.ok]))
            tasks.append(Scoring(case, design.system, tuple(OBJECTIVES), prepared, setting, ""))
    t0 = time.perf_counter()
    outcomes = fan_out(score_design, tasks, workers=workers)
    print(
        f"space: {len(tasks)} designs scored on every objective in "
        f"{time.perf_counter() - t0:.0f} s {_load()}"
    )
    for name in OBJECTIVES:
        ranked = sorted(
            (
                (o.value[name]["value"], c, f)
                for o, (c, f) in zip(outcomes, rows, strict=True)
                if o.ok
            ),
            key=lambda row: row[0],
        )
        print(f"least {name} error, checks ignored:")
        for value, choice, fails in ranked[:3]:
            print(f"  {value:8.3f} %  {choice}  fails {', '.join(fails) or 'nothing'}")


def _load() -> str:
    return f"(load {os.getloadavg()[0]:.1f})"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default=None)
    parser.add_argument("--objective", choices=list(OBJECTIVES), default="epsilon")
    parser.add_argument("--modes", type=int, default=SEARCH_MODES)
    parser.add_argument("--basis", default=SEARCH_BASIS)
    parser.add_argument("--max-simulations", type=int, default=200)
    parser.add_argument("--speed-samples", type=int, default=SPEED_SAMPLES)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--no-serial", action="store_true", help="skip the serial baseline")
    parser.add_argument("--check-modes", type=int, default=0)
    parser.add_argument("--check-default-step", type=int, default=3, metavar="K")
    parser.add_argument("--space", type=int, default=0, metavar="N")
    args = parser.parse_args()
    case, lab = load_case(args.config), load_lab(args.config)
    print(
        f"machine: {platform.machine()}, {os.cpu_count()} cores, load average "
        f"{os.getloadavg()[0]:.1f}, Python {platform.python_version()}, numpy "
        f"{np.__version__}, casadi {ca.__version__}"
    )
    print(f"case: {case.name}, {args.basis} basis, n = {args.modes}, objective {args.objective}")
    t0 = time.perf_counter()
    setting = Setting(args.modes, args.basis)
    prepared = prepare(case, tuple(OBJECTIVES), setting)
    proto_s = time.perf_counter() - t0
    print(f"references of every objective [s]  {proto_s:.2f} {_load()}", flush=True)
    if args.space:
        _space(case, lab, setting, prepared, args.space, args.workers)
        return
    references = {
        name: system
        for name, system in (
            ("case_model", case.model),
            ("practical_design", model_system(case, practical_model(case))),
        )
        if not not_runnable(case, design_from_case_model(case, lab, name, system), lab)
    }
    runs = {}
    for name, workers in [("fan-out", args.workers), *([] if args.no_serial else [("serial", 0)])]:
        t0 = time.perf_counter()
        runs[name] = optimize_design(
            case,
            lab,
            objective_name=args.objective,
            modes=args.modes,
            basis=args.basis,
            max_simulations=args.max_simulations,
            speed_samples=args.speed_samples,
            references=prepared,
            others=references,
            workers=workers,
            progress=lambda line: print(line, file=sys.stderr, flush=True),
        )
        print(f"{name} search [s]  {time.perf_counter() - t0:.1f} {_load()}", flush=True)
    result = runs["fan-out"]
    simulating = result.wall_time_s - result.screening_time_s
    print(f"candidates screened by the checks  {result.screened}")
    print(
        f"feasible / simulated / failed      {result.feasible} / {len(result.simulated)} / "
        f"{len(result.failed)} ({result.refined} refining in speed)"
    )
    print(f"screening [s]                      {result.screening_time_s:.1f}")
    print(
        f"simulating, {args.workers} workers [s]         {simulating:.1f} "
        f"({simulating / max(len(result.simulated), 1):.2f} s per design; the references of "
        "the objectives again, the case's model and the practical design on every objective "
        "and the best's cross-check included)"
    )
    print(f"search in all [s]                  {result.wall_time_s + proto_s:.1f} {_load()}")
    if "serial" in runs:
        serial = runs["serial"]
        serial_sim = serial.wall_time_s - serial.screening_time_s
        same = [a.value for a in result.simulated] == [b.value for b in serial.simulated]
        print(f"serial simulating [s]              {serial_sim:.1f}")
        print(
            f"speed-up of the fan-out            {serial_sim / simulating:.2f} (simulating), "
            f"{(serial.wall_time_s + proto_s) / (result.wall_time_s + proto_s):.2f} (search)"
        )
        print(f"same value for every design        {same}")
    if result.best is None:
        for change, score in zip(result.nearest, result.nearest_scores, strict=True):
            value = score["value"] if isinstance(score, dict) else score
            print(f"nearest: {change.check}: {change.text}: {value}")
        return
    print(
        f"best {args.objective} [%]  {result.best.value:.3f}  {result.best.choice}; on every "
        "objective: " + ", ".join(f"{k} {v['value']:.3f}" for k, v in result.cross.items())
    )
    if not args.check_modes or args.objective != "epsilon":
        return
    t0 = time.perf_counter()
    fine = simulate_prototype(case, modes=args.check_modes, basis=args.basis)
    designs = sorted(result.simulated, key=lambda s: s.value)
    tasks = [
        (case, s.design.system, dataclasses.replace(fine, model=None), args.check_modes, False)
        for s in designs
    ]
    top = [*(s.design.system for s in designs[: args.check_default_step]), *references.values()]
    light = dataclasses.replace(fine, model=None)
    tasks += [(case, system, light, args.check_modes, True) for system in top]
    values = [o.value if o.ok else o.error for o in fan_out(_rescore, tasks, workers=args.workers)]
    coarse = [s.value for s in designs]
    same_step = values[: len(designs)]
    default = values[len(designs) :]
    k = args.check_default_step
    rho = np.corrcoef(_ranks(coarse), _ranks(same_step))[0, 1]
    print(f"check at n = {args.check_modes} ({time.perf_counter() - t0:.0f} s):")
    print(f"  rank correlation (Spearman) with n = {args.modes}: {rho:.4f}")
    print(f"  best at n = {args.check_modes}: rank {int(np.argmin(same_step)) + 1} of the search's")
    print(f"  max |Δε| [%-points]: {np.max(np.abs(np.subtract(same_step, coarse))):.3f}")
    for i in range(min(k, len(designs))):
        print(
            f"  #{i + 1}: ε = {coarse[i]:.3f} (n = {args.modes}), {same_step[i]:.3f} "
            f"(n = {args.check_modes}), {default[i]:.3f} (n = {args.check_modes}, default step)"
        )
    for (name, _), value in zip(references.items(), default[k:], strict=True):
        value = f"{value:.3f}" if isinstance(value, float) else value
        print(
            f"  {name}: ε = {result.others[name]['epsilon']['value']:.3f} (n = {args.modes}), {value} "
            f"(n = {args.check_modes}, default step)"
        )


if __name__ == "__main__":
    main()

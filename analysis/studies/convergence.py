"""Convergence of the cable response in the number of trial functions n (Sec. 7: "convergence
is achieved ... when n = 30"): energies, particle displacement and ε for a list of n, each
against the largest n run."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from hoistcable.analysis.studies.comparison import Comparison, compare_model_with_prototype
from hoistcable.analysis.sweeps.fanout import fan_out_values
from hoistcable.symbolic.parameters import Case

__all__ = [
    "DEFAULT_MODES",
    "convergence_study",
    "convergence_table",
    "format_convergence",
    "point_of",
]

DEFAULT_MODES = (10, 20, 30, 40, 60, 100, 150)
CONVERGED = 0.01  # an output is called converged at n when it is within 1 % of the largest n


def point_of(comparison: Comparison) -> tuple[dict[str, Any], tuple[np.ndarray, np.ndarray]]:
    """One n of the study: the comparison's figures and the prototype's energy and
    displacement curves."""
    summary = comparison.summary()
    stats = summary["prototype_stats"]
    row = {
        "modes": summary["modes"],
        "method": stats.get("method"),
        "reduced_modes": stats.get("reduced_modes"),
        "prototype_energy_start_J": summary["prototype_energy_start_J"],
        "prototype_energy_end_J": summary["prototype_energy_end_J"],
        "predicted_energy_end_J": summary["predicted_energy_end_J"],
        "model_energy_end_J": summary["model_energy_end_J"],
        "energy_error_percent": summary["energy_error_percent"],
        "prototype_peak_particle_displacement_m": summary["prototype_peak_particle_displacement_m"],
        "predicted_peak_particle_displacement_m": summary["predicted_peak_particle_displacement_m"],
        "prototype_wall_time_s": summary["prototype_stats"]["wall_time_s"],
        "model_wall_time_s": summary["model_stats"]["wall_time_s"],
    }
    return row, (comparison.prototype.energy_J, comparison.prototype.particle_displacement_m)


def _point(task: dict[str, Any]) -> tuple[dict[str, Any], tuple[np.ndarray, np.ndarray]]:
    """One n of the study, run on a worker."""
    return point_of(
        compare_model_with_prototype(
            task["case"], modes=task["modes"], intervals=task["intervals"], basis=task["basis"]
        )
    )


def convergence_study(
    case: Case,
    modes: Sequence[int] = DEFAULT_MODES,
    *,
    intervals: int = 1000,
    progress: Callable[[str], None] | None = None,
    basis: str = "clamped",
    workers: int | None = None,
    scheduler: str | None = None,
) -> dict[str, Any]:
    """Run the Fig. 6 comparison for every n, in parallel through
    :func:`analysis.sweeps.fanout.fan_out` (``workers``: default one per core; or a running
    ``scheduler``); report each output's relative difference to the largest n, and at
    which n each output is first within 1 % of it."""
    tasks = [
        {"case": case, "modes": n, "intervals": intervals, "basis": basis} for n in sorted(modes)
    ]
    values = fan_out_values(
        _point,
        tasks,
        workers=workers,
        scheduler=scheduler,
        progress=progress,
        label=lambda task: f"convergence: n = {task['modes']}",
    )
    return convergence_table(values)


def convergence_table(
    values: Sequence[tuple[dict[str, Any], tuple[np.ndarray, np.ndarray]]],
) -> dict[str, Any]:
    """The study from its points (:func:`point_of`, in increasing n): each output's relative
    difference to the largest n, and the first n at which it is within 1 % of it."""
    rows = [dict(row) for row, _ in values]
    curves = {row["modes"]: curve for row, curve in values}
    reference = rows[-1]
    e_ref, y_ref = curves[reference["modes"]]
    outputs = [
        k
        for k in rows[0]
        if k
        not in ("modes", "method", "reduced_modes", "prototype_wall_time_s", "model_wall_time_s")
    ]
    for row in rows:
        e, y = curves[row["modes"]]
        row["prototype_energy_curve_rel_diff"] = float(
            np.max(np.abs(e - e_ref)) / np.max(np.abs(e_ref))
        )
        row["prototype_displacement_curve_rel_diff"] = float(
            np.max(np.abs(y - y_ref)) / np.max(np.abs(y_ref))
        )
        row["rel_diff"] = {k: abs(row[k] / reference[k] - 1) for k in outputs}
    outputs += ["prototype_energy_curve_rel_diff", "prototype_displacement_curve_rel_diff"]
    first = {}
    for key in outputs:
        ok = [r["modes"] for r in rows if (r["rel_diff"].get(key, r.get(key)) <= CONVERGED)]
        first[key] = ok[0] if ok else None
    at30 = {key: (n is not None and n <= 30) for key, n in first.items()}
    # the case's verdict: the first n below the reference at which every output is within
    # the tolerance (None: not before the largest n run)
    every = [n for n in first.values() if n is not None]
    converged = max(every) if len(every) == len(first) and max(every) < reference["modes"] else None
    return {
        "reference_modes": reference["modes"],
        "tolerance": CONVERGED,
        "rows": rows,
        "converged_from": first,
        "converged_at_30": at30,  # the paper's claim of Sec. 7, checked
        "every_output_converged_from": converged,
    }


def format_convergence(study: dict[str, Any]) -> str:
    ref = study["reference_modes"]
    head = f"{'n':>4} {'m':>3} {'Ep(0) [J]':>10} {'Ep(end) [J]':>12} {'Em->p(end)':>11} {'ε [%]':>8} {'max|y_p| [m]':>13} {'E_p(t) diff':>12} {'y_p(t) diff':>12} {'t_p [s]':>8} {'t_m [s]':>8}"
    methods = sorted({str(r.get("method")) for r in study["rows"]})
    out = [
        f"Convergence in the number of modes (differences against n = {ref}; "
        f"method {', '.join(methods)}; m: the reduced model's kept modes, - the model itself)",
        head,
    ]
    for r in study["rows"]:
        out.append(
            f"{r['modes']:>4} {r.get('reduced_modes') or '-':>3} {r['prototype_energy_start_J']:>10.6g} {r['prototype_energy_end_J']:>12.6g} "
            f"{r['predicted_energy_end_J']:>11.6g} {r['energy_error_percent']:>8.4g} "
            f"{r['prototype_peak_particle_displacement_m']:>13.6g} {r['prototype_energy_curve_rel_diff']:>12.2e} "
            f"{r['prototype_displacement_curve_rel_diff']:>12.2e} {r['prototype_wall_time_s']:>8.2f} {r['model_wall_time_s']:>8.2f}"
        )
    n = study["every_output_converged_from"]
    out.append(
        f"every output within {study['tolerance']:.0%} of n = {ref} from n = {n}"
        if n is not None
        else f"not every output is within {study['tolerance']:.0%} of n = {ref} before it: "
        "run larger n (or a basis that converges, --basis layered)"
    )
    no = [k for k, v in study["converged_at_30"].items() if not v]
    out.append(f"the paper's n = 30 (Sec. 7): not yet within it: {', '.join(no) or 'none'}")
    return "\n".join(out)

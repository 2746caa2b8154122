"""The model-design study of Sec. 4: pi groups side by side, the fully scaled design
(Eqs. 11-13) and the practical design from the drive speed (Eq. 14), each with the lab's
verdict (:mod:`analysis.design.checks`), and on request the optimised design
(:mod:`analysis.design.search`)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict
from typing import Any

from hoistcable.analysis.design.checks import (
    ModelDesign,
    check_design,
    design_from_case_model,
    model_system,
)
from hoistcable.analysis.design.objectives import OBJECTIVES, Setting
from hoistcable.analysis.design.objectives import objective as objective_by_name
from hoistcable.analysis.design.search import (
    SEARCH_BASIS,
    SEARCH_MODES,
    SPEED_SAMPLES,
    DesignChoice,
    mismatch_study,
    not_runnable,
    optimize_design,
)
from hoistcable.planning.profile import PiecewiseProfile
from hoistcable.symbolic.lab import Lab
from hoistcable.symbolic.parameters import Case, Elevator, System
from hoistcable.symbolic.pigroups import characteristic_pi_groups, compare_pi_groups
from hoistcable.symbolic.scaling import Similarity, fully_scaled_model, practical_model

__all__ = [
    "change_text",
    "choice_text",
    "design_summary",
    "format_design",
    "format_optimization",
    "optimization_summary",
    "verdict",
]


def verdict(case: Case, design: ModelDesign, lab: Lab, *, rtol: float = 0.01) -> dict[str, Any]:
    """The checks of ``design``, whether it passes all, and its pi groups beside the
    prototype's."""
    checks = check_design(case, design, lab)
    rows = compare_pi_groups(case.prototype, design.system, rtol=rtol)
    return {
        "material": design.material.name,
        "motor": design.motor.name,
        "checks": [c.as_dict() for c in checks],
        "feasible": all(c.ok for c in checks),
        "pi_comparison": [asdict(row) for row in rows],
        "matched": [row.name for row in rows if row.matched],
    }


def design_summary(case: Case, lab: Lab | None = None, *, rtol: float = 0.01) -> dict[str, Any]:
    """Everything ``hoistcable design`` shows, as plain data (JSON-ready)."""
    lab = lab or case.lab
    proto, model = case.prototype, case.model
    fully = fully_scaled_model(case)
    drive = model.drive
    drive_speed = drive.car_speed_m_s(drive.motor_working_speed_rpm) if drive else None
    practical = practical_model(case)
    comparison = compare_pi_groups(proto, model, rtol=rtol)
    similarity = Similarity.between(proto, model)

    def design(e: Elevator, label: str) -> dict[str, Any]:
        checked = design_from_case_model(case, lab, label, model_system(case, e))
        return {
            **asdict(e),
            "pi_groups": characteristic_pi_groups(e),
            **verdict(case, checked, lab, rtol=rtol),
        }

    return {
        "case": case.name,
        "paper_case": case.is_paper,
        "labels": {**DESIGN_LABELS, "case_model": model_label(case)},
        "lab_given": case.given("lab"),
        "model_scaling": case.model_scaling,
        "match_rtol": rtol,
        "pi_groups": [asdict(row) for row in comparison],
        "unmatched": [row.name for row in comparison if not row.matched],
        "scales": {
            "length_ratio": similarity.length_ratio,
            "time_ratio": similarity.time_ratio,
            "velocity_ratio": similarity.ratio("velocity"),
            "acceleration_ratio": similarity.ratio("acceleration"),
            "tension_ratio": similarity.ratio("tension"),
            "energy_ratio": similarity.ratio("energy"),
        },
        "fully_scaled_design": design(fully, "fully scaled design"),
        "practical_design": design(practical, "practical design"),
        "case_model": {
            **asdict(model.elevator),
            "pi_groups": characteristic_pi_groups(model),
            **verdict(case, design_from_case_model(case, lab, "model", model), lab, rtol=rtol),
        },
        "drive": None
        if drive is None
        else {
            **asdict(drive),
            "car_speed_at_limit_m_s": drive.car_speed_m_s(drive.motor_speed_limit_rpm),
            "car_speed_at_working_speed_m_s": drive_speed,
        },
    }


def _table(header: tuple[str, ...], rows: list[tuple[str, ...]]) -> list[str]:
    widths = [max(len(r[i]) for r in [header, *rows]) for i in range(len(header))]
    lines = [
        "  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip()
        for r in [header, *rows]
    ]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return lines


def format_design(summary: dict[str, Any]) -> str:
    """The design summary as text for the terminal."""
    labels = summary.get("labels", DESIGN_LABELS)
    out = [f"Scaled-model design, case '{summary['case']}' (Zhu & Teppo 2003, Secs. 3-4)", ""]
    if not summary.get("lab_given", True):
        out += ["(no [lab] in the case: the paper's lab, symbolic/data/lab.toml)", ""]
    rows = [
        (
            r["name"],
            f"{r['prototype']:.4g}",
            f"{r['model']:.4g}",
            f"{r['ratio']:.4g}",
            "yes" if r["matched"] else "NO",
            r["meaning"],
        )
        for r in summary["pi_groups"]
    ]
    header = ("group", "prototype", labels["case_model"], "model/proto", "matched", "meaning")
    out += _table(header, rows)
    out.append(
        f"(matched: ratio within {summary['match_rtol']:.0%} of 1; unmatched: "
        f"{', '.join(summary['unmatched']) or 'none'})"
    )
    s = summary["scales"]
    out += [
        "",
        "Scales, model / prototype (Eqs. 7, 8, 51): "
        f"length {s['length_ratio']:.5g}, time {s['time_ratio']:.5g}, velocity "
        f"{s['velocity_ratio']:.5g}, acceleration {s['acceleration_ratio']:.5g}, tension "
        f"{s['tension_ratio']:.5g}, energy {s['energy_ratio']:.5g}",
        "",
    ]
    keys = [
        ("initial_length_m", "l0 [m]"),
        ("final_length_m", "l_end [m]"),
        ("nominal_tension_N", "T0 [N]"),
        ("car_mass_kg", "m_e [kg]"),
        ("max_velocity_m_s", "v_max [m/s]"),
        ("max_acceleration_m_s2", "a_max [m/s^2]"),
    ]
    f, p = summary["fully_scaled_design"], summary["practical_design"]
    rows = [(label, f"{f[k]:.4g}", f"{p[k]:.4g}") for k, label in keys]
    rows += [
        (f"{g}", f"{f['pi_groups'][g]:.3g}", f"{p['pi_groups'][g]:.3g}")
        for g in ("Pi7", "Pi8", "Pi9")
    ]
    out += _table(("", "fully scaled (Eqs. 11-13)", "practical (Eq. 14)"), rows)
    out.append(
        "Fully scaled: every group Π2-Π9 matches, for the model's band. Practical: the "
        "model's height, car mass and v_maxm fixed; T0m from Π5."
    )
    d = summary["drive"]
    if d is not None:
        out += [
            "",
            f"Drive: {d['pulley_diameter_m'] * 1e3:.1f} mm pulley, gear ratio "
            f"{d['gear_ratio']:g}: {d['car_speed_at_limit_m_s']:.3f} m/s at "
            f"{d['motor_speed_limit_rpm']:g} rpm, {d['car_speed_at_working_speed_m_s']:.3f} m/s "
            f"at {d['motor_working_speed_rpm']:g} rpm",
        ]
    out += ["", *format_verdicts(summary)]
    return "\n".join(out)


DESIGN_LABELS = {
    "fully_scaled_design": "fully scaled",
    "practical_design": "practical",
    "case_model": "your [model]",  # the case's own model; see model_label
    "optimized_design": "optimized",
}


def model_label(case: Case) -> str:
    """What the case's model is: the paper's (Table 2), the user's [model], or the paper's
    model standing in because the case file gives none."""
    if case.is_paper:
        return "the paper's model"
    if case.given("model"):
        return "your [model]"
    return "the paper's model (no [model] given)"


def format_verdicts(summary: dict[str, Any]) -> list[str]:
    """The pi groups of every design beside the prototype's, and the lab's checks of every
    design (value / limit, ok or FAIL)."""
    labels = summary.get("labels", DESIGN_LABELS)
    designs = {k: summary[k] for k in DESIGN_LABELS if summary.get(k)}
    first = next(iter(designs.values()))
    header = ("group", "prototype", *(labels[k] for k in designs))
    rows = []
    for i, row in enumerate(first["pi_comparison"]):
        cells = []
        for d in designs.values():
            r = d["pi_comparison"][i]
            cells.append(f"{r['model']:.4g} {'yes' if r['matched'] else 'NO'}")
        rows.append((row["name"], f"{row['prototype']:.4g}", *cells))
    out = [
        "Pi groups of the prototype and each design (yes: within "
        f"{summary['match_rtol']:.0%} of the prototype's)",
        *_table(header, rows),
        "",
        "Lab checks of each design under its Eq. (51) profile (the case's model under the "
        f"case's scaling, {summary.get('model_scaling', 'eq51')}; value / limit):",
    ]
    rows = []
    for i, check in enumerate(first["checks"]):
        cells = []
        for d in designs.values():
            c = d["checks"][i]
            value = "inf" if c["value"] is None else f"{c['value']:.4g}"
            cells.append(f"{value} / {c['limit']:.4g} {'ok' if c['ok'] else 'FAIL'}")
        rows.append((f"{check['name']} [{check['unit'] or '-'}]", *cells))
    rows.append(("feasible", *("yes" if d["feasible"] else "NO" for d in designs.values())))
    out += _table(("check", *header[2:]), rows)
    out += [f"  {c['name']}: {c['meaning']}" for c in first["checks"]]
    return out


def _parameters(choice: DesignChoice, design: ModelDesign, lab: Lab) -> dict[str, Any]:
    e, drive = design.system.elevator, design.system.drive
    return {
        **asdict(choice),
        "motor_speed_fraction": choice.motor_speed_fraction(lab),
        "nominal_tension_N": e.nominal_tension_N,
        "final_length_m": e.final_length_m,
        "max_velocity_m_s": e.max_velocity_m_s,
        "max_acceleration_m_s2": e.max_acceleration_m_s2,
        "linear_density_kg_m": e.linear_density_kg_m,
        "bending_stiffness_N_m2": e.bending_stiffness_N_m2,
        "motor_working_speed_rpm": drive.motor_working_speed_rpm if drive else None,
    }


# the keys of an objective's score that optimized_design carries besides its value
_SCORE_KEYS = {
    "epsilon": ("epsilon_percent",),
    "gain": ("predicted_gain_percent", "prototype_gain_percent", "profile_epsilon_percent"),
    "sway": ("sway_error_percent",),
    "frequency": ("frequency_error_percent", "frequency_ratio_range"),
}


def _values(scores: dict[str, Any] | str, every: bool = True) -> dict[str, Any]:
    """objective -> its value (None where not simulated) of one design's scores, for every
    objective or those scored."""
    names = list(OBJECTIVES) if every or isinstance(scores, str) else list(scores)
    if isinstance(scores, str):
        return dict.fromkeys(names)
    return {name: (scores[name]["value"] if name in scores else None) for name in names}


def optimization_summary(
    case: Case,
    lab: Lab | None = None,
    *,
    objective: str = "epsilon",
    profile: PiecewiseProfile | None = None,
    modes: int | None = None,
    basis: str = SEARCH_BASIS,
    max_simulations: int = 200,
    speed_samples: int = SPEED_SAMPLES,
    rtol: float = 0.01,
    cross: bool = True,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """``design --optimize``: the search of :func:`optimize_design` for ``objective``
    (:data:`~analysis.design.objectives.OBJECTIVES`; ``profile``: gain's optimal profile,
    default the comfortable optimum; ``modes`` default :data:`SEARCH_MODES` of ``basis``),
    the best design with its score, checks, pi groups, the one-at-a-time study of its
    mismatches and its errors on every other objective, beside those of the case's [model]
    and of the practical design (same basis, n and references) where they can run; when no
    design is feasible, the smallest changes that make one so (``nearest_feasible``), each
    scored. ``max_simulations`` bounds the time (``benchmarks/RESULTS.md``); without
    ``cross`` every design is scored on ``objective`` alone (the references of the others
    are not computed). ``workers``, ``scheduler`` and ``progress`` go to the fan-out."""
    lab = lab or case.lab
    target = objective_by_name(objective)
    modes = SEARCH_MODES if modes is None else modes
    notes: dict[str, str] = {}
    runnable: dict[str, System] = {}
    for key, system in (
        ("case_model", case.model),
        ("practical_design", model_system(case, practical_model(case))),
    ):
        note = not_runnable(case, design_from_case_model(case, lab, key, system), lab)
        if note:
            notes[key] = note
        else:
            runnable[key] = system
    result = optimize_design(
        case,
        lab,
        objective_name=target.name,
        profile=profile,
        modes=modes,
        basis=basis,
        max_simulations=max_simulations,
        speed_samples=speed_samples,
        others=runnable,
        cross=cross,
        workers=workers,
        scheduler=scheduler,
        progress=progress,
    )
    scores: dict[str, dict[str, Any] | str] = {**notes, **result.others}
    reference = {
        key: value if isinstance(value, str) else value.get("epsilon", {}).get("value")
        for key, value in scores.items()
    }
    table = {key: _values(value, cross) for key, value in scores.items()}
    gain = result.references.get("gain")
    out: dict[str, Any] = {
        "objective": target.name,
        "objective_title": target.title,
        "objectives": {
            name: o.title for name, o in OBJECTIVES.items() if cross or name == target.name
        },
        "modes": modes,
        "basis": basis,
        "search": {
            "candidates_screened": result.screened,
            "feasible": result.feasible,
            "simulated": len(result.simulated),
            "refined": result.refined,
            "speed_samples": result.speed_samples,
            "motor_speed_range": list(lab.motor_speed_range),
            "motor_speed_fractions": None
            if lab.motor_speed_fractions is None
            else list(lab.motor_speed_fractions),
            "gear_ratios": list(lab.gear_ratios),
            "failed": [
                {"parameters": asdict(choice), "error": error} for choice, error in result.failed
            ],
            "wall_time_s": result.wall_time_s,
            "screening_time_s": result.screening_time_s,
        },
        "gain_profile": None
        if gain is None
        else {"source": gain["source"], "prototype_gain_percent": gain["prototype_gain_percent"]},
        "reference_error_percent": reference,
        "objectives_table": table,
        "optimized_design": None,
    }
    best = result.best
    if best is None:
        out["closest"] = [
            {
                "parameters": asdict(choice),
                "failed": [c.name for c in checks if not c.ok],
                "checks": [c.as_dict() for c in checks],
            }
            for choice, checks in result.closest
        ]
        out["nearest_feasible"] = [
            {
                **change.as_dict(),
                "design": _parameters(change.choice, change.design, change.lab),
                "objective_value": None if isinstance(score, str | None) else score["value"],
                "note": change.note or (score if isinstance(score, str) else ""),
            }
            for change, score in zip(result.nearest, result.nearest_scores, strict=True)
        ]
        return out
    assert best.choice is not None
    every = result.cross or {target.name: best.score}
    extras = {
        key: every[name][key]
        for name, keys in _SCORE_KEYS.items()
        if name in every
        for key in keys
        if key in every[name]
    }
    out["objectives_table"] = {"optimized_design": _values(every, cross), **table}
    out["optimized_design"] = {
        "parameters": _parameters(best.choice, best.design, lab),
        "objective": target.name,
        "objective_value": best.value,
        "predicted_error_percent": every["epsilon"]["value"] if "epsilon" in every else None,
        **extras,
        **verdict(case, best.design, lab, rtol=rtol),
        "mismatch_study": mismatch_study(
            case,
            best,
            result.references,
            lab,
            name=target.name,
            setting=Setting(modes, basis, profile),
        ),
    }
    return out


def _value(value: Any) -> str:
    return "-" if value is None else f"{value:.3f} %"


def format_optimization(summary: dict[str, Any]) -> str:
    """The lines ``design --optimize`` adds to the design summary."""
    s = summary["search"]
    name = summary.get("objective", "epsilon")
    if s.get("motor_speed_fractions"):
        speeds = f"the working speeds {', '.join(f'{f:g}' for f in s['motor_speed_fractions'])}"
    else:
        lo, hi = s["motor_speed_range"]
        speeds = (
            f"{s['speed_samples']} drive speeds between {lo:g} and {hi:g} of the motor's "
            "speed limit (none below the fully scaled model's at that l0)"
        )
    out = [
        "",
        f"Optimized design for {name}, {summary['objective_title']} ({summary['basis']} "
        f"basis, n = {summary['modes']}): {s['candidates_screened']} candidates screened by "
        f"the checks ({speeds}; gear ratios {', '.join(f'{g:g}' for g in s['gear_ratios'])}), "
        f"{s['feasible']} feasible, {s['simulated']} simulated ({s['refined']} of them "
        f"refining the best in speed), in {s['wall_time_s']:.1f} s",
    ]
    out += [
        f"  simulation failed: {choice_text(f['parameters'])}: {f['error']}" for f in s["failed"]
    ]
    gain = summary.get("gain_profile")
    if gain:
        out.append(
            f"  gain: the {gain['source']} profile gains {gain['prototype_gain_percent']:.3f} % "
            "on the prototype over the quintic (1 − E(T)/E_quintic(T), same basis and n)"
        )
    labels = summary.get("labels", DESIGN_LABELS)
    table = summary["objectives_table"]
    names = list(summary["objectives"])
    rows = []
    for key, values in table.items():
        note = summary["reference_error_percent"].get(key)
        if isinstance(note, str):
            rows.append((labels.get(key, key), note, *[""] * (len(names) - 1)))
        else:
            rows.append((labels.get(key, key), *(_value(values[n]) for n in names)))
    out += [
        "  errors of each design on every objective (smaller is better; "
        + "; ".join(f"{n}: {t}" for n, t in summary["objectives"].items())
        + "):",
        *("    " + line for line in _table(("design", *names), rows)),
    ]
    d = summary["optimized_design"]
    if d is None:
        out.append("  no design of the lab passes every check; the closest:")
        for c in summary["closest"]:
            out.append(f"    {choice_text(c['parameters'])}: fails {', '.join(c['failed'])}")
        changes = summary.get("nearest_feasible") or []
        if not changes:
            out.append("  no change of one parameter makes any of them feasible")
        else:
            out.append("  the smallest change of one parameter that makes a design feasible:")
        for c in changes:
            verdict_text = (
                f"feasible, {name} {_value(c['objective_value'])}"
                if c["feasible"] and c["objective_value"] is not None
                else ("feasible" if c["feasible"] else f"still fails {_failing(c['checks'])}")
            )
            out.append(f"    {change_text(c)}: {choice_text(c['design'])}; {verdict_text}")
        return "\n".join(out)
    p = d["parameters"]
    out += [
        f"  best: {choice_text(p)}",
        f"    T0 = {p['nominal_tension_N']:.4g} N, l_end = {p['final_length_m']:.4g} m, "
        f"v_max = {p['max_velocity_m_s']:.4g} m/s, a_max = {p['max_acceleration_m_s2']:.4g} "
        f"m/s², motor at {p['motor_working_speed_rpm']:.4g} rpm",
        f"    {name} = {d['objective_value']:.3f} %; matches {', '.join(d['matched'])}",
    ]
    if "predicted_gain_percent" in d:
        out.append(
            f"    predicts the profile's gain as {d['predicted_gain_percent']:.3f} % against "
            f"{d['prototype_gain_percent']:.3f} % on the prototype"
        )
    if "frequency_ratio_range" in d:
        lo, hi = d["frequency_ratio_range"]
        out.append(f"    its first frequency, mapped back: {lo:.4f}-{hi:.4f} of the prototype's")
    out.append(f"  one at a time, {name} with each unmatched group set to the prototype's:")
    for r in d["mismatch_study"]:
        result = (
            r["note"]
            if r["error_percent_if_matched"] is None
            else f"{name} = {r['error_percent_if_matched']:.3f} % "
            f"(change {-r['error_reduction_percent']:+.3f})"
        )
        out.append(f"    {r['group']}: {r['design']:.4g} -> {r['prototype']:.4g}: {result}")
    costly = [r for r in d["mismatch_study"] if (r["error_reduction_percent"] or 0) > 0]
    out.append(
        f"  costs most: {costly[0]['group']} (matching it alone lowers {name} by "
        f"{costly[0]['error_reduction_percent']:.3f})"
        if costly
        else f"  matching no single group alone lowers {name}"
    )
    return "\n".join(out)


def _failing(checks: list[dict[str, Any]]) -> str:
    return ", ".join(c["name"] for c in checks if not c["ok"]) or "nothing"


def change_text(c: dict[str, Any]) -> str:
    """One entry of ``nearest_feasible`` as words: the check, the parameter and its value."""
    bound = ">=" if c["value_needed"] > c["current_value"] else "<="
    unit = f" {c['unit']}" if c["unit"] else ""
    text = (
        f"{c['check']} passes with {c['label']} {bound} {c['value_needed']:.4g}{unit} (now "
        f"{c['current_value']:.4g}{unit})"
    )
    return text + (f", which {c['note']}" if c["note"] and not c["feasible"] else "")


def choice_text(p: dict[str, Any]) -> str:
    """A design's parameters as words."""
    gear = f", gear {p['gear_ratio']:g}" if p.get("gear_ratio", 1) != 1 else ""
    return (
        f"{p['material']} band {p['band_width_m'] * 1e3:.4g} mm x "
        f"{p['band_thickness_m'] * 1e3:.3g} mm, l0 = {p['initial_length_m']:g} m, car "
        f"{p['car_mass_kg']:.4g} kg, {p['pulley_diameter_m'] * 1e3:.4g} mm pulley{gear}, "
        f"{p['motor']} at {p['car_speed_m_s']:.4g} m/s"
        + (
            f" ({p['motor_speed_fraction']:.3g} of its speed limit)"
            if "motor_speed_fraction" in p
            else ""
        )
    )

"""The report's opening: the verdicts of a case, each from the section that computed it and
linked to it. Can the lab run the case's model, and what does it lack; which profile to
run and what it gains on the converged basis; where the building's sway makes the rope
resonate, which floors to avoid and where to park.

:func:`case_verdicts` reads the data of the other sections (nothing is computed again);
:func:`verdicts_html` renders it."""

from __future__ import annotations

import html
from typing import Any

__all__ = ["case_verdicts", "verdicts_html"]


def _floors(floors: list[int]) -> str:
    """1, 2, 3, 5 -> '1-3, 5'."""
    runs: list[list[int]] = []
    for f in floors:
        if runs and f == runs[-1][-1] + 1:
            runs[-1].append(f)
        else:
            runs.append([f])
    return ", ".join(f"{r[0]}-{r[-1]}" if len(r) > 1 else f"{r[0]}" for r in runs) or "none"


def _lab(design: dict[str, Any]) -> dict[str, Any]:
    """The lab's verdict on the case's model, the practical design and the search: its
    best design's error on the search's objective, or where none is feasible the smallest
    change that makes a design so (the first of ``nearest_feasible`` per check)."""
    model = design["case_model"]
    failing = [
        {"check": c["name"], "value": c["value"], "limit": c["limit"], "unit": c["unit"]}
        for c in model["checks"]
        if not c["ok"]
    ]
    best = design.get("optimized_design")
    search = design.get("search")
    nearest = {}
    for c in design.get("nearest_feasible") or []:
        if c["feasible"] and c["check"] not in nearest:
            nearest[c["check"]] = {
                k: c[k] for k in ("check", "label", "unit", "current_value", "value_needed")
            }
    return {
        "model": design["labels"]["case_model"],
        "model_feasible": model["feasible"],
        "failing_checks": failing,
        "practical_feasible": design["practical_design"]["feasible"],
        "searched": search is not None,
        "feasible_designs": None if search is None else search["feasible"],
        "objective": design.get("objective", "epsilon"),
        "best_design_error_percent": None if best is None else best["objective_value"],
        "nearest_changes": list(nearest.values()),
        "model_scaling": design["model_scaling"],
        "lab_given": design["lab_given"],
    }


def _profile(front: dict[str, Any], reference: dict[str, Any]) -> dict[str, Any]:
    """The profile of least residual energy on the converged basis among those of the
    front that take no longer than the ``reference`` (the case's quintic, β = 1/6, with its
    ``flight_time_s`` and ``residual_energy_J`` on the same basis), and its gain over it."""
    points = [p for p in front["points"] if p["residual_energy_J"] is not None]
    limit = reference["flight_time_s"] * (1 + 1e-6)
    candidates = [p for p in points if p["flight_time_s"] <= limit]
    best = min(candidates, key=lambda p: p["residual_energy_J"], default=None)
    if best is None or best["residual_energy_J"] >= reference["residual_energy_J"]:
        best = {"kind": "quintic", "parameter": 1 / 6, **reference}
    gain = 1 - best["residual_energy_J"] / reference["residual_energy_J"]
    return {
        "kind": best["kind"],
        "parameter": best["parameter"],
        "flight_time_s": best["flight_time_s"],
        "residual_energy_J": best["residual_energy_J"],
        "quintic_flight_time_s": reference["flight_time_s"],
        "quintic_residual_energy_J": reference["residual_energy_J"],
        "gain_percent": 100 * gain,
        "basis": front["basis"],
        "modes": front["modes"],
    }


def _sway(sway: dict[str, Any]) -> dict[str, Any]:
    s = sway["study"]
    return {
        "building_given": sway["building_given"],
        "building_frequency_Hz": s["building_frequency_Hz"],
        "resonant_floors": s["resonant_floors"],
        "floors_to_avoid": s["floors_to_avoid"],
        "park_floors": s["wind"]["park_floors"][:5],
        "largest_relative_amplitude_m": max(r["relative_amplitude_m"] for r in s["floors"]),
        "clearance_m": s["clearance_m"],
    }


def case_verdicts(
    case: Any, data: dict[str, Any], quintic: dict[str, Any] | None = None
) -> dict[str, Any]:
    """The verdicts from the sections' ``data`` (by section id; a missing section gives
    no verdict on it); ``quintic`` is the reference of the profile verdict (its
    ``flight_time_s`` and ``residual_energy_J`` on the front's basis)."""
    out: dict[str, Any] = {
        "case": case.name,
        "paper_case": case.is_paper,
        "builtin_tables": sorted(case.builtin_tables),
    }
    if data.get("design"):
        out["lab"] = _lab(data["design"])
    if data.get("front") and quintic is not None:
        out["profile"] = _profile(data["front"], quintic)
    if data.get("sway"):
        out["sway"] = _sway(data["sway"])
    return out


def _needs(check: dict[str, Any]) -> str:
    value = "∞" if check["value"] is None else f"{check['value']:.4g}"
    unit = f" {check['unit']}" if check["unit"] else ""
    return f"{check['check']} is {value}{unit} against the limit {check['limit']:.4g}{unit}"


def _link(section: str, text: str) -> str:
    return f'<a href="#{section}">{html.escape(text)}</a>'


def verdicts_html(v: dict[str, Any]) -> str:
    """The verdicts as a list, each linked to its section."""
    items = []
    lab = v.get("lab")
    if lab:
        where = "" if lab["lab_given"] else " (the paper's lab: the case gives no [lab])"
        if lab["model_feasible"]:
            text = f"The lab{where} can run {lab['model']}: it passes every check."
        else:
            needs = "; ".join(_needs(c) for c in lab["failing_checks"])
            text = f"The lab{where} cannot run {lab['model']} as it stands: {needs}."
        if lab["searched"]:
            if lab["best_design_error_percent"] is None:
                text += " No design of the lab's search passes every check."
                changes = [
                    f"{c['check']} passes with {c['label']} "
                    f"{'>=' if c['value_needed'] > c['current_value'] else '<='} "
                    f"{c['value_needed']:.3g}{' ' + c['unit'] if c['unit'] else ''} "
                    f"(now {c['current_value']:.3g})"
                    for c in lab["nearest_changes"]
                ]
                if changes:
                    text += (
                        " The smallest change that makes one feasible: " + "; ".join(changes) + "."
                    )
            else:
                value = f"{lab['best_design_error_percent']:.3g} %"
                what = (
                    f"ε = {value}"
                    if lab["objective"] == "epsilon"
                    else f"an error of {value} in {lab['objective']}"
                )
                text += (
                    f" Its search finds {lab['feasible_designs']} feasible designs; the best "
                    f"predicts the prototype with {what}."
                )
        text += f" The model's profiles are the prototype's scaled by {lab['model_scaling']}."
        items.append(f"<li>{_link('design', 'Lab')}: {html.escape(text)}</li>")
    profile = v.get("profile")
    if profile:
        text = (
            f"{profile['kind']} ({profile['flight_time_s']:.4g} s) leaves "
            f"{profile['residual_energy_J']:.4g} J at arrival against the quintic's "
            f"{profile['quintic_residual_energy_J']:.4g} J in "
            f"{profile['quintic_flight_time_s']:.4g} s: {profile['gain_percent']:.3g} % less, "
            f"checked on the {profile['basis']} basis at n = {profile['modes']}, not the "
            "model that planned it."
        )
        if profile["kind"] == "quintic":
            text = "The quintic itself: no profile of the front leaves less at its flight time."
        items.append(f"<li>{_link('front', 'Profile to run')}: {html.escape(text)}</li>")
    sway = v.get("sway")
    if sway:
        source = (
            "the case's [building]"
            if sway["building_given"]
            else "the building assumed for the prototype (the case gives no [building])"
        )
        text = (
            f"In {source}, swaying at {sway['building_frequency_Hz']:.4g} Hz: resonant floors "
            f"{_floors(sway['resonant_floors'])}; floors to avoid (rope sway relative to the "
            f"shaft above {sway['clearance_m']:.3g} m) {_floors(sway['floors_to_avoid'])}; "
            f"under wind park at {', '.join(map(str, sway['park_floors'])) or 'no floor'} "
            f"(best first). Largest steady sway relative to the shaft: "
            f"{sway['largest_relative_amplitude_m']:.3g} m."
        )
        items.append(f"<li>{_link('sway', 'Building sway')}: {html.escape(text)}</li>")
    preface = ""
    if not v["paper_case"]:
        builtin = [f"[{t}]" for t in v["builtin_tables"] if t in ("lab", "model")]
        if builtin:
            preface = (
                f"<p>Not in the case file, so the paper's: {html.escape(', '.join(builtin))}.</p>"
            )
    return preface + f"<ul>{''.join(items)}</ul>"

"""The sections of the report, each a function of the study: ``(study) -> Section``.

A section asks the study for its results (computed once, shared with every other section
that needs them) and renders them: an HTML fragment, the data of ``summary.json``, its
figures and, where it has any, the files it writes beside the page. Nothing is written
until every section is done. :data:`SECTIONS` is the registry, in the page's order."""

from __future__ import annotations

import html
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt

from hoistcable.analysis.design.summary import (
    DESIGN_LABELS,
    change_text,
    choice_text,
    design_summary,
    optimization_summary,
)
from hoistcable.analysis.plots import plot_comparison, plot_profiles, plot_tensions
from hoistcable.analysis.report.page import drive_tables_html, fmt, table
from hoistcable.analysis.report.verdicts import case_verdicts, verdicts_html
from hoistcable.analysis.reproduction.table import build_table
from hoistcable.analysis.studies.frequency_table import frequency_table
from hoistcable.analysis.studies.shaping import shaping_account, shaping_figure, shaping_html
from hoistcable.analysis.studies.study import Study, profile_key
from hoistcable.analysis.studies.tension_study import tension_study
from hoistcable.analysis.studies.tradeoff import plot_tradeoff
from hoistcable.analysis.sway.section import sway_account, sway_figures, sway_fragment
from hoistcable.planning.catalog import named_profile
from hoistcable.planning.drive_formats import standard_drive_tables, write_drive_table
from hoistcable.planning.metrics import ride_metrics
from hoistcable.planning.servo import pvt_table, servo_table, write_servo_table
from hoistcable.symbolic.export import write_export
from hoistcable.symbolic.integrators import METHODS, full_model_method

__all__ = ["SECTIONS", "Section", "SectionSpec"]


@dataclass
class Section:
    """One part of the page: ``html`` refers to its ``figures`` (file name in ``figures/``
    -> matplotlib figure) by ``figures/NAME``; ``write(folder)`` writes its other files."""

    id: str
    title: str
    html: str
    data: Any
    figures: dict[str, plt.Figure] = field(default_factory=dict)
    write: Callable[[Path], None] | None = None


@dataclass(frozen=True)
class SectionSpec:
    """A registered section: its function and whether only ``--full`` runs it (then the
    page says what was left out and how to get it). An ``opening`` section is computed
    after every other, from their sections (``function(study, sections)``), and opens the
    page."""

    function: Callable[..., Section]
    full_only: bool = False
    left_out: str = ""
    opening: bool = False


SECTIONS: dict[str, SectionSpec] = {}


def section(
    name: str, *, full_only: bool = False, left_out: str = "", opening: bool = False
) -> Callable[[Callable[..., Section]], Callable[..., Section]]:
    """Register a section function under ``name`` (a decorator)."""

    def register(function: Callable[..., Section]) -> Callable[..., Section]:
        SECTIONS[name] = SectionSpec(function, full_only, left_out, opening)
        return function

    return register


@section("verdicts", opening=True)
def verdicts_section(study: Study, sections: list[Section]) -> Section:
    quintic = named_profile(study.case, "quintic", "prototype")
    reference = {
        "flight_time_s": quintic.duration_s,
        "residual_energy_J": study.residual_energy_J(quintic),
    }
    data = case_verdicts(study.case, {s.id: s.data for s in sections}, reference)
    return Section("verdicts", f"Verdicts for case '{study.case.name}'", verdicts_html(data), data)


def _ref(study: Study, figure: str) -> str:
    """The paper's figure or table a section stands for: its own for the paper's case, the
    paper's counterpart for any other (whose numbers are the case's, not the paper's)."""
    return f" ({figure})" if study.case.is_paper else f" (as the paper's {figure})"


def _img(name: str, alt: str) -> str:
    return f'<img src="figures/{html.escape(name)}" alt="{html.escape(alt)}">'


def _verdict_html(design: dict[str, Any]) -> str:
    """The lab's checks of every design side by side, and the search's result: the best
    design for its objective with its errors on every objective, or where no design is
    feasible the smallest changes that make one so."""
    labels = design.get("labels", DESIGN_LABELS)
    designs = {k: design[k] for k in DESIGN_LABELS if design.get(k)}
    first = next(iter(designs.values()))
    rows = [
        [
            check["name"],
            *(
                f"{fmt(d['checks'][i]['value'])} / {fmt(d['checks'][i]['limit'])} "
                + ("ok" if d["checks"][i]["ok"] else "FAIL")
                for d in designs.values()
            ),
        ]
        for i, check in enumerate(first["checks"])
    ]
    rows.append(["feasible", *("yes" if d["feasible"] else "no" for d in designs.values())])
    text = "<p>The lab's checks of each design under its Eq. (51) profile (value / limit):</p>"
    text += table(["check", *(labels[k] for k in designs)], rows)
    if "search" not in design:
        return text
    s, best = design["search"], design.get("optimized_design")
    name = design.get("objective", "epsilon")
    title = design.get("objective_title", "ε of the quintic (Eq. 64)")
    text += "<p>" + html.escape(
        f"Design search for {name} ({title}) on the {design.get('basis', 'clamped')} basis, "
        f"n = {design['modes']}: {s['candidates_screened']} candidates of the lab screened "
        f"by the checks, {s['feasible']} feasible, {s['simulated']} simulated in "
        f"{s['wall_time_s']:.0f} s. "
    )
    if best is None:
        text += "No design of the lab passes every check.</p>"
        changes = design.get("nearest_feasible") or []
        if changes:
            rows = [
                [
                    change_text(c),
                    choice_text(c["design"]),
                    "yes" if c["feasible"] else "no",
                    c["objective_value"],
                ]
                for c in changes
            ]
            text += "<p>The smallest change of one parameter that makes a design feasible:</p>"
            text += table(["change", "design", "feasible then", f"{name} [%]"], rows)
    else:
        text += html.escape(
            f"Best: {choice_text(best['parameters'])}, T0 = "
            f"{best['parameters']['nominal_tension_N']:.4g} N: {name} = "
            f"{best['objective_value']:.3f} %."
        )
        text += "</p>"
    columns = list(design.get("objectives", {name: title}))
    rows = [
        [labels.get(key, key), *(values.get(n) for n in columns)]
        for key, values in design.get("objectives_table", {}).items()
    ]
    if rows:
        text += "<p>Errors of each design on every objective [%] (smaller is better):</p>"
        text += table(["design", *columns], rows)
    return text


@section("design")
def design_section(study: Study) -> Section:
    s = study.settings

    def compute() -> dict[str, Any]:
        design = design_summary(study.case, study.lab)
        if s.design_simulations:
            design.update(
                optimization_summary(
                    study.case,
                    study.lab,
                    modes=s.design_modes,
                    basis=s.basis,
                    max_simulations=s.design_simulations,
                    cross=False,
                    workers=s.workers if s.workers >= 2 else 0,
                    progress=study.progress,
                )
            )
        return design

    design = study.result(
        ("design", s.design_modes, s.basis, s.design_simulations),
        compute,
        f"design (Secs. 3-4), search of the lab over {s.design_simulations} designs",
    )
    columns = ("name", "prototype", "model", "ratio")
    rows = [
        [*(r[k] for k in columns), "yes" if r["matched"] else "no", r["meaning"]]
        for r in design["pi_groups"]
    ]
    text = table(["group", "prototype", "model", "model/prototype", "matched", "meaning"], rows)
    fs, pd = design["fully_scaled_design"], design["practical_design"]
    keys = [
        ("initial_length_m", "l0 [m]"),
        ("nominal_tension_N", "T0 [N]"),
        ("car_mass_kg", "m_e [kg]"),
        ("max_velocity_m_s", "v_max [m/s]"),
        ("max_acceleration_m_s2", "a_max [m/s²]"),
    ]
    text += "<p>Fully scaled design (Eqs. 11-13) and practical design (Eq. 14) for the model's band:</p>"
    text += table(["", "fully scaled", "practical"], [[label, fs[k], pd[k]] for k, label in keys])
    text += f"<p>Unmatched pi groups: {', '.join(design['unmatched']) or 'none'}.</p>"
    text += _verdict_html(design)
    return Section("design", "Design: pi groups of prototype and model", text, design)


@section("tensions")
def tensions_section(study: Study) -> Section:
    case = study.case

    def compute() -> dict[str, Any]:
        return {
            "(a) prototype": tension_study(
                case.prototype, named_profile(case, "quintic", "prototype")
            ),
            "(b) model": tension_study(case.model, named_profile(case, "quintic", "model")),
        }

    studies = study.result(("tensions",), compute, "tensions (Sec. 5)")
    rows = [
        [f"{k}: {name}", ", ".join(fmt(x) for x in value) if isinstance(value, list) else value]
        for k, st in studies.items()
        for name, value in st.figures.items()
    ]
    return Section(
        "tensions",
        "Tensions at the top of the car" + _ref(study, "Fig. 3"),
        _img("fig3_tensions.png", "Fig. 3") + table(["quantity", "value"], rows),
        {k: v.figures for k, v in studies.items()},
        {"fig3_tensions.png": plot_tensions(studies)},
    )


@section("profiles")
def profiles_section(study: Study) -> Section:
    profiles = study.prototype_profiles()
    models = {name: study.model_profile(p) for name, p in profiles.items()}
    return Section(
        "profiles",
        "Movement profiles" + _ref(study, "Figs. 4-5"),
        _img("fig4_prototype_profiles.png", "Fig. 4") + _img("fig5_model_profiles.png", "Fig. 5"),
        {name: p.to_dict() for name, p in profiles.items()},
        {
            "fig4_prototype_profiles.png": plot_profiles(
                profiles, "Prototype profiles" + _ref(study, "Fig. 4")
            ),
            "fig5_model_profiles.png": plot_profiles(
                models,
                f"Model profiles{_ref(study, 'Fig. 5')}, scaled by Eq. (51), "
                f"{study.case.model_scaling}",
            ),
        },
    )


METRICS = [
    ("flight_time_s", "flight time [s]"),
    ("peak_velocity_m_s", "peak |v| [m/s]"),
    ("peak_acceleration_m_s2", "peak |a| [m/s²]"),
    ("peak_jerk_m_s3", "peak |j| [m/s³]"),
    ("rms_jerk_m_s3", "RMS jerk [m/s³]"),
    ("largest_jerk_jump_m_s3", "largest jerk jump [m/s³]"),
    ("residual_energy_J", "residual energy E(T) [J]"),
    ("peak_particle_displacement_m", "peak displacement [m]"),
    ("energy_error_percent", "ε [%]"),
    ("a95_acceleration_m_s2", "A95 acceleration [m/s²]"),
    ("a95_deceleration_m_s2", "A95 deceleration [m/s²]"),
    ("max_jerk_m_s3", "max jerk, 10 Hz [m/s³]"),
    ("cruise_peak_to_peak_m_s2", "cruise peak-to-peak a [m/s²]"),
]


def _responses(study: Study) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """Fig. 6 for every profile (the paper's clamped basis at n = ``modes``) with its ride
    metrics."""
    s = study.settings
    responses, metrics = {}, []
    for name, profile in study.prototype_profiles().items():
        c = study.comparison(profile, modes=s.modes, basis="clamped")
        summary = c.summary()
        m = ride_metrics(profile).as_dict()
        responses[name] = summary
        metrics.append(
            {
                "profile": name,
                **{k: v for k, v in m.items() if k != "ride_quality"},
                **m["ride_quality"],
                "residual_energy_J": summary["prototype_energy_end_J"],
                "peak_particle_displacement_m": summary["prototype_peak_particle_displacement_m"],
                "energy_error_percent": summary["energy_error_percent"],
            }
        )
    return responses, metrics


def _metrics_table(metrics: list[dict[str, Any]]) -> str:
    return table(
        ["profile", *(label for _, label in METRICS)],
        [[r["profile"], *(r[k] for k, _ in METRICS)] for r in metrics],
        "metrics",
    )


@section("metrics")
def metrics_section(study: Study) -> Section:
    _, metrics = _responses(study)
    text = _metrics_table(metrics) + (
        "<p>Ride metrics after ISO 18738-1 (A95 over the constant-acceleration phases, the "
        "maximum jerk after a 10 Hz low-pass, the cruise's peak-to-peak acceleration); "
        "residual energy, peak displacement and ε from the responses below, on the clamped "
        "basis of Appendix B, "
        f"n = {study.settings.modes}.</p>"
    )
    return Section("metrics", "Ride and vibration metrics per profile", text, metrics)


@section("responses")
def responses_section(study: Study) -> Section:
    s = study.settings
    responses, _ = _responses(study)
    figures = {}
    text = ""
    for k, (name, profile) in enumerate(study.prototype_profiles().items()):
        image = f"fig6_response_{k + 1}.png"
        figures[image] = plot_comparison(study.comparison(profile, modes=s.modes, basis="clamped"))
        responses[name] = {**responses[name], "figure": f"figures/{image}"}
        text += f"<h3>{html.escape(name)}</h3>{_img(image, 'response')}"
    return Section(
        "responses",
        f"Cable response of prototype and model, n = {s.modes}" + _ref(study, "Fig. 6"),
        text,
        responses,
        figures,
    )


@section("drive-tables")
def drive_tables_section(study: Study) -> Section:
    drive = study.case.model.drive
    title = "Servo tables for the model's drive"
    if drive is None:
        return Section("drive-tables", title, "<p>The case's model has no [drive] table.</p>", [])
    profiles = {name: study.model_profile(p) for name, p in study.prototype_profiles().items()}
    tables = study.result(
        ("drive tables", *(profile_key(p) for p in profiles.values())),
        lambda: {
            name: standard_drive_tables(p, drive, f"model_{k + 1}")
            for k, (name, p) in enumerate(profiles.items())
        },
        "servo tables at the longest cycle within 1 count",
    )
    rows = [{"profile": name, **row} for name, ts in tables.items() for row, _ in ts]

    def write(folder: Path) -> None:
        servo = folder / "servo"
        servo.mkdir(exist_ok=True)
        for k, (name, profile) in enumerate(profiles.items()):
            base = f"model_{k + 1}"
            write_servo_table(servo_table(profile, drive), servo / f"{base}_1ms.csv")
            write_servo_table(pvt_table(profile, drive), servo / f"{base}_pvt_10ms.csv")
            profile.save(servo / f"{base}_profile.json")
            for row, t in tables[name]:
                if t is not None:
                    write_drive_table(t, servo / row["file"])

    return Section("drive-tables", title, drive_tables_html(rows), rows, write=write)


@section("front")
def front_section(study: Study) -> Section:
    front = study.front()
    rows = [
        [
            p["kind"],
            p["parameter"],
            p["flight_time_s"],
            p["residual_energy_J"],
            p.get("cruise_peak_to_peak_m_s2"),
            p["note"],
        ]
        for p in front["points"]
    ]
    text = _img("front.png", "front") + table(
        [
            "kind",
            "β, jerk limit or T",
            "flight time [s]",
            "residual energy [J]",
            "cruise peak-to-peak a [m/s²]",
            "note",
        ],
        rows,
    )
    text += (
        f"<p>Every point's E(T) from a simulation on the {html.escape(front['basis'])} basis, "
        f"n = {front['modes']}; the optima are planned with n = {front['nlp_modes']} and "
        f"{front['intervals']} intervals. {html.escape(front['optima_note'])}</p>"
    )
    return Section(
        "front",
        "Flight time against residual vibration",
        text,
        front,
        {"front.png": plot_tradeoff(front["points"])},
    )


@section("robustness")
def robustness_section(study: Study) -> Section:
    robust = study.robustness()
    fe = robust["final-energy"]
    rows = [
        [
            "warm start (the quintic's accelerations)",
            fe["warm_start_residual_energy_nlp_J"],
            fe["warm_start"]["mean"],
            fe["warm_start"]["worst"],
        ]
    ]
    for objective, label in (
        ("final-energy", "comfortable optimum for E(T) of the assumed disturbance"),
        ("robust", "comfortable optimum for the mean amplification"),
    ):
        r = robust[objective]
        rows.append(
            [label, r["residual_energy_nlp_J"], r["optimal"]["mean"], r["optimal"]["worst"]]
        )
    text = table(
        [
            "profile",
            "E(T), assumed disturbance [J]",
            "mean amplification E(T)/E(0)",
            "worst amplification",
        ],
        rows,
    )
    text += (
        f"<p>In the NLP's model ({html.escape(robust['basis'])} basis, n = {robust['modes']}). "
        "The E(T) optimum lowers the energy left by the one disturbance it was planned for, "
        "partly by exploiting that disturbance's phase; over all initial states of the cable "
        "it can leave more (compare its mean and worst amplification with the warm start's). "
        "A planner who does not know the cable's state at departure should trust the robust "
        "optimum, or the quintic where the robust optimum gains little.</p>"
    )
    return Section("robustness", "Which optimum to trust", text, robust)


@section("frequencies")
def frequencies_section(study: Study) -> Section:
    freqs = study.result(
        ("frequencies",),
        lambda: {t: frequency_table(study.case.target(t)) for t in ("prototype", "model")},
    )
    text = ""
    for t, ft in freqs.items():
        text += f"<h3>{t}, l = {ft['length_m']:g} m</h3>" + table(
            ["mode", "fixed beam [Hz]", "string [Hz]", "difference [%]"],
            [
                list(row)
                for row in zip(
                    ft["mode"],
                    ft["fixed_beam_Hz"],
                    ft["string_Hz"],
                    ft["percent_difference"],
                    strict=True,
                )
            ],
        )
    title = "Natural frequencies at l_end" + _ref(study, "Tables 7-8")
    return Section("frequencies", title, text, freqs)


@section("reproduction")
def reproduction_section(study: Study) -> Section:
    if not study.case.is_paper:
        text = (
            "<p>The paper's reproduction table sets every number the paper prints beside the "
            "project's computation from the paper's inputs; it belongs to the paper's case, "
            "not to this one. <code>hoistcable reproduce</code> prints it (with "
            "<code>--config</code>, beside this case's values).</p>"
        )
        return Section("reproduction", "Reproduction of the paper", text, None)
    repro = study.result(
        ("reproduction",),
        lambda: [r.as_dict() for r in build_table(study.case, comparison=study.quintic_comparison)],
        "reproduction table",
    )
    agree = sum(r["within_precision"] for r in repro)
    rows = [
        [
            r["source"],
            r["quantity"],
            r["unit"],
            r["paper"],
            r["value"],
            "" if r["rel_diff"] is None else f"{r['rel_diff']:+.2%}",
            r["note"],
        ]
        for r in repro
    ]
    text = (
        f"<p>{agree} of {len(repro)} printed values agree to the printed precision; every "
        "other row explains its difference.</p>"
    )
    text += table(
        ["source", "quantity", "unit", "paper", "project", "rel. diff", "note"],
        rows,
        "notes reproduction",
    )
    return Section("reproduction", "Reproduction table", text, repro)


def _convergence_html(conv: dict[str, Any]) -> str:
    rows = [
        [
            r["modes"],
            r["prototype_energy_start_J"],
            r["prototype_energy_end_J"],
            r["predicted_energy_end_J"],
            r["energy_error_percent"],
            r["prototype_energy_curve_rel_diff"],
            r["prototype_displacement_curve_rel_diff"],
            r["prototype_wall_time_s"],
        ]
        for r in conv["rows"]
    ]
    text = table(
        [
            "n",
            "E_p(0) [J]",
            "E_p(end) [J]",
            "E_m→p(end) [J]",
            "ε [%]",
            "E_p(t) diff",
            "y_p(t) diff",
            "prototype run [s]",
        ],
        rows,
    )
    n = conv["every_output_converged_from"]
    verdict = (
        f"every output within {conv['tolerance']:.0%} of n = {conv['reference_modes']} from n = {n}"
        if n is not None
        else f"not every output is within {conv['tolerance']:.0%} before n = "
        f"{conv['reference_modes']}"
    )
    return text + f"<p>Differences against n = {conv['reference_modes']}: {verdict}.</p>"


@section(
    "convergence",
    left_out="the rows n = 100 and 150 (hoistcable run --full, or hoistcable convergence)",
)
def convergence_section(study: Study) -> Section:
    s = study.settings
    conv = study.convergence("clamped", s.convergence_modes)
    text = _convergence_html(conv)
    at30 = [k for k, v in conv["converged_at_30"].items() if not v]
    text += (
        "<p>The paper says convergence is achieved at n = 30 (Sec. 7). Outputs not yet within "
        f"the tolerance at n = 30: {', '.join(at30) or 'none'}.</p>"
    )
    return Section("convergence", "Convergence in the number of modes (clamped basis)", text, conv)


@section("basis-convergence")
def basis_convergence_section(study: Study) -> Section:
    s = study.settings
    # what converges here is the basis: its model itself at each n (the reduced model,
    # the default elsewhere, would also change its kept modes with n)
    method = full_model_method(s.basis)
    conv = study.convergence(s.basis, s.basis_convergence_modes, method)
    text = (
        f"<p>The quintic's response{_ref(study, 'Fig. 6')} on the {html.escape(s.basis)} "
        "basis (sines, cosines and boundary-layer "
        "functions in the clamped subspace), whose frozen-length frequencies converge to the "
        "tensioned beam's where the clamped beam's modes do not (the differences of the "
        "clamped table above stay large at n = 60). Each n is the model itself, by "
        f"{html.escape(METHODS[method].label)}, not its reduced form.</p>"
    )
    text += _convergence_html(conv)
    return Section("basis-convergence", f"Convergence on the {s.basis} basis", text, conv)


@section("sway")
def sway_section(study: Study) -> Section:
    s = study.settings
    data = study.result(
        ("sway", s.basis),
        lambda: sway_account(study.case, basis=s.basis),
        "building sway: resonance map, steady state at every floor, trips through resonance",
    )
    return Section("sway", "Building sway", sway_fragment(data), data, sway_figures(data))


@section("shaping")
def shaping_section(study: Study) -> Section:
    s = study.settings
    data = study.result(
        ("shaping", s.optimal_modes, s.basis, s.optimal_intervals),
        lambda: shaping_account(
            study.case,
            modes=s.optimal_modes,
            basis=s.basis,
            intervals=s.optimal_intervals,
            optima={"comfortable": study.optimum(), "structured": study.structured()},
            progress=study.progress,
            workers=s.workers if s.workers >= 2 else 0,
        ),
        "what shaping can do: the adiabatic split, the amplification over all states",
    )
    return Section(
        "shaping",
        "What shaping can and cannot do",
        shaping_html(data),
        data,
        {"shaping.png": shaping_figure(data)},
    )


@section("export")
def export_section(study: Study) -> Section:
    n = study.settings.export_modes
    case = study.case

    def write(folder: Path) -> None:
        study.progress(f"exporting C code, n = {n} ...")
        write_export(case.prototype, n, folder / "export_prototype")
        write_export(case.model, n, folder / "export_model")

    text = (
        f"<p>The right-hand side, its Jacobian and the energy of prototype and model as C "
        f"code with n = {n} clamped modes: <code>export_prototype/</code>, "
        "<code>export_model/</code>.</p>"
    )
    return Section("export", "Exported C code", text, {"modes": n}, write=write)

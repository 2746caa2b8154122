"""``hoistcable run``: one comparison report of a case, written into a folder:
``index.html`` (readable offline, figures beside it), ``summary.json`` (every figure the
page shows), the model drive's servo tables for each profile and the exported C code."""

from __future__ import annotations

import html
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from hoistcable.analysis.comparison import compare_model_with_prototype
from hoistcable.analysis.convergence import convergence_study
from hoistcable.analysis.design import DESIGN_LABELS, design_summary, optimization_summary
from hoistcable.analysis.frequency_table import frequency_table
from hoistcable.analysis.plots import plot_comparison, plot_profiles, plot_tensions, save_figure
from hoistcable.analysis.profile_report import COMFORT_JERK_M_S3
from hoistcable.analysis.reproduction import build_table
from hoistcable.analysis.tension_study import tension_study
from hoistcable.analysis.tradeoff import plot_tradeoff, tradeoff
from hoistcable.planning.catalog import named_profile
from hoistcable.planning.drive_formats import write_drive_tables
from hoistcable.planning.metrics import ride_metrics
from hoistcable.planning.optimal import optimize_profile
from hoistcable.planning.profile import PiecewiseProfile
from hoistcable.planning.quintic import PAPER_BETA, quintic_for
from hoistcable.planning.ruckig_trajectory import plan_ruckig
from hoistcable.planning.scaled import scale_profile, table6_similarity
from hoistcable.planning.servo import pvt_table, servo_table, write_servo_table
from hoistcable.symbolic import strict_json
from hoistcable.symbolic.export import write_export
from hoistcable.symbolic.files import write_folder_atomic
from hoistcable.symbolic.lab import Lab
from hoistcable.symbolic.parameters import Case

__all__ = ["ReportSettings", "build_report"]


@dataclass(frozen=True)
class ReportSettings:
    """How much the report computes; the defaults are the paper's (n = 30, 1000 intervals)."""

    modes: int = 30
    intervals: int = 1000
    convergence_modes: tuple[int, ...] = (10, 20, 30, 40, 60, 100)
    front_betas: tuple[float, ...] = (0.05, 0.1, 1 / 6, 0.25, 0.35, 0.5)
    front_jerks_m_s3: tuple[float, ...] | None = None  # multiples of the quintic's peak jerk
    export_modes: int = 30
    optimal_modes: int = 30
    optimal_intervals: int = 80  # its gain survives the CVODES check at n = 60-100 (benchmarks)
    robust_modes: int = 10
    design_simulations: int = 200  # at most this many feasible designs simulated; 0: no search
    front_durations_s: tuple[float, ...] | None = None  # ruckig's minimum to 1.1 x quintic
    extra_profiles: dict[str, PiecewiseProfile] = field(default_factory=dict)


def _robustness(
    case: Case, settings: ReportSettings, progress: Callable[[str], None]
) -> dict[str, Any]:
    """The E(T) optimum and the robust optimum at the same n, with their mean and
    worst-case energy amplification over all initial states (objective 4)."""
    n, N = settings.robust_modes, settings.optimal_intervals
    out = {}
    for objective in ("final-energy", "robust"):
        progress(f"optimal profile, objective {objective}, n = {n} ...")
        r = optimize_profile(
            case.prototype, objective=objective, modes=n, intervals=N, robust_metrics=True
        )
        out[objective] = {
            **r.info["amplification"],
            "residual_energy_nlp_J": r.residual_energy_nlp_J,
            "warm_start_residual_energy_nlp_J": r.quintic_residual_energy_nlp_J,
            "iterations": r.iterations,
            "solve_time_s": r.solve_time_s,
        }
    return out


def _prototype_profiles(case: Case, settings: ReportSettings) -> dict[str, PiecewiseProfile]:
    quintic = quintic_for(case.prototype.elevator, PAPER_BETA)
    v, a = quintic.peak_velocity_m_s, quintic.peak_acceleration_m_s2
    profiles = {
        "quintic (Table 5)": quintic,
        "ruckig, quintic's jerk": plan_ruckig(quintic.travel_m, v, a, quintic.peak_jerk_m_s3),
        f"ruckig, {COMFORT_JERK_M_S3:g} m/s³": plan_ruckig(
            quintic.travel_m, v, a, COMFORT_JERK_M_S3
        ),
    }
    result = optimize_profile(
        case.prototype, modes=settings.optimal_modes, intervals=settings.optimal_intervals
    )
    profiles[f"optimal, E(T), n = {settings.optimal_modes}, N = {settings.optimal_intervals}"] = (
        result.profile
    )
    profiles.update(settings.extra_profiles)
    return profiles


def _fmt(value: Any, digits: int = 4) -> str:
    if value is None:
        return "–"
    if isinstance(value, float):
        if math.isinf(value):
            return "inf"
        return f"{value:.{digits}g}"
    return html.escape(str(value))


def _table(header: list[str], rows: list[list[Any]], cls: str = "") -> str:
    head = "".join(f"<th>{html.escape(h)}</th>" for h in header)

    def cell(c: Any) -> str:
        text = (
            isinstance(c, str)
            and not c.replace(".", "")
            .replace("-", "")
            .replace("+", "")
            .replace("%", "")
            .strip()
            .isdigit()
        )
        return f'<td class="t">{_fmt(c)}</td>' if text else f"<td>{_fmt(c)}</td>"

    body = "".join("<tr>" + "".join(cell(c) for c in row) + "</tr>" for row in rows)
    return f'<table class="{cls}"><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>'


def _drive_tables(rows: list[dict[str, Any]]) -> str:
    """The controller tables written to servo/, linked, with the drive's interpolation error."""
    head = "".join(
        f"<th>{h}</th>"
        for h in (
            "profile",
            "format",
            "file",
            "cycle [s]",
            "interpolation",
            "error [counts]",
            "error [m/s]",
        )
    )
    body = []
    for r in rows:
        if r["file"] is None:
            cells = [html.escape(r["profile"]), html.escape(r["format"]), "not written"]
            cells += ["", "", html.escape(r["note"]), ""]
        else:
            link = f'<a href="servo/{html.escape(r["file"])}">{html.escape(r["file"])}</a>'
            cycle = "region" if r["cycle_s"] is None else _fmt(r["cycle_s"])
            cells = [
                html.escape(r["profile"]),
                html.escape(r["format"]),
                link,
                cycle,
                html.escape(r["interpolation"]),
                _fmt(r["interpolation_error_counts"], 3),
                _fmt(r["interpolation_error_m_s"], 3),
            ]
        body.append("<tr>" + "".join(f"<td>{c}</td>" for c in cells) + "</tr>")
    intro = (
        "<p>Each table in the format its controller loads, at the longest cycle at which the "
        "drive's own interpolation between the points stays within 1 encoder count of the "
        "profile (<code>servo-table --cycle auto</code>).</p>"
    )
    rows_html = "".join(body)
    return f'{intro}<table class="drive"><thead><tr>{head}</tr></thead><tbody>{rows_html}</tbody></table>'


CSS = """
body { font-family: system-ui, sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; color: #222; }
h1 { font-size: 1.6em; } h2 { border-bottom: 1px solid #ccc; padding-bottom: .2em; margin-top: 2em; }
table { border-collapse: collapse; margin: 1em 0; font-size: .9em; }
th, td { border: 1px solid #ddd; padding: .25em .5em; text-align: right; vertical-align: top; }
th { background: #f3f3f3; } td:first-child, th:first-child { text-align: left; }
table.notes td:last-child { text-align: left; max-width: 32em; font-size: .85em; }
td.t { text-align: left; }
img { max-width: 100%; border: 1px solid #eee; } .bad { color: #a00; } nav a { margin-right: 1em; }
"""


def build_report(
    case: Case,
    directory: str | Path = "report",
    *,
    settings: ReportSettings | None = None,
    force: bool = False,
    progress: Callable[[str], None] = lambda s: None,
    lab: Lab | None = None,
) -> Path:
    """Compute everything and write the report folder, whole or not at all; the designs are
    checked against ``lab`` (default the paper's)."""
    settings = settings or ReportSettings()
    started = time.perf_counter()

    def build(tmp: Path) -> dict[str, Any]:
        summary = _compute_and_write(case, tmp, settings, progress, lab)
        summary["run_time_s"] = time.perf_counter() - started
        text = strict_json.dumps(summary, indent=1, default=_json_default)
        (tmp / "summary.json").write_text(text, encoding="utf-8")
        return summary

    summary = write_folder_atomic(directory, build, force=force)
    directory = Path(directory)
    progress(f"wrote {directory}/index.html in {summary['run_time_s']:.0f} s")
    return directory


def _json_default(value: Any) -> Any:
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    return str(value)


def _verdict_html(design: dict[str, Any]) -> str:
    """The lab's checks of every design side by side, and the search's result."""
    designs = {k: design[k] for k in DESIGN_LABELS if design.get(k)}
    first = next(iter(designs.values()))
    rows = [
        [
            check["name"],
            *(
                f"{_fmt(d['checks'][i]['value'])} / {_fmt(d['checks'][i]['limit'])} "
                + ("ok" if d["checks"][i]["ok"] else "FAIL")
                for d in designs.values()
            ),
        ]
        for i, check in enumerate(first["checks"])
    ]
    rows.append(["feasible", *("yes" if d["feasible"] else "no" for d in designs.values())])
    text = "<p>The lab's checks of each design under its Eq. (51) profile (value / limit):</p>"
    text += _table(["check", *(DESIGN_LABELS[k] for k in designs)], rows)
    if "search" in design:
        s, best = design["search"], design.get("optimized_design")
        text += (
            f"<p>Design search: {s['candidates_screened']} candidates of the lab screened by "
            f"the checks, {s['feasible']} feasible, {s['simulated']} simulated in "
            f"{s['wall_time_s']:.0f} s. "
        )
        if best is None:
            text += "No design of the lab passes every check.</p>"
        else:
            p = best["parameters"]
            text += html.escape(
                f"Best: {p['material']} band {p['band_width_m'] * 1e3:.4g} mm x "
                f"{p['band_thickness_m'] * 1e3:.3g} mm, l0 = {p['initial_length_m']:g} m, car "
                f"{p['car_mass_kg']:g} kg, {p['pulley_diameter_m'] * 1e3:.4g} mm pulley, T0 = "
                f"{p['nominal_tension_N']:.4g} N: predicted ε = "
                f"{best['predicted_error_percent']:.3f} % (Eq. 64)"
            )
            refs = ", ".join(
                f"{DESIGN_LABELS[k]} "
                + (f"{v:.3f} %" if isinstance(v, float) else html.escape(str(v)))
                for k, v in design["reference_error_percent"].items()
            )
            text += f"; on the same basis: {refs}.</p>"
    return text


def _compute_and_write(
    case: Case,
    out: Path,
    settings: ReportSettings,
    progress: Callable[[str], None],
    lab: Lab | None = None,
) -> dict[str, Any]:
    figures = out / "figures"
    figures.mkdir()
    servo = out / "servo"
    servo.mkdir()
    summary: dict[str, Any] = {
        "case": case.name,
        "settings": {k: v for k, v in settings.__dict__.items() if k != "extra_profiles"},
    }
    sections: list[tuple[str, str, str]] = []

    progress("design (Secs. 3-4) ...")
    design = design_summary(case, lab)
    if settings.design_simulations:
        progress(f"  design search of the lab, n = {settings.modes} ...")
        design.update(
            optimization_summary(
                case, lab, modes=settings.modes, max_simulations=settings.design_simulations
            )
        )
    summary["design"] = design
    rows = [
        [
            r["name"],
            r["prototype"],
            r["model"],
            r["ratio"],
            "yes" if r["matched"] else "no",
            r["meaning"],
        ]
        for r in design["pi_groups"]
    ]
    text = _table(["group", "prototype", "model", "model/prototype", "matched", "meaning"], rows)
    fs, pd = design["fully_scaled_design"], design["practical_design"]
    keys = [
        ("initial_length_m", "l0 [m]"),
        ("nominal_tension_N", "T0 [N]"),
        ("car_mass_kg", "m_e [kg]"),
        ("max_velocity_m_s", "v_max [m/s]"),
        ("max_acceleration_m_s2", "a_max [m/s²]"),
    ]
    text += "<p>Fully scaled design (Eqs. 11-13) and practical design (Eq. 14) for the model's band:</p>"
    text += _table(["", "fully scaled", "practical"], [[label, fs[k], pd[k]] for k, label in keys])
    text += f"<p>Unmatched pi groups: {', '.join(design['unmatched']) or 'none'}.</p>"
    text += _verdict_html(design)
    sections.append(("design", "Design: pi groups of prototype and model", text))

    progress("tensions (Sec. 5) ...")
    proto_q = named_profile(case, "quintic", "prototype")
    model_q = named_profile(case, "quintic", "model")
    studies = {
        "(a) prototype": tension_study(case.prototype, proto_q),
        "(b) model": tension_study(case.model, model_q),
    }
    save_figure(plot_tensions(studies), figures / "fig3_tensions.png")
    summary["tensions"] = {k: v.figures for k, v in studies.items()}
    trows = [
        [f"{k}: {name}", ", ".join(_fmt(x) for x in value) if isinstance(value, list) else value]
        for k, st in studies.items()
        for name, value in st.figures.items()
    ]
    sections.append(
        (
            "tensions",
            "Tensions at the top of the car (Fig. 3)",
            '<img src="figures/fig3_tensions.png" alt="Fig. 3">'
            + _table(["quantity", "value"], trows),
        )
    )

    progress("profiles (Sec. 6) ...")
    profiles = _prototype_profiles(case, settings)
    sim6 = table6_similarity(case)
    model_profiles = {name: scale_profile(p, sim6) for name, p in profiles.items()}
    save_figure(
        plot_profiles(profiles, "Prototype profiles (Fig. 4)"),
        figures / "fig4_prototype_profiles.png",
    )
    save_figure(
        plot_profiles(model_profiles, "Model profiles (Fig. 5), scaled by Eq. (51)"),
        figures / "fig5_model_profiles.png",
    )
    text = '<img src="figures/fig4_prototype_profiles.png" alt="Fig. 4"><img src="figures/fig5_model_profiles.png" alt="Fig. 5">'
    sections.append(("profiles", "Movement profiles (Figs. 4-5)", text))

    progress("cable responses (Sec. 7) ...")
    metrics_rows, responses, drive_rows = [], {}, []
    drive = case.model.drive
    for k, (name, profile) in enumerate(profiles.items()):
        progress(f"  {name}: prototype and model, n = {settings.modes} ...")
        c = compare_model_with_prototype(
            case,
            modes=settings.modes,
            intervals=settings.intervals,
            prototype_profile=profile,
            model_profile=model_profiles[name],
        )
        image = f"fig6_response_{k + 1}.png"
        save_figure(plot_comparison(c), figures / image)
        m = ride_metrics(profile)
        s = c.summary()
        responses[name] = {**s, "figure": f"figures/{image}"}
        metrics_rows.append(
            {
                "profile": name,
                **{k: v for k, v in m.as_dict().items() if k != "ride_quality"},
                **m.as_dict()["ride_quality"],
                "residual_energy_J": s["prototype_energy_end_J"],
                "peak_particle_displacement_m": s["prototype_peak_particle_displacement_m"],
                "energy_error_percent": s["energy_error_percent"],
            }
        )
        if drive is not None:
            base = f"model_{k + 1}"
            write_servo_table(servo_table(model_profiles[name], drive), servo / f"{base}_1ms.csv")
            write_servo_table(
                pvt_table(model_profiles[name], drive), servo / f"{base}_pvt_10ms.csv"
            )
            model_profiles[name].save(servo / f"{base}_profile.json")
            drive_rows += [
                {"profile": name, **row}
                for row in write_drive_tables(model_profiles[name], drive, servo, base)
            ]
    summary["responses"] = responses
    summary["metrics"] = metrics_rows
    header = [
        "profile",
        "flight time [s]",
        "peak |v| [m/s]",
        "peak |a| [m/s²]",
        "peak |j| [m/s³]",
        "RMS jerk [m/s³]",
        "largest jerk jump [m/s³]",
        "residual energy E(T) [J]",
        "peak displacement [m]",
        "ε [%]",
        "A95 acceleration [m/s²]",
        "A95 deceleration [m/s²]",
        "max jerk, 10 Hz [m/s³]",
        "cruise peak-to-peak a [m/s²]",
    ]
    keys = [
        "flight_time_s",
        "peak_velocity_m_s",
        "peak_acceleration_m_s2",
        "peak_jerk_m_s3",
        "rms_jerk_m_s3",
        "largest_jerk_jump_m_s3",
        "residual_energy_J",
        "peak_particle_displacement_m",
        "energy_error_percent",
        "a95_acceleration_m_s2",
        "a95_deceleration_m_s2",
        "max_jerk_m_s3",
        "cruise_peak_to_peak_m_s2",
    ]
    text = _table(header, [[r["profile"], *(r[k] for k in keys)] for r in metrics_rows], "metrics")
    text += "".join(
        f'<h3>{html.escape(name)}</h3><img src="{r["figure"]}" alt="response">'
        for name, r in responses.items()
    )
    sections.append(
        ("responses", f"Cable response of prototype and model, n = {settings.modes} (Fig. 6)", text)
    )
    if drive_rows:
        summary["drive_tables"] = drive_rows
        sections.append(
            ("drive-tables", "Servo tables for the model's drive", _drive_tables(drive_rows))
        )
    sections.insert(
        -1,
        (
            "metrics",
            "Ride and vibration metrics per profile",
            _table(
                header, [[r["profile"], *(r[k] for k in keys)] for r in metrics_rows], "metrics"
            ),
        ),
    )

    progress("flight time / residual vibration front ...")
    front = tradeoff(
        case.prototype,
        durations_s=settings.front_durations_s,
        betas=settings.front_betas,
        jerks_m_s3=settings.front_jerks_m_s3,
        check_modes=settings.modes,
        nlp_modes=settings.optimal_modes,
        intervals=settings.optimal_intervals,
        progress=progress,
    )
    summary["front"] = front
    save_figure(plot_tradeoff(front), figures / "front.png")
    text = '<img src="figures/front.png" alt="front">' + _table(
        ["kind", "β, jerk limit or T", "flight time [s]", "residual energy [J]", "note"],
        [
            [p["kind"], p["parameter"], p["flight_time_s"], p["residual_energy_J"], p["note"]]
            for p in front
        ],
    )
    sections.append(("front", "Flight time against residual vibration", text))

    robust = _robustness(case, settings, progress)
    summary["robustness"] = robust
    rows = [
        [
            "warm start (the quintic's accelerations)",
            robust["final-energy"]["warm_start_residual_energy_nlp_J"],
            robust["final-energy"]["warm_start"]["mean"],
            robust["final-energy"]["warm_start"]["worst"],
        ]
    ]
    for objective, label in (
        ("final-energy", "optimal for E(T) of the assumed disturbance"),
        ("robust", "optimal for the mean amplification"),
    ):
        r = robust[objective]
        rows.append(
            [label, r["residual_energy_nlp_J"], r["optimal"]["mean"], r["optimal"]["worst"]]
        )
    text = _table(
        [
            "profile",
            "E(T), assumed disturbance [J]",
            "mean amplification E(T)/E(0)",
            "worst amplification",
        ],
        rows,
    )
    text += (
        f"<p>In the NLP's model with n = {settings.robust_modes}. The E(T) optimum lowers the energy left "
        "by the one disturbance it was planned for, partly by exploiting that disturbance's phase; "
        "over all initial states of the cable it can leave more (compare its mean and worst "
        "amplification with the warm start's). A planner who does not know the cable's state at "
        "departure should trust the robust optimum, or the quintic where the robust optimum "
        "gains little.</p>"
    )
    sections.append(("robustness", "Which optimum to trust", text))

    progress("frequencies (Appendix A) ...")
    freqs = {t: frequency_table(case.target(t)) for t in ("prototype", "model")}
    summary["frequencies"] = freqs
    text = ""
    for t, table in freqs.items():
        text += f"<h3>{t}, l = {table['length_m']:g} m</h3>" + _table(
            ["mode", "fixed beam [Hz]", "string [Hz]", "difference [%]"],
            [
                [i, b, s_, d]
                for i, b, s_, d in zip(
                    table["mode"],
                    table["fixed_beam_Hz"],
                    table["string_Hz"],
                    table["percent_difference"],
                    strict=True,
                )
            ],
        )
    sections.append(("frequencies", "Natural frequencies (Tables 7-8)", text))

    progress("reproduction table ...")
    repro = [r.as_dict() for r in build_table(case)]
    summary["reproduction"] = repro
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
    text = f"<p>{agree} of {len(repro)} printed values agree to the printed precision; every other row explains its difference.</p>"
    text += _table(
        ["source", "quantity", "unit", "paper", "project", "rel. diff", "note"],
        rows,
        "notes reproduction",
    )
    sections.append(("reproduction", "Reproduction table", text))

    progress("convergence in the number of modes ...")
    conv = convergence_study(
        case, settings.convergence_modes, intervals=settings.intervals, progress=progress
    )
    summary["convergence"] = conv
    rows = [
        [
            r["modes"],
            r["prototype_energy_start_J"],
            r["prototype_energy_end_J"],
            r["predicted_energy_end_J"],
            r["energy_error_percent"],
            r["prototype_energy_curve_rel_diff"],
            r["prototype_displacement_curve_rel_diff"],
        ]
        for r in conv["rows"]
    ]
    text = _table(
        [
            "n",
            "E_p(0) [J]",
            "E_p(end) [J]",
            "E_m→p(end) [J]",
            "ε [%]",
            "E_p(t) diff",
            "y_p(t) diff",
        ],
        rows,
    )
    yes = [k for k, v in conv["converged_at_30"].items() if v]
    no = [k for k, v in conv["converged_at_30"].items() if not v]
    text += f"<p>Differences against n = {conv['reference_modes']}. Within 1 % at n = 30: {', '.join(yes)}. Not yet: {', '.join(no) or 'none'}.</p>"
    sections.append(("convergence", "Convergence in the number of modes", text))

    progress("exporting C code ...")
    write_export(case.prototype, settings.export_modes, out / "export_prototype")
    write_export(case.model, settings.export_modes, out / "export_model")
    nav = "".join(
        f'<a href="#{sid}">{html.escape(title.split(":")[0].split(" (")[0])}</a>'
        for sid, title, _ in sections
    )
    body = "".join(
        f'<section id="{sid}"><h2>{html.escape(title)}</h2>{content}</section>'
        for sid, title, content in sections
    )
    page = (
        f'<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><title>hoistcable report: {html.escape(case.name)}</title>'
        f"<style>{CSS}</style></head><body><h1>hoistcable report: case '{html.escape(case.name)}'</h1>"
        "<p>Lateral vibration of a hoist cable of varying length and its scaled laboratory model "
        "(Zhu &amp; Teppo, J. Sound Vib. 2003), computed by hoistcable. Servo tables are in "
        "<code>servo/</code>, C code in <code>export_*/</code>, every figure in <code>summary.json</code>.</p>"
        f"<nav>{nav}</nav>{body}</body></html>"
    )
    (out / "index.html").write_text(page, encoding="utf-8")
    summary["files"] = sorted(str(p.relative_to(out)) for p in out.rglob("*") if p.is_file())
    return summary

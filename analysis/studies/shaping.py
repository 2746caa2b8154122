"""What shaping the car's movement can and cannot do to the cable's residual vibration.

The residual energy E(T) of every profile is split into the adiabatic amplification of the
energy at departure and the part that depends on the profile (:mod:`symbolic.transition`
derives the invariant: E_k/ω_k of each frozen mode, so E_ad = Σ E_k(0) ω_k(l_end)/ω_k(l0);
E l ≈ const only for a string of fixed tension, E τ ≈ const with the wave's transit time τ
for the weighted rope). The adiabatic part is the same for every movement between the same
lengths; a profile moves only the remainder. Over all initial states the geometric mean of
the amplification is fixed (det A = Π r_k², Liouville), so what a profile gains for one
disturbance it gives back on another: the mean and worst amplification over the low modes'
states measure what the comfortable optimum keeps. The lab model predicts each profile
with the energy error ε of Eq. (64); its frozen frequencies do not follow the prototype's
(Π7, Π8), which changes its adiabatic amplification and turns the phase on which an
optimum's gain rests.

:func:`shaping_account` computes every number; :func:`shaping_html` draws the section.
"""

from __future__ import annotations

import html
import time
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from hoistcable.analysis.report.page import fmt, table
from hoistcable.analysis.studies.comparison import compare_model_with_prototype
from hoistcable.analysis.studies.profile_report import quintic_label
from hoistcable.analysis.sweeps.fanout import fan_out_values
from hoistcable.planning.catalog import named_profile
from hoistcable.planning.limits import check_count, check_instance
from hoistcable.planning.metrics import ride_quality
from hoistcable.planning.motion import car_motion
from hoistcable.planning.optimal import (
    COMFORT,
    Comfort,
    Companion,
    OptimalResult,
    optimize_profile,
)
from hoistcable.planning.profile import PiecewiseProfile
from hoistcable.planning.ruckig_trajectory import ruckig_for
from hoistcable.planning.scaled import model_similarity, to_model
from hoistcable.planning.structured import STRUCTURED_MAX_JERK_M_S3, optimize_structured
from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.parameters import Case, System
from hoistcable.symbolic.simulation import quartic_disturbance
from hoistcable.symbolic.transition import (
    adiabatic_ratios,
    amplification_matrix,
    frozen_modes,
    transition_matrix,
)

__all__ = [
    "OPTIMA",
    "residual_split",
    "shaping_account",
    "shaping_figure",
    "shaping_html",
    "transit_time_s",
]

# the optima of the account: key -> label
OPTIMA = {
    "comfortable": "comfortable optimum",
    "free": "free optimum (no comfort bounds)",
    "structured": "structured optimum (seven regions)",
    "joint": "comfortable optimum for prototype and lab model together",
}
LOW_MODES = 6  # initial states in the lowest modes: string-like, resolved by every basis here
SHOWN_MODES = 4  # modes listed one by one


def transit_time_s(model: CableModel | System, length_m: float, points: int = 2001) -> float:
    """τ = ∫_0^l √(ρ/T(x)) dx at rest, T(x) the model's tension along the rope
    (:meth:`CableModel.tension_along`; a System's by its own law, Eq. 53): the time a wave
    takes along the cable; to WKB order ω_k = kπ/τ."""
    if isinstance(model, System):
        model = CableModel(model, 1)
    xi = np.linspace(0.0, 1.0, points)
    f = np.sqrt(model.linear_density_kg_m / model.tension_along(length_m, 0.0, xi))
    return float(length_m * np.sum((f[1:] + f[:-1]) / 2 * np.diff(xi)))


def _optimum(
    key: str, case: Case, modes: int, basis: str, intervals: int, comfort: Comfort
) -> OptimalResult:
    system = case.prototype
    common = {"modes": modes, "basis": basis, "intervals": intervals, "require_success": True}
    if key == "comfortable":
        return optimize_profile(system, comfort=comfort, **common)
    if key == "joint":
        s = model_similarity(case)
        lab = Companion(case.model, s.length_ratio, s.time_ratio)
        return optimize_profile(system, comfort=comfort, companion=lab, **common)
    if key == "free":
        return optimize_profile(system, **common)
    return optimize_structured(system, max_jerk_m_s3=STRUCTURED_MAX_JERK_M_S3, **common)


def _spread(values: np.ndarray) -> dict[str, float]:
    return {
        "mean": float(values.mean()),
        "worst": float(values.max()),
        "best": float(values.min()),
        "geometric_mean": float(np.exp(np.mean(np.log(values)))),
    }


def residual_split(
    model: CableModel, profile: PiecewiseProfile, *, low_modes: int = LOW_MODES
) -> dict[str, Any]:
    """The residual energy of the model's system under ``profile`` from its disturbance
    (Eq. 62), through the transition matrix: E(T), its adiabatic part E_ad = Σ E_k(0) r_k,
    the profile's part E(T)/E_ad − 1, the first modes' energies against their adiabatic
    values, and the amplification E(T)/E(0) over all states of the lowest ``low_modes``
    modes and over all 2n states (mean, worst, best, geometric mean), with log det A."""
    system = model.system
    e = system.elevator
    l0, l1 = e.initial_length_m, e.final_length_m
    x0 = model.initial_state(l0, 0.0, quartic_disturbance(system.disturbance.amplitude_m))
    start, end = frozen_modes(model, l0), frozen_modes(model, l1)
    ratios = end.omega_rad_s / start.omega_rad_s
    E0_modes = start.energies_J(model, x0)
    E0 = float(E0_modes.sum())
    E_ad = float(E0_modes @ ratios)
    phi = transition_matrix(model, car_motion(profile, l0), profile.end_time_s)
    ET_modes = end.energies_J(model, phi @ x0)
    ET = float(ET_modes.sum())
    low_states = start.unit_states(model, min(low_modes, model.n))
    all_states = np.linalg.eigvalsh(amplification_matrix(model, phi, l0, l1))
    low_values = np.linalg.eigvalsh(amplification_matrix(model, phi, l0, l1, low_states))
    return {
        "flight_time_s": profile.duration_s,
        "residual_energy_J": ET,
        "initial_energy_J": E0,
        "ratio_simulated": ET / E0,
        "ratio_adiabatic": E_ad / E0,
        "profile_part_percent": 100 * (ET / E_ad - 1),
        "mode_energy_J": ET_modes[:SHOWN_MODES].tolist(),
        "mode_adiabatic_J": (E0_modes * ratios)[:SHOWN_MODES].tolist(),
        "amplification_low_modes": _spread(low_values),
        "amplification_all_states": _spread(all_states),
        "log_det_amplification": float(np.sum(np.log(all_states))),
        "cruise_peak_to_peak_m_s2": ride_quality(profile).cruise_peak_to_peak_m_s2,
    }


def _adiabatic(model: CableModel) -> dict[str, Any]:
    """The adiabatic prediction for the model's system and disturbance, and its parts."""
    system = model.system
    e = system.elevator
    l0, l1 = e.initial_length_m, e.final_length_m
    x0 = model.initial_state(l0, 0.0, quartic_disturbance(system.disturbance.amplitude_m))
    start = frozen_modes(model, l0)
    ratios = adiabatic_ratios(model, l0, l1)
    E0_modes = start.energies_J(model, x0)
    E0 = float(E0_modes.sum())
    return {
        "initial_energy_J": E0,
        "adiabatic_energy_J": float(E0_modes @ ratios),
        "ratio": float(E0_modes @ ratios) / E0,
        "mode_energy_fraction": (E0_modes / E0)[:SHOWN_MODES].tolist(),
        "mode_ratios": ratios[:SHOWN_MODES].tolist(),
        "low_mode_ratios": ratios[: min(LOW_MODES, model.n)].tolist(),
        "length_ratio": l0 / l1,
        "transit_time_ratio": transit_time_s(model, l0) / transit_time_s(model, l1),
        "log_det_bound": float(2 * np.sum(np.log(ratios))),
    }


def _lab_frequencies(case: Case, modes: int, basis: str) -> dict[str, Any]:
    """The adiabatic ratio of the first mode of prototype and model and its parts: the
    lengths (Π4), the weight (Π8: the transit time against the length) and the rest, mostly
    bending (Π7: the frozen frequency against the transit time)."""
    out = {}
    for target in ("prototype", "model"):
        system = case.target(target)
        e = system.elevator
        model = CableModel(system, modes, basis)
        ratio = float(adiabatic_ratios(model, e.initial_length_m, e.final_length_m)[0])
        tau = transit_time_s(model, e.initial_length_m) / transit_time_s(model, e.final_length_m)
        lengths = e.initial_length_m / e.final_length_m
        out[target] = {
            "first_mode_ratio": ratio,
            "length_ratio": lengths,
            "transit_time_ratio": tau,
            "weight_factor": tau / lengths,
            "bending_factor": ratio / tau,
        }
    return out


def _phase_rad(case: Case, profile: PiecewiseProfile, modes: int, basis: str) -> dict[str, float]:
    """∫ ω_1 dt over the trip for the prototype under ``profile`` and for the model under
    the case's scaling (a dimensionless phase, so the two compare directly), with ω_1 the
    frozen first frequency along the way."""
    out = {}
    for target, prof in (("prototype", profile), ("model", to_model(case, profile))):
        system = case.target(target)
        e = system.elevator
        model = CableModel(system, modes, basis)
        grid = np.linspace(e.final_length_m, e.initial_length_m, 25)
        omega = np.array([frozen_modes(model, l).omega_rad_s[0] for l in grid])
        t = np.linspace(prof.start_time_s, prof.end_time_s, 4001)
        l = e.initial_length_m - prof.position(t)
        w = np.interp(l, grid, omega)
        out[target] = float(np.sum((w[1:] + w[:-1]) / 2 * np.diff(t)))
    out["difference"] = out["model"] - out["prototype"]
    return out


def _profile_task(task: dict[str, Any]) -> dict[str, Any]:
    """One profile of the account, run on a worker: its optimum when it has none yet, then
    its residual split at ``check_modes`` and the lab model's prediction of it."""
    cpu = time.process_time()
    case, key = task["case"], task["key"]
    result, solve = task["result"], {}
    if task["profile"] is None and result is None:
        t0 = time.perf_counter()
        result = _optimum(
            key, case, task["modes"], task["basis"], task["intervals"], task["comfort"]
        )
        solve["time_s"] = time.perf_counter() - t0
    profile = task["profile"] if result is None else result.profile
    if result is not None:
        solve.update(
            {
                "iterations": result.iterations,
                "modes": result.modes,
                "intervals": result.intervals,
                "residual_energy_nlp_J": result.residual_energy_nlp_J,
                "gain_nlp_percent": result.summary()["gain_nlp_percent"],
                "max_jerk_m_s3": result.info["max_jerk_m_s3"],
            }
        )
    model = CableModel(case.prototype, task["check_modes"], task["basis"])
    row = {"key": key, "profile": task["label"], **residual_split(model, profile)}
    c = compare_model_with_prototype(
        case,
        modes=task["lab_modes"],
        basis=task["basis"],
        intervals=400,
        prototype_profile=profile,
        model_profile=to_model(case, profile),
    )
    s = c.summary()
    row["epsilon_percent"] = c.energy_error_percent
    row["lab_prototype_residual_energy_J"] = s["prototype_energy_end_J"]
    row["lab_predicted_residual_energy_J"] = s["predicted_energy_end_J"]
    row["lab_predicted_ratio"] = s["predicted_energy_end_J"] / s["predicted_energy_start_J"]
    phase = _phase_rad(case, profile, task["lab_modes"], task["basis"])
    return {
        "row": row,
        "solve": solve or None,
        "phase": phase,
        "cpu_time_s": time.process_time() - cpu,
    }


def shaping_account(
    case: Case,
    *,
    modes: int = 12,
    basis: str = "layered",
    intervals: int = 40,
    check_modes: int | None = None,
    lab_modes: int | None = None,
    comfort: Comfort = COMFORT,
    optima: Mapping[str, OptimalResult] | None = None,
    progress: Callable[[str], None] = lambda s: None,
    workers: int | None = None,
    scheduler: str | None = None,
) -> dict[str, Any]:
    """Every number of the section "What shaping can and cannot do" for the case's
    prototype at its quintic's flight time (JSON-able).

    The optima (:data:`OPTIMA`) are planned with ``modes`` functions of ``basis`` and
    ``intervals`` jerk steps, or taken from ``optima`` (key -> :class:`OptimalResult`,
    e.g. the report's own); the structured one under |j| ≤ 1.5 m/s³, the joint one for the
    prototype and the lab model (the case's scaling) together. Every profile is then
    re-simulated at ``check_modes`` (default 2 ``modes``) through its transition matrix:
    E(T) of the case's disturbance (Eq. 62), its adiabatic part, and the amplification over the
    initial states of the lowest modes. The lab model's ε (Eq. 64) uses ``lab_modes``
    (default ``modes``) for both systems, as :func:`analysis.studies.comparison` does. The
    profiles run in parallel through :func:`analysis.sweeps.fanout.fan_out` (``workers``: default
    one per core; or a running ``scheduler``).
    """
    check_instance("case", case, Case)
    check_count("modes", modes)
    check_count("intervals", intervals)
    check_modes = 2 * modes if check_modes is None else check_count("check_modes", check_modes)
    lab_modes = modes if lab_modes is None else check_count("lab_modes", lab_modes)
    for key, result in (optima or {}).items():
        if key not in OPTIMA:
            raise ParameterError("optima", key, "must be one of " + ", ".join(OPTIMA))
        check_instance(f"optima[{key!r}]", result, OptimalResult)
    started, cpu = time.perf_counter(), time.process_time()
    e = case.prototype.elevator
    quintic = named_profile(case, "quintic", "prototype")
    common = {
        "case": case,
        "modes": modes,
        "basis": basis,
        "intervals": intervals,
        "comfort": comfort,
        "check_modes": check_modes,
        "lab_modes": lab_modes,
    }
    tasks = [
        {**common, "key": "quintic", "label": quintic_label(case), "profile": quintic},
        {
            **common,
            "key": "ruckig",
            "label": "ruckig, the quintic's jerk",
            "profile": ruckig_for(e, quintic.peak_jerk_m_s3),
        },
    ]
    tasks += [
        {**common, "key": key, "label": label, "profile": None} for key, label in OPTIMA.items()
    ]
    for task in tasks:
        task["result"] = (optima or {}).get(task["key"])
    progress(
        f"shaping: {len(tasks)} profiles (optima planned with n = {modes}, N = {intervals}), "
        f"re-simulated at n = {check_modes}, the lab at n = {lab_modes} ..."
    )
    outcomes = fan_out_values(
        _profile_task,
        tasks,
        workers=workers,
        scheduler=scheduler,
        progress=progress,
        label=lambda task: f"shaping: {task['key']}",
    )
    rows = [o["row"] for o in outcomes]
    quintic_row = rows[0]
    for row in rows:
        row["gain_percent"] = 100 * (
            1 - row["residual_energy_J"] / quintic_row["residual_energy_J"]
        )
        for side in ("prototype", "predicted"):
            row[f"lab_{side}_gain_percent"] = 100 * (
                1
                - row[f"lab_{side}_residual_energy_J"]
                / quintic_row[f"lab_{side}_residual_energy_J"]
            )
    solves = {t["key"]: o["solve"] for t, o in zip(tasks, outcomes, strict=True) if o["solve"]}
    return {
        "model_scaling": case.model_scaling,
        "settings": {
            "modes": modes,
            "basis": basis,
            "intervals": intervals,
            "check_modes": check_modes,
            "lab_modes": lab_modes,
            "low_modes": min(LOW_MODES, check_modes),
            "cruise_peak_to_peak_bound_m_s2": comfort.cruise_peak_to_peak_m_s2,
            "jerk_variation_bound": comfort.jerk_variation,
            "structured_max_jerk_m_s3": STRUCTURED_MAX_JERK_M_S3,
        },
        "adiabatic": _adiabatic(CableModel(case.prototype, check_modes, basis)),
        "profiles": rows,
        "solves": solves,
        "lab": {
            "frequencies": _lab_frequencies(case, lab_modes, basis),
            "phase_rad": {t["key"]: o["phase"] for t, o in zip(tasks, outcomes, strict=True)},
        },
        "time_s": time.perf_counter() - started,
        # this process's and the workers' (the C compiler's children not counted)
        "cpu_time_s": time.process_time() - cpu + sum(o["cpu_time_s"] for o in outcomes),
    }


# -- the section -------------------------------------------------------------------------
def _plot_split(data: dict[str, Any]):
    import matplotlib.pyplot as plt

    rows = data["profiles"]
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 3.8))
    x = np.arange(len(rows))
    left.bar(x, [r["ratio_simulated"] for r in rows], color="tab:blue", label="simulated E(T)/E(0)")
    left.axhline(
        data["adiabatic"]["ratio"], color="k", ls="--", label="adiabatic Σ E_k(0) r_k / E(0)"
    )
    left.axhline(data["adiabatic"]["length_ratio"], color="tab:gray", ls=":", label="E l = const")
    lo = min(min(r["ratio_simulated"] for r in rows), data["adiabatic"]["ratio"])
    left.set_ylim(0.9 * lo, 1.03 * data["adiabatic"]["length_ratio"])
    left.set_xticks(x, [r["key"] for r in rows], rotation=20)
    left.set_ylabel("E(T) / E(0)")
    left.set_title("Residual energy: adiabatic part and the profile's")
    left.legend(fontsize="small", loc="lower left")
    for i, r in enumerate(rows):
        a = r["amplification_low_modes"]
        right.errorbar(
            i,
            a["geometric_mean"],
            yerr=[[a["geometric_mean"] - a["best"]], [a["worst"] - a["geometric_mean"]]],
            fmt="none",
            ecolor="tab:gray",
            capsize=4,
        )
        right.plot(i, a["mean"], "o", color="tab:red", label="mean" if i == 0 else None)
        right.plot(
            i,
            r["ratio_simulated"],
            "s",
            color="tab:blue",
            label="the case's disturbance (Eq. 62)" if i == 0 else None,
        )
    right.axhline(data["adiabatic"]["ratio"], color="k", ls="--", label="adiabatic")
    right.set_xticks(x, [r["key"] for r in rows], rotation=20)
    right.set_ylabel("E(T) / E(0)")
    right.set_title(
        f"Over all states of the lowest {data['settings']['low_modes']} modes (bars: best to worst)"
    )
    right.legend(fontsize="small")
    fig.tight_layout()
    return fig


def shaping_figure(data: dict[str, Any]):
    """The section's figure: each profile's E(T)/E(0) against the adiabatic part."""
    return _plot_split(data)


def shaping_html(data: dict[str, Any], figure: str = "figures/shaping.png") -> str:
    """The section's HTML fragment, its figure (:func:`shaping_figure`) linked as
    ``figure``."""
    s, ad, rows = data["settings"], data["adiabatic"], data["profiles"]
    lab = data["lab"]["frequencies"]
    by_key = {r["key"]: r for r in rows}
    text = f'<img src="{html.escape(figure)}" alt="adiabatic split">'
    text += (
        f"<p>The cable's energy at departure, E(0) = {fmt(ad['initial_energy_J'])} J, is "
        f"{fmt(100 * ad['mode_energy_fraction'][0], 3)} % in the first mode. A slowly moving "
        "cable keeps the action E_k/ω_k of each mode, so at arrival E_ad = Σ E_k(0) "
        f"ω_k(l_end)/ω_k(l0) = {fmt(ad['ratio'])} E(0) for <em>every</em> movement between "
        f"the two lengths (E l = const would give {fmt(ad['length_ratio'])}: the rope's weight "
        f"lowers the ratio to that of the wave's transit time, {fmt(ad['transit_time_ratio'])}). "
        "What a profile changes is only the remainder, E(T)/E_ad − 1:</p>"
    )
    text += table(
        [
            "profile",
            "T [s]",
            "E(T) [J]",
            "E(T)/E(0)",
            "profile's part [%]",
            "gain on the quintic [%]",
            "cruise p-p [m/s²]",
        ],
        [
            [
                r["profile"],
                r["flight_time_s"],
                r["residual_energy_J"],
                r["ratio_simulated"],
                r["profile_part_percent"],
                r["gain_percent"],
                r["cruise_peak_to_peak_m_s2"],
            ]
            for r in rows
        ],
    )
    c, q = by_key["comfortable"], by_key["quintic"]
    text += (
        f"<p>Over all initial states the geometric mean of E(T)/E(0) is the same for every "
        f"profile (det A = Π r_k², Liouville; here log det A = {fmt(c['log_det_amplification'], 6)} "
        f"for the comfortable optimum, {fmt(q['log_det_amplification'], 6)} for the quintic, "
        f"{fmt(ad['log_det_bound'], 6)} from the frequencies): a gain for one disturbance is a loss "
        f"for another. Over the states of the lowest {s['low_modes']} modes:</p>"
    )
    text += table(
        ["profile", "mean amplification", "worst", "best", "geometric mean"],
        [
            [
                r["profile"],
                r["amplification_low_modes"]["mean"],
                r["amplification_low_modes"]["worst"],
                r["amplification_low_modes"]["best"],
                r["amplification_low_modes"]["geometric_mean"],
            ]
            for r in rows
        ],
    )
    text += (
        f"<p>The comfortable optimum's mean amplification is {fmt(c['amplification_low_modes']['mean'])} "
        f"against the quintic's {fmt(q['amplification_low_modes']['mean'])}, its worst "
        f"{fmt(c['amplification_low_modes']['worst'])} against {fmt(q['amplification_low_modes']['worst'])}. "
        f"Over all {2 * s['check_modes']} states of the basis (as the robust objective takes them, "
        "the basis's boundary-layer functions included, whose own ratios are larger): mean "
        f"{fmt(c['amplification_all_states']['mean'])} against {fmt(q['amplification_all_states']['mean'])}, "
        f"worst {fmt(c['amplification_all_states']['worst'])} against "
        f"{fmt(q['amplification_all_states']['worst'])}.</p>"
    )
    text += (
        "<p>The lab model's prediction of each profile (the case's scaling, "
        f"{html.escape(str(data.get('model_scaling', 'table6')))}; Eq. 64):</p>"
    )
    text += table(
        [
            "profile",
            "ε [%]",
            "gain, prototype [%]",
            "gain, model's prediction [%]",
            "phase ∫ω₁dt, model − prototype [rad]",
        ],
        [
            [
                r["profile"],
                r["epsilon_percent"],
                r["lab_prototype_gain_percent"],
                r["lab_predicted_gain_percent"],
                data["lab"]["phase_rad"][r["key"]]["difference"],
            ]
            for r in rows
        ],
    )
    p, m = lab["prototype"], lab["model"]
    text += (
        f"<p>Why: the model's first mode is amplified {fmt(m['first_mode_ratio'])} times between "
        f"its lengths, the prototype's {fmt(p['first_mode_ratio'])} times. Of that, the lengths "
        f"(Π4) give {fmt(m['length_ratio'])} and {fmt(p['length_ratio'])}, the weight (Π8: "
        f"the transit time against the length) {fmt(m['weight_factor'])} and "
        f"{fmt(p['weight_factor'])}, the bending at the short length (Π7) "
        f"{fmt(m['bending_factor'])} and {fmt(p['bending_factor'])}. The same mismatch "
        "turns the phase of the vibration over the trip (last column), and an optimum's gain "
        "rests on that phase.</p>"
    )
    j = by_key["joint"]
    same_sign = j["lab_predicted_gain_percent"] * j["lab_prototype_gain_percent"] > 0
    close = (
        same_sign and 0.5 <= j["lab_predicted_gain_percent"] / j["lab_prototype_gain_percent"] <= 2
    )
    verdict = (
        "the lab would confirm it, within a factor of two"
        if close
        else "the lab would see the sign of the gain, not its size"
        if same_sign
        else "the lab would still not see it"
    )
    text += (
        f"<p>Planned for prototype and model together (the sum of the two residual energies, "
        f"each over its quintic's), the comfortable optimum gains "
        f"{fmt(j['lab_prototype_gain_percent'], 3)} % on the prototype where the model predicts "
        f"{fmt(j['lab_predicted_gain_percent'], 3)} % (planned for the prototype alone: "
        f"{fmt(c['lab_prototype_gain_percent'], 3)} % and {fmt(c['lab_predicted_gain_percent'], 3)} %): "
        f"{verdict}.</p>"
    )
    text += (
        f"<p>Settings: optima planned with n = {s['modes']} ({s['basis']} basis), N = "
        f"{s['intervals']}, comfort bound {s['cruise_peak_to_peak_bound_m_s2']} m/s² and jerk "
        f"variation {s['jerk_variation_bound']} x the quintic's, the structured one under |j| ≤ "
        f"{s['structured_max_jerk_m_s3']} m/s³; re-simulated at n = {s['check_modes']}; lab "
        f"at n = {s['lab_modes']}. Computed in {fmt(data['time_s'], 3)} s ({fmt(data['cpu_time_s'], 3)} s of CPU).</p>"
    )
    return text

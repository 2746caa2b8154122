"""What ``hoistcable profile`` shows: the regions of a profile, its ride metrics and the
comparison of the quintic with ruckig at equal limits."""

from __future__ import annotations

import math
from typing import Any

from hoistcable.planning.catalog import named_profile
from hoistcable.planning.limits import PASSENGER_JERK_M_S3
from hoistcable.planning.metrics import ride_metrics
from hoistcable.planning.profile import PiecewiseProfile
from hoistcable.symbolic import strict_json
from hoistcable.symbolic.parameters import Case
from hoistcable.symbolic.scaling import Similarity

__all__ = [
    "COMFORT_JERK_M_S3",
    "compare_quintic_ruckig",
    "comparison_profiles",
    "comparison_rows",
    "format_comparison",
    "format_profile",
    "profile_summary",
]

COMFORT_JERK_M_S3 = PASSENGER_JERK_M_S3  # ruckig's comfortable jerk limit


def profile_summary(profile: PiecewiseProfile) -> dict[str, Any]:
    """Regions, metrics and the planner's notes as plain data (JSON-ready: an infinite
    jerk is null, with the reason beside it)."""
    summary = {
        "kind": profile.kind,
        "duration_s": profile.duration_s,
        "travel_m": profile.travel_m,
        "breakpoints_s": profile.breakpoints_s.tolist(),
        "position_coefficients": profile.coefficients.tolist(),
        "metrics": ride_metrics(profile).as_dict(),
        "infinite_jerk": profile.infinite_jerk,
        "info": dict(profile.info),
    }
    jump = "infinite: the acceleration jumps at a breakpoint (β = 0)"
    reasons = dict.fromkeys(("peak_jerk_m_s3", "rms_jerk_m_s3", "largest_jerk_jump_m_s3"), jump)
    reasons["max_jerk_m_s3"] = jump
    return strict_json.finite(summary, reasons)


def _num(x: float, digits: int = 5) -> str:
    return "inf" if math.isinf(x) else f"{x:.{digits}g}"


def format_profile(profile: PiecewiseProfile) -> str:
    out = [f"{profile.kind} profile: {profile.travel_m:.6g} m in {profile.duration_s:.6g} s"]
    header = "region   t_end [s]  " + "".join(
        f"{'C' + str(n):>13}" for n in range(profile.degree + 1)
    )
    out += [header, "-" * len(header)]
    for i in range(profile.region_count):
        row = "".join(f"{_num(c, 6):>13}" for c in profile.coefficients[i])
        out.append(f"{i + 1:>6}  {profile.breakpoints_s[i + 1]:>10.6g}  {row}")
    m = ride_metrics(profile)
    q = m.ride_quality
    out += [
        "",
        f"flight time {_num(m.flight_time_s)} s, peak |v| {_num(m.peak_velocity_m_s)} m/s, "
        f"|a| {_num(m.peak_acceleration_m_s2)} m/s², |j| {_num(m.peak_jerk_m_s3)} m/s³",
        f"RMS jerk {_num(m.rms_jerk_m_s3)} m/s³, largest jerk jump "
        f"{_num(m.largest_jerk_jump_m_s3)} m/s³, "
        f"time at >= 95 % of v_max {_num(m.time_near_max_velocity_s)} s",
        f"ISO 18738-1 (10 Hz low-pass): max acceleration {_num(q.max_acceleration_m_s2)}, "
        f"deceleration {_num(q.max_deceleration_m_s2)} m/s², A95 {_num(q.a95_acceleration_m_s2)}"
        f" and {_num(q.a95_deceleration_m_s2)} m/s², max jerk {_num(q.max_jerk_m_s3)} m/s³, "
        f"cruise ({_num(q.acceleration_end_s)} s to {_num(q.deceleration_start_s)} s) "
        f"peak-to-peak {_num(q.cruise_peak_to_peak_m_s2, 3)} m/s²",
    ]
    out += [f"note: {n}" for n in profile.info.get("notes", [])]
    return "\n".join(out)


def quintic_label(case: Case) -> str:
    """The quintic's name on a page: Table 5's for the paper's case, else the case's own."""
    return "quintic (Table 5)" if case.is_paper else "quintic"


def comparison_profiles(
    case: Case, target: str, *, variant: str | None = None, beta: float = 1 / 6
) -> dict[str, PiecewiseProfile]:
    """The quintic (first) and ruckig at the quintic's own peak jerk and at the comfort jerk
    (1.5 m/s³ for the prototype, scaled by Eq. 51 for the model), by label. At β = 0 the
    quintic's jerk is infinite and ruckig has no finite limit to match: that one is left
    out."""
    quintic = named_profile(case, "quintic", target, variant=variant, beta=beta)
    comfort = COMFORT_JERK_M_S3
    if target == "model":
        comfort = Similarity.between(case.prototype, case.model).to_model("jerk", comfort)
    profiles = {"quintic": quintic}
    for label, jerk in (
        ("ruckig, quintic's peak jerk", quintic.peak_jerk_m_s3),
        ("ruckig, comfort jerk", comfort),
    ):
        if not math.isinf(jerk):
            profiles[label] = named_profile(
                case, "ruckig", target, variant=variant, beta=beta, max_jerk_m_s3=jerk
            )
    return profiles


def comparison_rows(profiles: dict[str, PiecewiseProfile]) -> list[dict[str, Any]]:
    """One row of ride metrics a profile of :func:`comparison_profiles` (the quintic first),
    with its jerk limit and whether it is slower than the quintic."""
    quintic = next(iter(profiles.values()))
    table = []
    for label, profile in profiles.items():
        m = ride_metrics(profile)
        table.append(
            {
                "profile": label,
                **m.as_dict(),
                "jerk_limit_m_s3": profile.info.get("max_jerk_m_s3") or quintic.peak_jerk_m_s3,
                "slower_than_quintic": profile.duration_s > quintic.duration_s * (1 + 1e-12),
            }
        )
    return table


def compare_quintic_ruckig(
    case: Case, target: str, *, variant: str | None = None, beta: float = 1 / 6
) -> list[dict[str, Any]]:
    """The rows of :func:`comparison_rows` for :func:`comparison_profiles`."""
    return comparison_rows(comparison_profiles(case, target, variant=variant, beta=beta))


def format_comparison(rows: list[dict[str, Any]], target: str) -> str:
    header = (
        f"{'profile':30}{'T [s]':>10}{'|v| [m/s]':>11}{'|a| [m/s²]':>12}{'|j| [m/s³]':>12}"
        f"{'RMS j':>10}{'max j jump':>12}"
    )
    out = [f"Quintic against ruckig, {target}, at equal v and a limits", header, "-" * len(header)]
    for r in rows:
        out.append(
            f"{r['profile']:30}{_num(r['flight_time_s'], 6):>10}{_num(r['peak_velocity_m_s']):>11}"
            f"{_num(r['peak_acceleration_m_s2']):>12}{_num(r['peak_jerk_m_s3']):>12}"
            f"{_num(r['rms_jerk_m_s3'], 4):>10}{_num(r['largest_jerk_jump_m_s3'], 4):>12}"
        )
    slower = [r["profile"] for r in rows if r["slower_than_quintic"]]
    out.append("ruckig is never slower than the quintic." if not slower else f"SLOWER: {slower}")
    out.append("The quintic's jerk is continuous; ruckig's jumps by its full limit.")
    return "\n".join(out)

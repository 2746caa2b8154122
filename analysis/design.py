"""The model-design study of Sec. 4: pi groups side by side, the fully scaled design
(Eqs. 11-13) and the practical design from the drive speed (Eq. 14)."""

from __future__ import annotations

from dataclasses import asdict
from typing import Any

from symbolic.parameters import Case, Elevator
from symbolic.pigroups import characteristic_pi_groups, compare_pi_groups
from symbolic.scaling import Similarity, fully_scaled_model, practical_model

__all__ = ["design_summary", "format_design"]


def design_summary(case: Case, *, rtol: float = 0.01) -> dict[str, Any]:
    """Everything ``hoistcable design`` shows, as plain data (JSON-ready)."""
    proto, model = case.prototype, case.model
    fully = fully_scaled_model(case)
    drive = model.drive
    drive_speed = drive.car_speed_m_s(drive.motor_working_speed_rpm) if drive else None
    practical = practical_model(case)
    comparison = compare_pi_groups(proto, model, rtol=rtol)
    similarity = Similarity.between(proto, model)

    def design(e: Elevator) -> dict[str, Any]:
        return {**asdict(e), "pi_groups": characteristic_pi_groups(e)}

    return {
        "case": case.name,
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
        "fully_scaled_design": design(fully),
        "practical_design": design(practical),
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
    out = [f"Scaled-model design, case '{summary['case']}' (Zhu & Teppo 2003, Secs. 3-4)", ""]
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
    out += _table(("group", "prototype", "model", "model/proto", "matched", "meaning"), rows)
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
    return "\n".join(out)

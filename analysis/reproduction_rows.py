"""The rows of the reproduction table, section by section of the paper."""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Callable, Iterator

import numpy as np

from hoistcable.analysis.comparison import compare_model_with_prototype
from hoistcable.analysis.frequency_table import frequency_table
from hoistcable.analysis.reproduction import Row, printed_tolerance, register
from hoistcable.analysis.tension_study import tension_study
from hoistcable.planning.catalog import named_profile
from hoistcable.planning.profile import PiecewiseProfile
from hoistcable.planning.quintic import quintic_for
from hoistcable.planning.scaled import (
    TABLE6_EFFECTIVE_PULLEY_DIAMETER_M,
    model_profile,
    table6_similarity,
)
from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.parameters import Band, Case, Drive, Elevator
from hoistcable.symbolic.pigroups import pi7, pi8, pi9
from hoistcable.symbolic.scaling import fully_scaled_model, practical_model
from hoistcable.symbolic.tension import BandLoopTensions


def _drive(case: Case) -> Drive:
    drive = case.model.drive
    if drive is None:
        raise ParameterError(
            "model.drive",
            "<missing>",
            "is needed by the paper's rows of the model's drive (Sec. 4)",
            'add a [model.drive] table, or start the file with base = "paper"',
        )
    return drive


def _band(case: Case) -> Band:
    if case.model.band is None:
        raise ParameterError(
            "model.band",
            "<missing>",
            "is needed by the paper's rows of the model's band (Sec. 4, Eq. 10)",
            'add a [model.band] table, or start the file with base = "paper"',
        )
    return case.model.band


def _diameter_interval(drive: Drive, printed: dict[float, str]) -> tuple[float, float]:
    """Pulley diameters (m) that reproduce each printed car speed at its motor speed."""
    lo, hi = 0.0, math.inf
    for rpm, text in printed.items():
        half = 0.5 * 10.0 ** (-len(text.split(".")[1]))
        per_metre = rpm / 60.0 / drive.gear_ratio * math.pi
        lo = max(lo, (float(text) - half) / per_metre)
        hi = min(hi, (float(text) + half) / per_metre)
    return lo, hi


def _speed_note(case: Case) -> str:
    drive = _drive(case)
    lo, hi = _diameter_interval(drive, {1120.0: "3.76", 1050.0: "3.53"})
    r = case.model.band_loop.pulley_radius_m if case.model.band_loop else float("nan")
    idler = Drive(
        pulley_diameter_m=2 * r,
        gear_ratio=drive.gear_ratio,
        motor_speed_limit_rpm=drive.motor_speed_limit_rpm,
        motor_working_speed_rpm=drive.motor_working_speed_rpm,
    )
    return (
        f"A {drive.pulley_diameter_m * 1e3:.0f} mm pulley gives "
        f"{drive.car_speed_m_s(1120):.3f} and {drive.car_speed_m_s(1050):.3f} m/s. "
        f"Both printed speeds follow from one effective diameter of {lo * 1e3:.2f}-"
        f"{hi * 1e3:.2f} mm, about 1.3 % less than 65 mm (the band's pitch circle or a "
        f"measured effective radius); the {r * 1e3:.0f} mm radius of the idler pulleys "
        f"(Sec. 5.2) gives {idler.car_speed_m_s(1120):.3f} and "
        f"{idler.car_speed_m_s(1050):.3f} m/s. Table 2 keeps v_maxm = 3.53 m/s."
    )


def _band_note(case: Case) -> str:
    density = case.model.elevator.linear_density_kg_m / _band(case).linear_density_kg_m(1.0)
    return (
        f"Agrees. The paper prints no density: ρm = 0.0392 kg/m implies {density:.0f} kg/m^3 "
        "for this section, a stainless steel rather than carbon steel's 7850 kg/m^3."
    )


def _car_weight_note(case: Case) -> str:
    p = case.prototype.elevator
    return (
        f"Table 1 prints T0p = 7414 N, but m_ep g = {p.car_mass_kg:g} kg x "
        f"{p.gravity_m_s2:g} m/s^2 = {p.car_mass_kg * p.gravity_m_s2:.1f} N; g = 9.807 m/s^2 "
        f"gives {p.car_mass_kg * 9.807:.1f} N, so the paper rounded g differently here. "
        "The project keeps T0p = 7414 N as an input."
    )


def _practical_tension_note(case: Case) -> str:
    speed = _drive(case).car_speed_m_s(_drive(case).motor_working_speed_rpm)
    tension = practical_model(case, max_velocity_m_s=speed).nominal_tension_N
    return (
        "Eq. (14) with the denominator v_maxp^2 (docs/errata.md). With the 65 mm pulley's "
        f"{speed:.3f} m/s instead, T0m would be {tension:.1f} N."
    )


@register
def secs_2_to_4() -> Iterator[Row]:
    """Sec. 2 (prototype), Sec. 3 (pi groups) and Sec. 4 (scaling laws and model design)."""

    def proto(case: Case) -> Elevator:
        return case.prototype.elevator

    def model(case: Case) -> Elevator:
        return case.model.elevator

    yield Row(
        "Sec. 2, Table 1",
        "T0p = m_ep g",
        "N",
        "7414",
        lambda c: proto(c).car_mass_kg * proto(c).gravity_m_s2,
        _car_weight_note,
    )
    yield Row("Eq. (9)", "Π7p = EI/(T0 l0²)", "-", "6.4e-9", lambda c: pi7(proto(c)))
    yield Row("Eq. (9)", "Π8p = g l0 ρ/T0", "-", "0.2", lambda c: pi8(proto(c)))
    yield Row(
        "Eq. (9)",
        "Π9p = m_e/(l0 ρ)",
        "-",
        "5.0",
        lambda c: pi9(proto(c)),
        lambda c: (
            f"From Table 1, Π9p = 756/(171 x 1.005) = {pi9(proto(c)):.3f}. The printed 5.0 "
            f"is 1/0.2, the inverse of the rounded Π8p: Π8p Π9p = "
            f"{pi8(proto(c)) * pi9(proto(c)):.4f} (= m_e g/T0), and 1/Π8p = "
            f"{1 / pi8(proto(c)):.3f}."
        ),
    )
    yield Row("Sec. 4", "Π8p Π9p = m_e g/T0", "-", "1", lambda c: pi8(proto(c)) * pi9(proto(c)))
    yield Row(
        "Sec. 4, Eq. (10)",
        "(EI)m of the 12.7 x 0.38 mm steel band, E = 207 GPa",
        "N m^2",
        "1.20e-2",
        lambda c: _band(c).bending_stiffness_N_m2,
        _band_note,
    )
    yield Row(
        "Sec. 4, Eq. (11)",
        "fully scaled T0m",
        "N",
        "175",
        lambda c: fully_scaled_model(c).nominal_tension_N,
    )
    yield Row(
        "Sec. 4, Eq. (12)",
        "fully scaled l0m",
        "m",
        "103.4",
        lambda c: fully_scaled_model(c).initial_length_m,
    )
    yield Row(
        "Sec. 4, Eq. (13)",
        "fully scaled m_em",
        "kg",
        "17.84",
        lambda c: fully_scaled_model(c).car_mass_kg,
    )
    yield Row(
        "Sec. 4",
        "car speed at 1120 rpm, 65 mm pulley",
        "m/s",
        "3.76",
        lambda c: _drive(c).car_speed_m_s(_drive(c).motor_speed_limit_rpm),
        _speed_note,
    )
    yield Row(
        "Sec. 4, Table 2",
        "car speed at 1050 rpm, 65 mm pulley (v_maxm)",
        "m/s",
        "3.53",
        lambda c: _drive(c).car_speed_m_s(_drive(c).motor_working_speed_rpm),
        "See the row above: the printed speeds imply a 64.1-64.2 mm effective diameter.",
    )
    yield Row(
        "Sec. 4, Eq. (14)",
        "practical T0m from v_maxm = 3.53 m/s",
        "N",
        "144",
        lambda c: practical_model(c).nominal_tension_N,
        _practical_tension_note,
    )
    yield Row("Sec. 4", "Π7m", "-", "1.3e-5", lambda c: pi7(model(c)))
    yield Row(
        "Sec. 4",
        "Π8m, upright model",
        "-",
        "0.007",
        lambda c: abs(pi8(model(c))),
    )
    yield Row("Sec. 4", "Π8m, inverted model (e = -1)", "-", "-0.007", lambda c: pi8(model(c)))
    yield Row(
        "Sec. 4, Table 2",
        "a_maxm from Π6",
        "m/s^2",
        "25.4",
        lambda c: practical_model(c).max_acceleration_m_s2,
        lambda c: (
            "The paper says Π5; the acceleration follows from Π6 = a ρ l0/T0 (docs/errata.md). "
            f"Π6 with T0m = {practical_model(c).nominal_tension_N:.2f} N from Eq. (14) gives "
            f"{practical_model(c).max_acceleration_m_s2:.2f} m/s^2; with T0m rounded to 144 N first, "
            f"as the paper did, {_a_from_pi6(c, 144.0):.2f} m/s^2. Table 2 keeps 25.4 m/s^2."
        ),
    )
    yield Row(
        "Sec. 4, Table 2",
        "l_endm from Π4",
        "m",
        "0.31",
        lambda c: practical_model(c).final_length_m,
    )
    yield Row(
        "Sec. 4",
        "prototype tension at the sheave at the start, T0p + ρp l0p g",
        "N",
        "9099",
        lambda c: proto(c).nominal_tension_N + _weight_N(proto(c)),
        lambda c: (
            f"7414 N + {_weight_N(proto(c)):.2f} N = "
            f"{proto(c).nominal_tension_N + _weight_N(proto(c)):.2f} N: the paper truncates "
            "rather than rounds (9100 N to four digits)."
        ),
    )
    yield Row(
        "Sec. 4",
        "prototype tension increase along the cable at the start",
        "%",
        "22.7",
        lambda c: 100 * _weight_N(proto(c)) / proto(c).nominal_tension_N,
    )
    yield Row(
        "Sec. 4",
        "prototype tension increase along the cable at the end",
        "%",
        "2.8",
        lambda c: 100 * _weight_N(proto(c), proto(c).final_length_m) / proto(c).nominal_tension_N,
    )
    yield Row(
        "Sec. 4",
        "model band weight at the start, ρm l0m g",
        "N",
        "0.96",
        lambda c: _weight_N(model(c)),
        lambda c: f"ρm l0m g = {_weight_N(model(c)):.4f} N: the paper truncates (0.97 N rounded).",
    )
    yield Row(
        "Sec. 4",
        "model tension increase due to band weight",
        "%",
        "0.7",
        lambda c: 100 * _weight_N(model(c)) / model(c).nominal_tension_N,
    )
    yield Row(
        "Eq. (63)",
        "y_maxm = (l0m/l0p) y_maxp",
        "mm",
        "1",
        lambda c: (
            1e3
            * model(c).initial_length_m
            / proto(c).initial_length_m
            * c.prototype.disturbance.amplitude_m
        ),
    )


def _a_from_pi6(case: Case, nominal_tension_N: float) -> float:
    """The model's a_max from Π6 of the prototype at a given model tension."""
    p, m = case.prototype.elevator, case.model.elevator
    pi6 = p.max_acceleration_m_s2 * p.linear_density_kg_m * p.initial_length_m / p.nominal_tension_N
    return pi6 * nominal_tension_N / (m.linear_density_kg_m * m.initial_length_m)


def _weight_N(elevator: Elevator, length_m: float | None = None) -> float:
    """Weight of the cable above the car, ρ l g."""
    length = elevator.initial_length_m if length_m is None else length_m
    return elevator.linear_density_kg_m * length * elevator.gravity_m_s2


# -- Sec. 6, Tables 5 and 6 --------------------------------------------------------------

TABLE5 = {  # region: (t_ip, C0..C5) as printed
    1: ("1.33", "0", "0", "0", "0", "0.106", "-0.0316"),
    2: ("6.67", "0.2", "0.5", "0.375", "0", "0", "0"),
    3: ("8", "13.5", "4.5", "0.375", "0", "-0.106", "0.0316"),
    4: ("30", "20", "5", "0", "0", "0", "0"),
    5: ("31.33", "130", "5", "0", "0", "-0.106", "0.0316"),
    6: ("36.67", "136.5", "4.5", "-0.375", "0", "0", "0"),
    7: ("38", "149.8", "0.5", "-0.375", "0", "0.106", "-0.0316"),
}
TABLE6 = {
    1: ("0.028", "0", "0", "0", "0", "8277", "-119430"),
    2: ("0.139", "0.003", "0.35", "12.72", "0", "0", "0"),
    3: ("0.166", "0.198", "3.17", "12.72", "0", "-8277", "119430"),
    4: ("0.624", "0.293", "3.53", "0", "0", "0", "0"),
    5: ("0.651", "1.907", "3.53", "0", "0", "-8277", "119430"),
    6: ("0.762", "2.002", "3.17", "-12.72", "0", "0", "0"),
    7: ("0.790", "2.197", "0.35", "-12.72", "0", "8277", "-119430"),
}
_UNITS = ("m", "m/s", "m/s^2", "m/s^3", "m/s^4", "m/s^5")


def _prototype_quintic(case: Case) -> PiecewiseProfile:
    return quintic_for(case.prototype.elevator)


def _entry(profile: PiecewiseProfile, region: int, column: int) -> float:
    """t_i (column -1) or C_column of region i (1-based) of a profile."""
    if column < 0:
        return float(profile.breakpoints_s[region])
    return float(profile.coefficients[region - 1, column])


def _table5_note(region: int, column: int, printed: str) -> Callable[[Case], str]:
    def note(case: Case) -> str:
        value = _entry(_prototype_quintic(case), region, column)
        if column == 4:
            p = case.prototype.elevator
            rounded_t1 = float(TABLE5[1][0])
            return (
                f"C4 = a_max/(4 t1^2) (Eq. 48) = {value:.5f} with t1 = 4/3 s; the printed "
                f"{printed} is a_max/(4 x {rounded_t1}^2) = "
                f"{p.max_acceleration_m_s2 / (4 * rounded_t1**2):.5f}, computed with t1 rounded "
                "to 1.33 s (C5 was not: with 1.33 s it would be -0.0319)."
            )
        if column == 0 and region in (3, 6):
            return (
                f"{value:.4f} m to more digits; the printed {printed} is rounded to one "
                "decimal (exact: p2 = 13.5333, p5 = 136.4667 with t1 = 4/3 s)."
            )
        return ""

    return note


def _table6_note(region: int, column: int, printed: str) -> Callable[[Case], str]:
    def note(case: Case) -> str:
        literal = _entry(model_profile(case, "eq51"), region, column)
        paper_inputs = _entry(model_profile(case, "table6"), region, column)
        tol = printed_tolerance(printed)
        if abs(literal - float(printed)) <= tol:
            return ""
        agrees = "agrees" if abs(paper_inputs - float(printed)) <= tol else "still differs"
        used = table6_similarity(case).model
        return (
            f"Eq. (51) with Tables 1-2 gives {literal:.6g}; the paper's own inputs (length "
            f"ratio of the travels 2.2/150, v_maxm = {used.max_velocity_m_s:.4f}"
            f" m/s, hence T0m = {used.nominal_tension_N:.2f} N by "
            f"Eq. (14)) give {paper_inputs:.6g}, which {agrees}. See the row 'Table 6 inputs'."
        )

    return note


def _table_rows(table: dict, name: str, compute_profile, note_factory) -> Iterator[Row]:
    for region, printed in table.items():
        yield Row(
            name,
            f"t{region} (end of region {region})",
            "s",
            printed[0],
            lambda c, r=region: _entry(compute_profile(c), r, -1),
            note_factory(region, -1, printed[0]),
        )
        for n in range(6):
            yield Row(
                name,
                f"C{n} of region {region}",
                _UNITS[n],
                printed[n + 1],
                lambda c, r=region, k=n: _entry(compute_profile(c), r, k),
                note_factory(region, n, printed[n + 1]),
            )


def _table6_inputs_note(case: Case) -> str:
    p, m = case.prototype.elevator, case.model.elevator
    L = m.travel_m / p.travel_m
    c4p = -_entry(_prototype_quintic(case), 3, 4)
    c5p = _entry(_prototype_quintic(case), 3, 5)
    # C_nm = C_np L (v_ratio / L)^n of Eq. (51); invert the printed C4 = 8277 ± 0.5 and
    # C5 = 119430 ± 5 for the velocity ratio at the length ratio L.
    lo4, hi4 = (((x * L**3) / c4p) ** 0.25 for x in (8276.5, 8277.5))
    lo5, hi5 = (((x * L**4) / c5p) ** 0.2 for x in (119425.0, 119435.0))
    lo, hi = max(lo4, lo5) * p.max_velocity_m_s, min(hi4, hi5) * p.max_velocity_m_s
    drive = _drive(case)
    per_metre = drive.motor_working_speed_rpm / 60.0 / drive.gear_ratio * math.pi
    d_lo, d_hi = _diameter_interval(drive, {1120.0: "3.76", 1050.0: "3.53"})
    entries = [(r, k) for r in TABLE6 for k in range(-1, 6)]

    def agree(variant: str) -> int:
        prof = model_profile(case, variant)
        ok = 0
        for r, k in entries:
            text = TABLE6[r][k + 1]
            tol = printed_tolerance(text)
            ok += abs(_entry(prof, r, k) - float(text)) <= tol * (1 + 1e-9)
        return ok

    return (
        f"Eq. (51) with Tables 1-2 reproduces {agree('eq51')} of the {len(entries)} printed "
        f"entries of Table 6; {agree('table6')} follow from the inputs the paper evidently "
        f"used. The positions C0 need the length ratio of the travels, 2.2/150 = {L:.6f}, not "
        f"l0m/l0p = {m.initial_length_m / p.initial_length_m:.6f}. Inverting the printed C4 and "
        f"C5 at that ratio gives v_maxm = {lo:.5f}-{hi:.5f} m/s, the car speed at 1050 rpm for "
        f"an effective pulley diameter of {lo / per_metre * 1e3:.3f}-{hi / per_metre * 1e3:.3f}"
        f" mm, inside the {d_lo * 1e3:.2f}-{d_hi * 1e3:.2f} mm that the Sec. 4 speeds imply; "
        f"Eq. (14) then gives T0m = 143.9 N, printed as 144 N. The profile 'table6' uses "
        f"{TABLE6_EFFECTIVE_PULLEY_DIAMETER_M * 1e3:.3f} mm."
    )


@register
def sec_6() -> Iterator[Row]:
    """Sec. 6: Table 5 (prototype profile), Table 6 (model profile), Sec. 5.1 times."""
    yield from _table_rows(TABLE5, "Table 5", _prototype_quintic, _table5_note)
    yield from _table_rows(TABLE6, "Table 6", lambda c: model_profile(c, "eq51"), _table6_note)
    yield Row(
        "Table 6",
        "Table 6 inputs: v_maxm that reproduces the printed C4, C5",
        "m/s",
        "3.53",
        lambda c: table6_similarity(c).model.max_velocity_m_s,
        _table6_inputs_note,
    )
    yield Row(
        "Sec. 5.1",
        "time of maximum acceleration (start of region 2)",
        "s",
        "1.33",
        lambda c: _entry(_prototype_quintic(c), 1, -1),
    )
    yield Row(
        "Sec. 5.1",
        "time of maximum deceleration (end of region 6)",
        "s",
        "36.67",
        lambda c: _entry(_prototype_quintic(c), 6, -1),
    )
    yield Row(
        "Sec. 1, Sec. 6",
        "prototype peak jerk (the industry limit is 1.5)",
        "m/s^3",
        "1.5",
        lambda c: _prototype_quintic(c).peak_jerk_m_s3,
        lambda c: (
            "The paper prints the limit, not the value: 'the maximum jerk falls under the "
            "range specified'. The peak jerk 1.5 a_max/(β t3) = "
            f"{_prototype_quintic(c).peak_jerk_m_s3:.4f}"
            " m/s^3 (Eqs. 39, 48) is 44 % under the 1.5 m/s^3 of Sec. 1."
        ),
    )


# -- Sec. 5: tensions ---------------------------------------------------------------------


@functools.lru_cache(maxsize=8)
def _tension_figures(case: Case, target: str, car_friction_N: float | None = None) -> dict:
    system = case.target(target)
    if car_friction_N is not None:
        loop = dataclasses.replace(system.band_loop, car_friction_N=car_friction_N)
        system = dataclasses.replace(system, band_loop=loop)
    profile = named_profile(case, "quintic", target)
    return tension_study(system, profile).figures


def _model_figure(key: str, index: int | None = None) -> Callable[[Case], float]:
    def compute(case: Case) -> float:
        value = _tension_figures(case, "model")[key]
        return value if index is None else value[index]

    return compute


FE_EXPLANATION = (
    "That one change reproduces every printed number of Sec. 5.2, given that the paper "
    "truncates (179.87 N printed 179, 0.957 mm printed 0.95, 13.16 % printed 13.1) and rounds "
    "the least μ up (0.159 to 0.16); so its calculation most likely used F_e = 6.2 N. The "
    "project keeps Table 3's inputs."
)


def _fe_note(key: str, index: int | None, printed: str, what: str = "") -> Callable[[Case], str]:
    """The note of a Sec. 5.2 row: empty where the row agrees, else the value that the car
    friction F_e = F_g = 6.2 N gives."""

    def pick(figures: dict) -> float:
        value = figures[key]
        return value if index is None else value[index]

    def note(case: Case) -> str:
        loop = case.model.band_loop
        ours = pick(_tension_figures(case, "model"))
        if abs(ours - float(printed)) <= printed_tolerance(printed) and not what:
            return ""
        alt = pick(_tension_figures(case, "model", loop.guide_friction_N))
        return (
            f"{what} With the car friction F_e = {loop.guide_friction_N:g} N (= F_g) instead of "
            f"Table 3's {loop.car_friction_N:g} N, the same computation gives {alt:.4g}. "
            + FE_EXPLANATION
        ).strip()

    return note


def _delta_lt_note(case: Case) -> str:
    loop = BandLoopTensions(case.model)
    uniform = (
        case.model.elevator.nominal_tension_N
        * loop.total_length_m
        / case.model.band_loop.axial_stiffness_N
    )
    return _fe_note("total_elongation_mm", None, "0.95")(case) + (
        f" (The stretch of the loop at a uniform T0m, T0m l_t/(EA)m = {uniform * 1e3:.4f} mm, "
        "also rounds to 0.95.)"
    )


def _mu_note(case: Case) -> str:
    phi = case.model.band_loop.motor_wrap_angle_rad
    printed = math.log(179 / 123) / phi
    return _fe_note("required_friction_coefficient", None, "0.16", "μ = ln(T7/T8)/φ (Eq. 35).")(
        case
    ) + (f" The paper's own T7 = 179 N and T8 = 123 N give μ = {printed:.4f}.")


@register
def sec_5() -> Iterator[Row]:
    """Sec. 5: the prototype cable (5.1) and the model's band loop (5.2), under the quintic."""

    def proto(key: str) -> Callable[[Case], float]:
        return lambda c: _tension_figures(c, "prototype")[key]

    yield Row(
        "Sec. 5.1",
        "T0a at maximum acceleration, t = 1.33 s",
        "N",
        "7981",
        proto("max_acceleration_T0a_N"),
    )
    yield Row(
        "Sec. 5.1",
        "T1a at maximum acceleration, t = 1.33 s",
        "N",
        "9793",
        proto("max_acceleration_T1a_N"),
        lambda c: (
            f"T0a + ρp l (g + a) = {_tension_figures(c, 'prototype')['max_acceleration_T1a_N']:.2f} N "
            "with l = 171 − 0.2 m at t1: the paper truncates."
        ),
    )
    yield Row(
        "Sec. 5.1",
        "T0a at maximum deceleration, t = 36.67 s",
        "N",
        "6847",
        proto("max_deceleration_T0a_N"),
    )
    yield Row(
        "Sec. 5.1",
        "T1a at maximum deceleration, t = 36.67 s",
        "N",
        "7040",
        proto("max_deceleration_T1a_N"),
    )
    yield Row(
        "Sec. 5.1",
        "tension change under acceleration",
        "%",
        "7.6",
        proto("acceleration_change_percent"),
    )
    yield Row(
        "Sec. 5.2",
        "m_l, linear inertia of one pulley (Eq. 31)",
        "kg",
        "0.085",
        lambda c: c.model.band_loop.pulley_linear_inertia_kg,
        lambda c: (
            f"½ π r² w ρ = {c.model.band_loop.pulley_linear_inertia_kg:.5f} kg for r = 0.032 m, "
            "w = 0.019 m, 2800 kg/m^3: the paper truncates (0.086 kg rounded). The project "
            "uses the computed value."
        ),
    )
    yield Row(
        "Sec. 5.2",
        "total elongation Δl_t of the loop",
        "mm",
        "0.95",
        _model_figure("total_elongation_mm"),
        _delta_lt_note,
    )
    yield Row(
        "Sec. 5.2",
        "T0v at the start (strain-gauge condition)",
        "N",
        "144",
        _model_figure("top_of_car_constant_velocity_start_N"),
    )
    yield Row(
        "Sec. 5.2",
        "T0v at the end position, l = 0.31 m",
        "N",
        "141.4",
        _model_figure("top_of_car_constant_velocity_end_N"),
        _fe_note(
            "top_of_car_constant_velocity_end_N",
            None,
            "141.4",
            "Eq. (21), derived anew from Eq. (20) and the constant Δl_t, matches the printed form "
            "(whose bracket before (m_em + ρ l7) is unbalanced) to 1e-12.",
        ),
    )
    for key, name, printed, index in (
        ("region2_change_percent", "smallest tension increase in region 2", "12.4", 0),
        ("region2_change_percent", "largest tension increase in region 2", "13.1", 1),
        ("region6_change_percent", "smallest tension decrease in region 6", "-20.4", 1),
        ("region6_change_percent", "largest tension decrease in region 6", "-21.1", 0),
        ("region4_top_of_car_N", "T0a at the start of region 4", "143.6", 0),
        ("region4_top_of_car_N", "T0a at the end of region 4", "141.7", 1),
    ):
        yield Row(
            "Sec. 5.2, Fig. 3b",
            name,
            "%" if "percent" in key else "N",
            printed,
            _model_figure(key, index),
            _fe_note(key, index, printed),
        )
    yield Row(
        "Sec. 5.2",
        "T7 at the start of region 2 (peak T7/T8)",
        "N",
        "179",
        _model_figure("peak_ratio_T7_N"),
        _fe_note("peak_ratio_T7_N", None, "179"),
    )
    yield Row(
        "Sec. 5.2",
        "T8 at the start of region 2 (peak T7/T8)",
        "N",
        "123",
        _model_figure("peak_ratio_T8_N"),
        _fe_note("peak_ratio_T8_N", None, "123"),
    )
    yield Row(
        "Sec. 5.2, Eq. (35)",
        "least friction coefficient against band slip",
        "-",
        "0.16",
        _model_figure("required_friction_coefficient"),
        _mu_note,
    )


# -- Appendix A: Tables 7 and 8; Sec. 7: ε ---------------------------------------------------

TABLE7 = {
    "beam": ("1.624", "3.248", "4.872", "6.496", "8.121"),
    "string": ("1.621", "3.242", "4.863", "6.485", "8.106"),
    "diff": ("0.2",) * 5,
}
TABLE8 = {
    "beam": ("108.1", "219.1", "335.8", "460.8", "596.2"),
    "string": ("101.0", "202.0", "303.0", "404.0", "505.0"),
    "diff": ("6.5", "7.8", "9.8", "12.3", "15.3"),
}
_COLUMNS = {"beam": "fixed_beam_Hz", "string": "string_Hz", "diff": "percent_difference"}


@functools.lru_cache(maxsize=16)
def _frequencies(
    case: Case, target: str, length_m: float | None = None, tension_N: float | None = None
) -> dict:
    return frequency_table(case.target(target), modes=5, length_m=length_m, tension_N=tension_N)


def _fitted_inputs(case: Case, target: str) -> tuple[float, float]:
    """(length, tension) that make the string column of Table 7 or 8 exact in the least-squares
    sense: f_i = i √(T/ρ)/(2l) fixes √(T/ρ)/l; Table 7 keeps l = l_end and solves for T,
    Table 8 keeps T = T0m and solves for l."""
    e = case.target(target).elevator
    printed = TABLE7 if target == "prototype" else TABLE8
    i = np.arange(1, 6)
    f1 = float(np.dot(i, [float(x) for x in printed["string"]]) / np.dot(i, i))
    if target == "prototype":
        return e.final_length_m, e.linear_density_kg_m * (2 * e.final_length_m * f1) ** 2
    return math.sqrt(e.nominal_tension_N / e.linear_density_kg_m) / (2 * f1), e.nominal_tension_N


def _agreeing(table: dict, printed: dict) -> int:
    return sum(
        abs(table[_COLUMNS[col]][k] - float(text)) <= printed_tolerance(text) * (1 + 1e-9)
        for col, texts in printed.items()
        for k, text in enumerate(texts)
    )


def _frequency_note(target: str, column: str, mode: int) -> Callable[[Case], str]:
    printed = TABLE7 if target == "prototype" else TABLE8

    def note(case: Case) -> str:
        ours = _frequencies(case, target)
        text = printed[column][mode - 1]
        if abs(ours[_COLUMNS[column]][mode - 1] - float(text)) <= printed_tolerance(text):
            return ""
        l, T = _fitted_inputs(case, target)
        fitted = _frequencies(case, target, l, T)
        value = fitted[_COLUMNS[column]][mode - 1]
        e = case.target(target).elevator
        beam_dev = max(
            abs(fitted["fixed_beam_Hz"][k] / float(printed["beam"][k]) - 1) for k in range(5)
        )
        if target == "prototype":
            inputs = (
                f"T = {T:.0f} N at l = {l:g} m (T/ρ = {T / e.linear_density_kg_m:.0f} m^2/s^2 instead "
                f"of {e.nominal_tension_N / e.linear_density_kg_m:.0f}; ρ = 1.6 kg/m with T = 7414 N gives "
                "the same string column but beam differences of 0.13 %, printed 0.1)"
            )
            tail = "The printed 0.2 % is (beam − string)/beam rounded."
        else:
            inputs = f"l = {l:.4f} m instead of l_end = {e.final_length_m:g} m, with T = {T:g} N,"
            tail = (
                "The printed differences are (beam − string)/beam, truncated, and the string "
                "column is i x 101.0 Hz, multiplied after rounding (404.0, 505.0)."
            )
        return (
            f"Table {'7' if target == 'prototype' else '8'} does not follow from Table "
            f"{'1' if target == 'prototype' else '2'} at l_end ({_agreeing(ours, printed)} of 15 "
            f"entries agree). Its string column fixes √(T/ρ)/l: {inputs} gives {value:.5g} here, "
            f"the string column exactly, the beam column within {beam_dev:.2%}, and "
            f"{_agreeing(fitted, printed)} of the 15 entries to the printed digits. {tail}"
        )

    return note


@functools.lru_cache(maxsize=4)
def _comparison_summary(case: Case, modes: int) -> dict:
    return compare_model_with_prototype(case, modes=modes).summary()


def _epsilon_note(case: Case) -> str:
    finer = _comparison_summary(case, 60)["energy_error_percent"]
    return (
        f"ε at the paper's n = 30 with our simulation is {_comparison_summary(case, 30)['energy_error_percent']:.2f} %; "
        f"it keeps falling with n ({finer:.2f} % at n = 60; the convergence table of "
        "'hoistcable convergence' goes to n = 150), so the paper's 9.2 % matches our converged "
        "value and n = 30 is not yet converged for ε. Inputs: prototype quintic (Table 5), "
        "model under the Table 6 profile, responses converted with Table 2's scales."
    )


@register
def appendix_a_and_sec_7() -> Iterator[Row]:
    """Tables 7 and 8 (Appendix A) and the energy error ε of Eq. (64)."""
    for target, printed, name in (("prototype", TABLE7, "Table 7"), ("model", TABLE8, "Table 8")):
        for mode in range(1, 6):
            for column, label, unit in (
                ("beam", "fixed-fixed beam frequency", "Hz"),
                ("string", "string frequency", "Hz"),
                ("diff", "percent difference (beam − string)/beam", "%"),
            ):
                yield Row(
                    name,
                    f"mode {mode}, {label}",
                    unit,
                    printed[column][mode - 1],
                    lambda c, t=target, col=column, k=mode - 1: _frequencies(c, t)[_COLUMNS[col]][
                        k
                    ],
                    _frequency_note(target, column, mode),
                )
    yield Row(
        "Sec. 7, Eq. (64)",
        "energy error ε of the model's prediction, n = 30",
        "%",
        "9.2",
        lambda c: _comparison_summary(c, 30)["energy_error_percent"],
        _epsilon_note,
    )

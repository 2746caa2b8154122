"""The rows of the reproduction table, section by section of the paper.

A note's numbers are computed from the case, or are values the paper prints (the tables
below, and the ``PRINTED_*`` constants), named in the note as the paper's.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Callable, Iterator
from decimal import Decimal
from typing import Any

import numpy as np

from hoistcable.analysis.reproduction.table import Inputs, Row, printed_tolerance, register
from hoistcable.analysis.studies.convergence import DEFAULT_MODES as CONVERGENCE_MODES
from hoistcable.analysis.studies.frequency_table import frequency_table
from hoistcable.analysis.studies.tension_study import tension_study
from hoistcable.planning.catalog import named_profile
from hoistcable.planning.profile import PiecewiseProfile
from hoistcable.planning.quintic import quintic_for
from hoistcable.planning.scaled import (
    TABLE6_EFFECTIVE_PULLEY_DIAMETER_M,
    model_profile,
    table6_similarity,
)
from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.parameters import Band, BandLoop, Case, Drive, Elevator, System
from hoistcable.symbolic.pigroups import pi7, pi8, pi9
from hoistcable.symbolic.scaling import fully_scaled_model, practical_model
from hoistcable.symbolic.tension import BandLoopTensions

# Values the paper prints, used by more than one row or note.
PRINTED_T0P = "7414"  # Table 1, N
PRINTED_PI8 = "0.2"  # Eq. (9)
PRINTED_PI9 = "5.0"  # Eq. (9)
# Sec. 4: the motor's limit and working speeds (rpm) -> the car speeds (m/s)
PRINTED_SPEEDS = {"1120": "3.76", "1050": "3.53"}
PRINTED_T0M = "144"  # Eq. (14), N
PRINTED_EI_M = "1.20e-2"  # Eq. (10), (EI)m in N m^2
PRINTED_JERK_LIMIT = "1.5"  # Sec. 1, the industry's peak jerk, m/s^3
PRINTED_EPSILON = "9.2"  # Sec. 7, Eq. (64), %
PAPER_MODES = 30  # Sec. 7: the paper's number of modes n
FINER_MODES = 60  # the ε row's note: ε at twice the paper's n
# Not from the case or the paper: the density of carbon steel that the band's is set beside.
CARBON_STEEL_DENSITY_KG_M3 = 7850.0


def _table(case: Case, target: str, name: str, needed_by: str) -> Any:
    """The table ``[target.name]`` of the case, or a ParameterError naming it."""
    value = getattr(case.target(target), name)
    if value is None:
        raise ParameterError(
            f"{target}.{name}",
            "<missing>",
            f"is needed by the paper's rows of {needed_by}",
            f'add a [{target}.{name}] table, or start the file with base = "paper"',
        )
    return value


def _drive(case: Case) -> Drive:
    return _table(case, "model", "drive", "the model's drive (Sec. 4, Table 6)")


def _band(case: Case) -> Band:
    return _table(case, "model", "band", "the model's band (Sec. 4, Eq. 10)")


def _band_loop(case: Case) -> BandLoop:
    return _table(case, "model", "band_loop", "the model's band loop (Sec. 5.2)")


# -- how a printed number follows from a computed one --------------------------------------


def _decimals(text: str) -> int:
    exponent = Decimal(text).as_tuple().exponent
    assert isinstance(exponent, int)
    return max(0, -exponent)


def _agrees(value: float, printed: str) -> bool:
    return abs(value - float(printed)) <= printed_tolerance(printed) * (1 + 1e-9)


def _truncated(value: float, printed: str) -> str:
    d = _decimals(printed)
    return f"{math.trunc(round(value * 10**d, 9)) / 10**d:.{d}f}"


def _how_printed(value: float, printed: str) -> str | None:
    """'rounded', 'truncated' or 'rounded up' when the printed text is the value so printed
    (to the printed digits), else None."""
    d = _decimals(printed)
    if _agrees(value, printed):
        return "rounded"
    if float(_truncated(value, printed)) == float(printed):
        return "truncated"
    if math.ceil(round(value * 10**d, 9)) / 10**d == float(printed):
        return "rounded up"
    return None


def _printing(value: float, printed: str, unit: str = "") -> str:
    """The computed value beside the paper's printed one, and how the one gives the other."""
    d = _decimals(printed)
    shown = f"{value:.{d + 2}f}{unit}"
    rounded = f"{value:.{d}f}"
    how = _how_printed(value, printed)
    if how == "rounded":
        return f"{shown}, printed {printed} (rounded)"
    if how is not None:
        verb = {"truncated": "truncates", "rounded up": "rounds up"}[how]
        return f"{shown}, printed {printed}: the paper {verb} ({rounded} rounded)"
    return f"{shown}, which neither rounds nor truncates to the paper's {printed}"


def _printed_note(
    lead: Callable[[Inputs], str], compute: Callable[[Inputs], float], printed: str, unit: str
) -> Callable[[Inputs], str]:
    """A note: ``lead``, then the row's value beside the paper's printed one and how the one
    gives the other."""
    return lambda i: f"{lead(i)}{_printing(compute(i), printed, ' ' + unit)}."


def _diameter_interval(drive: Drive) -> tuple[float, float]:
    """Pulley diameters (m) at the drive's gear ratio that give each printed car speed at
    its printed motor speed (Sec. 4); empty (lo > hi) when no one diameter gives both."""
    lo, hi = 0.0, math.inf
    for rpm, text in PRINTED_SPEEDS.items():
        half = printed_tolerance(text)
        per_metre = float(rpm) / 60.0 / drive.gear_ratio * math.pi
        lo = max(lo, (float(text) - half) / per_metre)
        hi = min(hi, (float(text) + half) / per_metre)
    return lo, hi


def _printed_speeds() -> str:
    rpm = list(PRINTED_SPEEDS)
    speeds = list(PRINTED_SPEEDS.values())
    return f"the paper's {' and '.join(speeds)} m/s at {' and '.join(rpm)} rpm"


def _effective_diameter(drive: Drive) -> str:
    lo, hi = _diameter_interval(drive)
    if lo > hi:
        return f"no one pulley diameter gives both of {_printed_speeds()}"
    return f"{_printed_speeds()} imply an effective diameter of {lo * 1e3:.2f}-{hi * 1e3:.2f} mm"


def _speed_note(inputs: Inputs) -> str:
    case = inputs.case
    drive = _drive(case)
    loop = _band_loop(case)
    rpm = (drive.motor_speed_limit_rpm, drive.motor_working_speed_rpm)
    idler = dataclasses.replace(drive, pulley_diameter_m=2 * loop.pulley_radius_m)
    lo, hi = _diameter_interval(drive)
    d = drive.pulley_diameter_m
    text = (
        f"A {d * 1e3:g} mm pulley gives {drive.car_speed_m_s(rpm[0]):.3f} and "
        f"{drive.car_speed_m_s(rpm[1]):.3f} m/s at {rpm[0]:g} and {rpm[1]:g} rpm. "
    )
    if lo <= hi:
        shortfall = 1 - 0.5 * (lo + hi) / d
        text += (
            f"Both of {_printed_speeds()} follow from one effective diameter of "
            f"{lo * 1e3:.2f}-{hi * 1e3:.2f} mm, about {100 * abs(shortfall):.1f} % "
            f"{'less' if shortfall > 0 else 'more'} than {d * 1e3:g} mm (the band's pitch "
            "circle or a measured effective radius); "
        )
    else:
        text += f"No one pulley diameter gives both of {_printed_speeds()}; "
    return text + (
        f"the {loop.pulley_radius_m * 1e3:g} mm radius of the idler pulleys (Sec. 5.2) gives "
        f"{idler.car_speed_m_s(rpm[0]):.3f} and {idler.car_speed_m_s(rpm[1]):.3f} m/s. The "
        f"model keeps v_maxm = {case.model.elevator.max_velocity_m_s:g} m/s as an input."
    )


def _working_speed_note(inputs: Inputs) -> str:
    return f"See the row above: {_effective_diameter(_drive(inputs.case))}."


def _band_note(inputs: Inputs) -> str:
    band = _band(inputs.case)
    rho = inputs.case.model.elevator.linear_density_kg_m
    density = rho / band.linear_density_kg_m(1.0)
    agrees = "Agrees. " if _agrees(band.bending_stiffness_N_m2, PRINTED_EI_M) else ""
    steel = (
        "close to"
        if abs(density / CARBON_STEEL_DENSITY_KG_M3 - 1) < 0.01
        else "a stainless steel rather than"
        if density > CARBON_STEEL_DENSITY_KG_M3
        else "less than"
    )
    return (
        f"{agrees}The paper prints no density: ρm = {rho:g} kg/m implies {density:.0f} kg/m^3 "
        f"for the {band.width_m * 1e3:g} x {band.thickness_m * 1e3:g} mm section, {steel} "
        f"carbon steel's {CARBON_STEEL_DENSITY_KG_M3:g} kg/m^3."
    )


def _car_weight_note(inputs: Inputs) -> str:
    p = inputs.case.prototype.elevator
    weight = p.car_mass_kg * p.gravity_m_s2
    implied_g = float(PRINTED_T0P) / p.car_mass_kg
    return (
        f"Table 1 prints T0p = {PRINTED_T0P} N, and m_ep g = {p.car_mass_kg:g} kg x "
        f"{p.gravity_m_s2:g} m/s^2 = {weight:.1f} N; the printed value is m_ep g with "
        f"g = {implied_g:.4f} m/s^2. The project keeps T0p = {p.nominal_tension_N:g} N as "
        "an input."
    )


def _pi9_note(inputs: Inputs) -> str:
    p = inputs.case.prototype.elevator
    product = pi8(p) * pi9(p)
    inverse = 1 / float(PRINTED_PI8)
    return (
        f"Π9p = {p.car_mass_kg:g}/({p.initial_length_m:g} x {p.linear_density_kg_m:g}) = "
        f"{pi9(p):.3f}. The paper's {PRINTED_PI9} is "
        f"{'' if _agrees(inverse, PRINTED_PI9) else 'not '}1/{PRINTED_PI8} = {inverse:g}, "
        f"the inverse of its rounded Π8p: Π8p Π9p = {product:.4f} (= m_e g/T0), and "
        f"1/Π8p = {1 / pi8(p):.3f}."
    )


def _practical_tension_note(inputs: Inputs) -> str:
    drive = _drive(inputs.case)
    speed = drive.car_speed_m_s(drive.motor_working_speed_rpm)
    tension = practical_model(inputs.case, max_velocity_m_s=speed).nominal_tension_N
    return (
        "Eq. (14) with the denominator v_maxp^2 (docs/errata.md). With the "
        f"{drive.pulley_diameter_m * 1e3:g} mm pulley's {speed:.3f} m/s at "
        f"{drive.motor_working_speed_rpm:g} rpm instead of v_maxm = "
        f"{inputs.case.model.elevator.max_velocity_m_s:g} m/s, T0m would be {tension:.1f} N."
    )


def _acceleration_note(inputs: Inputs) -> str:
    case = inputs.case
    practical = practical_model(case)
    return (
        "The paper says Π5; the acceleration follows from Π6 = a ρ l0/T0 (docs/errata.md). "
        f"Π6 with T0m = {practical.nominal_tension_N:.2f} N from Eq. (14) gives "
        f"{practical.max_acceleration_m_s2:.2f} m/s^2; with T0m rounded to the paper's "
        f"{PRINTED_T0M} N first, {_a_from_pi6(case, float(PRINTED_T0M)):.2f} m/s^2. The model "
        f"keeps a_maxm = {case.model.elevator.max_acceleration_m_s2:g} m/s^2 as an input."
    )


def _sheave_tension(inputs: Inputs) -> float:
    p = inputs.case.prototype.elevator
    return p.nominal_tension_N + _weight_N(p)


def _sheave_tension_lead(inputs: Inputs) -> str:
    p = inputs.case.prototype.elevator
    return f"{p.nominal_tension_N:g} N + {_weight_N(p):.2f} N = "


@register
def secs_2_to_4() -> Iterator[Row]:
    """Sec. 2 (prototype), Sec. 3 (pi groups) and Sec. 4 (scaling laws and model design)."""

    def proto(i: Inputs) -> Elevator:
        return i.case.prototype.elevator

    def model(i: Inputs) -> Elevator:
        return i.case.model.elevator

    limit_rpm, working_rpm = PRINTED_SPEEDS

    yield Row(
        "Sec. 2, Table 1",
        "T0p = m_ep g",
        "N",
        PRINTED_T0P,
        lambda i: proto(i).car_mass_kg * proto(i).gravity_m_s2,
        _car_weight_note,
    )
    yield Row("Eq. (9)", "Π7p = EI/(T0 l0²)", "-", "6.4e-9", lambda i: pi7(proto(i)))
    yield Row("Eq. (9)", "Π8p = g l0 ρ/T0", "-", PRINTED_PI8, lambda i: pi8(proto(i)))
    yield Row("Eq. (9)", "Π9p = m_e/(l0 ρ)", "-", PRINTED_PI9, lambda i: pi9(proto(i)), _pi9_note)
    yield Row("Sec. 4", "Π8p Π9p = m_e g/T0", "-", "1", lambda i: pi8(proto(i)) * pi9(proto(i)))
    yield Row(
        "Sec. 4, Eq. (10)",
        "(EI)m of the 12.7 x 0.38 mm steel band, E = 207 GPa",
        "N m^2",
        PRINTED_EI_M,
        lambda i: _band(i.case).bending_stiffness_N_m2,
        _band_note,
    )
    yield Row(
        "Sec. 4, Eq. (11)",
        "fully scaled T0m",
        "N",
        "175",
        lambda i: fully_scaled_model(i.case).nominal_tension_N,
    )
    yield Row(
        "Sec. 4, Eq. (12)",
        "fully scaled l0m",
        "m",
        "103.4",
        lambda i: fully_scaled_model(i.case).initial_length_m,
    )
    yield Row(
        "Sec. 4, Eq. (13)",
        "fully scaled m_em",
        "kg",
        "17.84",
        lambda i: fully_scaled_model(i.case).car_mass_kg,
    )
    yield Row(
        "Sec. 4",
        f"car speed at {limit_rpm} rpm, 65 mm pulley",
        "m/s",
        PRINTED_SPEEDS[limit_rpm],
        lambda i: _drive(i.case).car_speed_m_s(_drive(i.case).motor_speed_limit_rpm),
        _speed_note,
    )
    yield Row(
        "Sec. 4, Table 2",
        f"car speed at {working_rpm} rpm, 65 mm pulley (v_maxm)",
        "m/s",
        PRINTED_SPEEDS[working_rpm],
        lambda i: _drive(i.case).car_speed_m_s(_drive(i.case).motor_working_speed_rpm),
        _working_speed_note,
    )
    yield Row(
        "Sec. 4, Eq. (14)",
        f"practical T0m from v_maxm = {PRINTED_SPEEDS[working_rpm]} m/s",
        "N",
        PRINTED_T0M,
        lambda i: practical_model(i.case).nominal_tension_N,
        _practical_tension_note,
    )
    yield Row("Sec. 4", "Π7m", "-", "1.3e-5", lambda i: pi7(model(i)))
    yield Row(
        "Sec. 4",
        "Π8m, upright model",
        "-",
        "0.007",
        lambda i: abs(pi8(model(i))),
    )
    yield Row("Sec. 4", "Π8m, inverted model (e = -1)", "-", "-0.007", lambda i: pi8(model(i)))
    yield Row(
        "Sec. 4, Table 2",
        "a_maxm from Π6",
        "m/s^2",
        "25.4",
        lambda i: practical_model(i.case).max_acceleration_m_s2,
        _acceleration_note,
    )
    yield Row(
        "Sec. 4, Table 2",
        "l_endm from Π4",
        "m",
        "0.31",
        lambda i: practical_model(i.case).final_length_m,
    )
    yield Row(
        "Sec. 4",
        "prototype tension at the sheave at the start, T0p + ρp l0p g",
        "N",
        "9099",
        _sheave_tension,
        _printed_note(_sheave_tension_lead, _sheave_tension, "9099", "N"),
    )
    yield Row(
        "Sec. 4",
        "prototype tension increase along the cable at the start",
        "%",
        "22.7",
        lambda i: 100 * _weight_N(proto(i)) / proto(i).nominal_tension_N,
    )
    yield Row(
        "Sec. 4",
        "prototype tension increase along the cable at the end",
        "%",
        "2.8",
        lambda i: 100 * _weight_N(proto(i), proto(i).final_length_m) / proto(i).nominal_tension_N,
    )
    yield Row(
        "Sec. 4",
        "model band weight at the start, ρm l0m g",
        "N",
        "0.96",
        lambda i: _weight_N(model(i)),
        _printed_note(lambda i: "ρm l0m g = ", lambda i: _weight_N(model(i)), "0.96", "N"),
    )
    yield Row(
        "Sec. 4",
        "model tension increase due to band weight",
        "%",
        "0.7",
        lambda i: 100 * _weight_N(model(i)) / model(i).nominal_tension_N,
    )
    yield Row(
        "Eq. (63)",
        "y_maxm = (l0m/l0p) y_maxp",
        "mm",
        "1",
        lambda i: (
            1e3
            * model(i).initial_length_m
            / proto(i).initial_length_m
            * i.case.prototype.disturbance.amplitude_m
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


def _table5_note(region: int, column: int, printed: str) -> Callable[[Inputs], str]:
    def note(inputs: Inputs) -> str:
        quintic = _prototype_quintic(inputs.case)
        value = _entry(quintic, region, column)
        if column == 4 and not _agrees(value, printed):
            # C4 ∝ t1^-2 and C5 ∝ t1^-3 (Eq. 48): both at the paper's rounded t1
            t1, rounded_t1 = _entry(quintic, 1, -1), float(TABLE5[1][0])
            c4 = value * (t1 / rounded_t1) ** 2
            c5 = _entry(quintic, region, 5)
            c5_rounded = c5 * (t1 / rounded_t1) ** 3
            printed_c5 = TABLE5[region][6]
            return (
                f"C4 = ±a_max/(4 t1^2) (Eq. 48) = {value:.5f} with t1 = {t1:.4f} s; with t1 "
                f"rounded to the paper's {TABLE5[1][0]} s it is {c4:.5f}, which "
                f"{'gives' if _agrees(c4, printed) else 'does not give either'} the printed "
                f"{printed}. C5 = {c5:.5f} {'gives' if _agrees(c5, printed_c5) else 'misses'} "
                f"its printed {printed_c5} without that rounding (with {TABLE5[1][0]} s it "
                f"would be {c5_rounded:.4f})."
            )
        if column == 0 and abs(value - float(printed)) > 1e-9 * abs(value):
            return f"{_printing(value, printed, ' m')}."
        return ""

    return note


def _table6_note(region: int, column: int, printed: str) -> Callable[[Inputs], str]:
    def note(inputs: Inputs) -> str:
        case = inputs.case
        literal = _entry(model_profile(case, "eq51"), region, column)
        if _agrees(literal, printed):
            return ""
        paper_inputs = _entry(model_profile(case, "table6"), region, column)
        agrees = "agrees" if _agrees(paper_inputs, printed) else "still differs"
        used = table6_similarity(case).model
        p, m = case.prototype.elevator, case.model.elevator
        return (
            f"Eq. (51) with Tables 1-2 gives {literal:.6g}; with the length ratio of the "
            f"travels, {m.travel_m:g}/{p.travel_m:g}, and v_maxm = {used.max_velocity_m_s:.4f} "
            f"m/s (hence T0m = {used.nominal_tension_N:.2f} N by Eq. (14)), as the paper "
            f"evidently computed, it gives {paper_inputs:.6g}, which {agrees}. See the row "
            "'Table 6 inputs'."
        )

    return note


def _table_rows(table: dict, name: str, compute_profile, note_factory) -> Iterator[Row]:
    for region, printed in table.items():
        yield Row(
            name,
            f"t{region} (end of region {region})",
            "s",
            printed[0],
            lambda i, r=region: _entry(compute_profile(i.case), r, -1),
            note_factory(region, -1, printed[0]),
        )
        for n in range(6):
            yield Row(
                name,
                f"C{n} of region {region}",
                _UNITS[n],
                printed[n + 1],
                lambda i, r=region, k=n: _entry(compute_profile(i.case), r, k),
                note_factory(region, n, printed[n + 1]),
            )


def _velocity_ratio_interval(case: Case, column: int, length_ratio: float) -> tuple[float, float]:
    """The velocity ratios v_m/v_p at which Eq. (51), C_nm = C_np L (v_ratio/L)^n, gives the
    paper's printed C_column of Table 6's region 1 (± its printed precision) at the length
    ratio L."""
    text = TABLE6[1][column + 1]
    proto = _entry(_prototype_quintic(case), 1, column)
    tol = printed_tolerance(text)
    ratios = [
        length_ratio * (x / (proto * length_ratio)) ** (1 / column)
        for x in (float(text) - tol, float(text) + tol)
    ]
    return min(ratios), max(ratios)


def _table6_inputs_note(inputs: Inputs) -> str:
    case = inputs.case
    p, m = case.prototype.elevator, case.model.elevator
    L = m.travel_m / p.travel_m
    lo4, hi4 = _velocity_ratio_interval(case, 4, L)
    lo5, hi5 = _velocity_ratio_interval(case, 5, L)
    lo, hi = max(lo4, lo5) * p.max_velocity_m_s, min(hi4, hi5) * p.max_velocity_m_s
    drive = _drive(case)
    per_metre = drive.motor_working_speed_rpm / 60.0 / drive.gear_ratio * math.pi
    d_lo, d_hi = _diameter_interval(drive)
    entries = [(r, k) for r in TABLE6 for k in range(-1, 6)]

    def agree(variant: str) -> int:
        prof = model_profile(case, variant)
        return sum(_agrees(_entry(prof, r, k), TABLE6[r][k + 1]) for r, k in entries)

    head = (
        f"Eq. (51) with Tables 1-2 reproduces {agree('eq51')} of the {len(entries)} printed "
        f"entries of Table 6; {agree('table6')} follow from the inputs the paper evidently "
        f"used. The positions C0 need the length ratio of the travels, {m.travel_m:g}/"
        f"{p.travel_m:g} = {L:.6f}, not l0m/l0p = {m.initial_length_m / p.initial_length_m:.6f}. "
    )
    if lo > hi:
        return head + (
            f"No one v_maxm gives both printed C4 = {TABLE6[1][5]} and C5 = {TABLE6[1][6]} at "
            "that ratio."
        )
    tension = practical_model(
        case, initial_length_m=p.initial_length_m * L, max_velocity_m_s=0.5 * (lo + hi)
    ).nominal_tension_N
    d = (lo / per_metre, hi / per_metre)
    inside = "inside" if d_lo <= d[0] and d[1] <= d_hi else "not inside"
    return head + (
        f"Inverting the printed C4 = {TABLE6[1][5]} and C5 = {TABLE6[1][6]} at that ratio "
        f"gives v_maxm = {lo:.5f}-{hi:.5f} m/s, the car speed at "
        f"{drive.motor_working_speed_rpm:g} rpm for an effective pulley diameter of "
        f"{d[0] * 1e3:.3f}-{d[1] * 1e3:.3f} mm, {inside} the {d_lo * 1e3:.2f}-{d_hi * 1e3:.2f} "
        f"mm that the paper's Sec. 4 speeds imply; Eq. (14) then gives T0m = {tension:.2f} N, "
        f"which the paper prints as {PRINTED_T0M} N. The profile 'table6' uses "
        f"{TABLE6_EFFECTIVE_PULLEY_DIAMETER_M * 1e3:.3f} mm."
    )


def _peak_jerk_note(inputs: Inputs) -> str:
    jerk = _prototype_quintic(inputs.case).peak_jerk_m_s3
    limit = float(PRINTED_JERK_LIMIT)
    margin = 1 - jerk / limit
    return (
        "The paper prints the limit, not the value: 'the maximum jerk falls under the "
        f"range specified'. The peak jerk 1.5 a_max/(β t3) = {jerk:.4f} m/s^3 (Eqs. 39, 48) "
        f"is {100 * abs(margin):.0f} % {'under' if margin >= 0 else 'over'} the paper's "
        f"{PRINTED_JERK_LIMIT} m/s^3 of Sec. 1."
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
        PRINTED_SPEEDS["1050"],
        lambda i: table6_similarity(i.case).model.max_velocity_m_s,
        _table6_inputs_note,
    )
    yield Row(
        "Sec. 5.1",
        "time of maximum acceleration (start of region 2)",
        "s",
        TABLE5[1][0],
        lambda i: _entry(_prototype_quintic(i.case), 1, -1),
    )
    yield Row(
        "Sec. 5.1",
        "time of maximum deceleration (end of region 6)",
        "s",
        TABLE5[6][0],
        lambda i: _entry(_prototype_quintic(i.case), 6, -1),
    )
    yield Row(
        "Sec. 1, Sec. 6",
        f"prototype peak jerk (the industry limit is {PRINTED_JERK_LIMIT})",
        "m/s^3",
        PRINTED_JERK_LIMIT,
        lambda i: _prototype_quintic(i.case).peak_jerk_m_s3,
        _peak_jerk_note,
    )


# -- Sec. 5: tensions ---------------------------------------------------------------------


# The tension study and the frequency tables take milliseconds: cached per case for the
# many rows that read one figure each. The Fig. 6 comparison comes through Inputs instead.
@functools.lru_cache(maxsize=8)
def _tension_figures(case: Case, target: str, car_friction_N: float | None = None) -> dict:
    system = case.target(target)
    if target == "model":
        _band_loop(case)
    if car_friction_N is not None:
        loop = dataclasses.replace(system.band_loop, car_friction_N=car_friction_N)
        system = dataclasses.replace(system, band_loop=loop)
    profile = named_profile(case, "quintic", target)
    return tension_study(system, profile).figures


def _pick(figures: dict, key: str, index: int | None) -> float:
    value = figures[key]
    return value if index is None else value[index]


def _model_figure(key: str, index: int | None = None) -> Callable[[Inputs], float]:
    return lambda i: _pick(_tension_figures(i.case, "model"), key, index)


PRINTED_T7, PRINTED_T8 = "179", "123"  # Sec. 5.2, N
# Sec. 5.2's printed figures of the band loop under the quintic: (figure, index) -> printed.
SEC52_FIGURES = {
    ("total_elongation_mm", None): "0.95",
    ("top_of_car_constant_velocity_start_N", None): "144",
    ("top_of_car_constant_velocity_end_N", None): "141.4",
    ("region2_change_percent", 0): "12.4",
    ("region2_change_percent", 1): "13.1",
    ("region6_change_percent", 1): "-20.4",
    ("region6_change_percent", 0): "-21.1",
    ("region4_top_of_car_N", 0): "143.6",
    ("region4_top_of_car_N", 1): "141.7",
    ("peak_ratio_T7_N", None): PRINTED_T7,
    ("peak_ratio_T8_N", None): PRINTED_T8,
    ("required_friction_coefficient", None): "0.16",
}


def _fe_explanation(case: Case) -> str:
    """What the car friction F_e = F_g gives for all of Sec. 5.2's printed figures."""
    loop = _band_loop(case)
    alt = _tension_figures(case, "model", loop.guide_friction_N)
    found = []
    for (key, index), printed in SEC52_FIGURES.items():
        value = _pick(alt, key, index)
        found.append((_how_printed(value, printed), f"{value:.{_decimals(printed) + 2}f}", printed))
    given = sum(how is not None for how, _, _ in found)
    text = f"That one change gives {given} of the {len(found)} printed figures of Sec. 5.2"
    truncated = [f"{v} to {t}" for how, v, t in found if how == "truncated"]
    rounded_up = [f"{v} up to {t}" for how, v, t in found if how == "rounded up"]
    if truncated or rounded_up:
        ways = ([f"truncates {', '.join(truncated)}"] if truncated else []) + (
            [f"rounds {', '.join(rounded_up)}"] if rounded_up else []
        )
        text += f", given that the paper {' and '.join(ways)}"
    if given == len(found):
        text += f"; so its calculation most likely used F_e = {loop.guide_friction_N:g} N"
    return text + ". The project keeps Table 3's inputs."


def _fe_note(key: str, index: int | None = None, what: str = "") -> Callable[[Inputs], str]:
    """The note of a Sec. 5.2 row: empty where the row agrees, else the value that the car
    friction F_e = F_g gives."""
    printed = SEC52_FIGURES[key, index]

    def note(inputs: Inputs) -> str:
        case = inputs.case
        loop = _band_loop(case)
        ours = _pick(_tension_figures(case, "model"), key, index)
        if _agrees(ours, printed) and not what:
            return ""
        alt = _pick(_tension_figures(case, "model", loop.guide_friction_N), key, index)
        return (
            f"{what} With the car friction F_e = {loop.guide_friction_N:g} N (= F_g) instead of "
            f"the input's {loop.car_friction_N:g} N (Table 3), the same computation gives "
            f"{alt:.4g}. " + _fe_explanation(case)
        ).strip()

    return note


def _delta_lt_note(inputs: Inputs) -> str:
    case = inputs.case
    loop = BandLoopTensions(case.model)
    uniform = (
        case.model.elevator.nominal_tension_N
        * loop.total_length_m
        / _band_loop(case).axial_stiffness_N
    )
    printed = SEC52_FIGURES["total_elongation_mm", None]
    return _fe_note("total_elongation_mm")(inputs) + (
        " (The stretch of the loop at a uniform T0m, T0m l_t/(EA)m = "
        f"{_printing(uniform * 1e3, printed, ' mm')}.)"
    )


def _eq21_note(inputs: Inputs) -> str:
    case = inputs.case
    _band_loop(case)
    loop = BandLoopTensions(case.model)
    length = case.model.elevator.final_length_m
    walk = float(loop.top_of_car_constant_velocity(length))
    printed_form = float(loop.eq21_top_of_car(length))
    what = (
        "Eq. (21), derived anew from Eq. (20) and the constant Δl_t, matches the printed form "
        "(whose bracket before (m_em + ρ l7) is unbalanced) to a relative "
        f"{abs(printed_form - walk) / abs(walk):.1e} at l = {length:g} m."
    )
    return _fe_note("top_of_car_constant_velocity_end_N", what=what)(inputs)


def _mu_note(inputs: Inputs) -> str:
    phi = _band_loop(inputs.case).motor_wrap_angle_rad
    printed = math.log(float(PRINTED_T7) / float(PRINTED_T8)) / phi
    return _fe_note("required_friction_coefficient", what="μ = ln(T7/T8)/φ (Eq. 35).")(inputs) + (
        f" The paper's own T7 = {PRINTED_T7} N and T8 = {PRINTED_T8} N give μ = {printed:.4f} "
        f"at φ = {phi:g} rad."
    )


def _t1a_lead(inputs: Inputs) -> str:
    case = inputs.case
    l0 = case.prototype.elevator.initial_length_m
    travelled = _entry(_prototype_quintic(case), 2, 0)  # the position at t1
    return f"T0a + ρp l (g + a) with l = {l0:g} − {travelled:.4g} m at t1: "


def _pulley_inertia_lead(inputs: Inputs) -> str:
    loop = _band_loop(inputs.case)
    return (
        "The project uses the computed ½ π r² w ρ for r = "
        f"{loop.pulley_radius_m:g} m, w = {loop.pulley_width_m:g} m, "
        f"{loop.pulley_density_kg_m3:g} kg/m^3: "
    )


@register
def sec_5() -> Iterator[Row]:
    """Sec. 5: the prototype cable (5.1) and the model's band loop (5.2), under the quintic."""

    def proto(key: str) -> Callable[[Inputs], float]:
        return lambda i: _tension_figures(i.case, "prototype")[key]

    def pulley_inertia(i: Inputs) -> float:
        return _band_loop(i.case).pulley_linear_inertia_kg

    yield Row(
        "Sec. 5.1",
        f"T0a at maximum acceleration, t = {TABLE5[1][0]} s",
        "N",
        "7981",
        proto("max_acceleration_T0a_N"),
    )
    yield Row(
        "Sec. 5.1",
        f"T1a at maximum acceleration, t = {TABLE5[1][0]} s",
        "N",
        "9793",
        proto("max_acceleration_T1a_N"),
        _printed_note(_t1a_lead, proto("max_acceleration_T1a_N"), "9793", "N"),
    )
    yield Row(
        "Sec. 5.1",
        f"T0a at maximum deceleration, t = {TABLE5[6][0]} s",
        "N",
        "6847",
        proto("max_deceleration_T0a_N"),
    )
    yield Row(
        "Sec. 5.1",
        f"T1a at maximum deceleration, t = {TABLE5[6][0]} s",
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
        pulley_inertia,
        _printed_note(_pulley_inertia_lead, pulley_inertia, "0.085", "kg"),
    )
    figures = SEC52_FIGURES
    yield Row(
        "Sec. 5.2",
        "total elongation Δl_t of the loop",
        "mm",
        figures["total_elongation_mm", None],
        _model_figure("total_elongation_mm"),
        _delta_lt_note,
    )
    yield Row(
        "Sec. 5.2",
        "T0v at the start (strain-gauge condition)",
        "N",
        figures["top_of_car_constant_velocity_start_N", None],
        _model_figure("top_of_car_constant_velocity_start_N"),
    )
    yield Row(
        "Sec. 5.2",
        "T0v at the end position, l = 0.31 m",
        "N",
        figures["top_of_car_constant_velocity_end_N", None],
        _model_figure("top_of_car_constant_velocity_end_N"),
        _eq21_note,
    )
    for key, name, index in (
        ("region2_change_percent", "smallest tension increase in region 2", 0),
        ("region2_change_percent", "largest tension increase in region 2", 1),
        ("region6_change_percent", "smallest tension decrease in region 6", 1),
        ("region6_change_percent", "largest tension decrease in region 6", 0),
        ("region4_top_of_car_N", "T0a at the start of region 4", 0),
        ("region4_top_of_car_N", "T0a at the end of region 4", 1),
    ):
        printed = figures[key, index]
        yield Row(
            "Sec. 5.2, Fig. 3b",
            name,
            "%" if "percent" in key else "N",
            printed,
            _model_figure(key, index),
            _fe_note(key, index),
        )
    yield Row(
        "Sec. 5.2",
        "T7 at the start of region 2 (peak T7/T8)",
        "N",
        PRINTED_T7,
        _model_figure("peak_ratio_T7_N"),
        _fe_note("peak_ratio_T7_N"),
    )
    yield Row(
        "Sec. 5.2",
        "T8 at the start of region 2 (peak T7/T8)",
        "N",
        PRINTED_T8,
        _model_figure("peak_ratio_T8_N"),
        _fe_note("peak_ratio_T8_N"),
    )
    yield Row(
        "Sec. 5.2, Eq. (35)",
        "least friction coefficient against band slip",
        "-",
        figures["required_friction_coefficient", None],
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
    system: System, length_m: float | None = None, tension_N: float | None = None
) -> dict:
    return frequency_table(system, modes=5, length_m=length_m, tension_N=tension_N)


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
        _agrees(table[_COLUMNS[col]][k], text)
        for col, texts in printed.items()
        for k, text in enumerate(texts)
    )


def _printed_differences(printed: dict) -> str:
    """How the paper's difference column follows from its own frequency columns."""
    found: dict[str | None, int] = {}
    for beam, string, diff in zip(printed["beam"], printed["string"], printed["diff"], strict=True):
        how = _how_printed(100 * (1 - float(string) / float(beam)), diff)
        found[how] = found.get(how, 0) + 1
    parts = [f"{n} {how}" for how, n in found.items() if how is not None]
    missing = found.get(None, 0)
    return (
        "The paper's differences are (beam − string)/beam of its own printed frequencies, "
        f"{', '.join(parts) or 'none rounded'}"
        + (f", {missing} neither rounded nor truncated" if missing else "")
        + "."
    )


def _same_string_column(case: Case, tension_N: float) -> str:
    """Table 7's alternative reading: the string column at T0p with another ρ."""
    system = case.prototype
    e = system.elevator
    rho = e.linear_density_kg_m * e.nominal_tension_N / tension_N
    other = dataclasses.replace(system, elevator=dataclasses.replace(e, linear_density_kg_m=rho))
    diffs = _frequencies(other)["percent_difference"]
    printed = TABLE7["diff"][0]
    shown = {f"{d:.{_decimals(printed)}f}" for d in diffs}
    return (
        f"ρ = {rho:.3g} kg/m with T = {e.nominal_tension_N:g} N gives the same string column but "
        f"beam differences of {min(diffs):.2f}-{max(diffs):.2f} %, printed "
        f"{' or '.join(sorted(shown))}"
    )


def _frequency_note(target: str, column: str, mode: int) -> Callable[[Inputs], str]:
    printed = TABLE7 if target == "prototype" else TABLE8

    def note(inputs: Inputs) -> str:
        case = inputs.case
        system = case.target(target)
        ours = _frequencies(system)
        text = printed[column][mode - 1]
        if _agrees(ours[_COLUMNS[column]][mode - 1], text):
            return ""
        l, T = _fitted_inputs(case, target)
        fitted = _frequencies(system, l, T)
        value = fitted[_COLUMNS[column]][mode - 1]
        e = system.elevator
        beam_dev = max(
            abs(fitted["fixed_beam_Hz"][k] / float(printed["beam"][k]) - 1) for k in range(5)
        )
        if target == "prototype":
            inputs_text = (
                f"T = {T:.0f} N at l = {l:g} m (T/ρ = {T / e.linear_density_kg_m:.0f} m^2/s^2 "
                f"instead of {e.nominal_tension_N / e.linear_density_kg_m:.0f}; "
                f"{_same_string_column(case, T)})"
            )
            tail = _printed_differences(TABLE7)
        else:
            multiple = all(
                float(s) == k * float(printed["string"][0])
                for k, s in enumerate(printed["string"], 1)
            )
            inputs_text = (
                f"l = {l:.4f} m instead of l_end = {e.final_length_m:g} m, with T = {T:g} N,"
            )
            tail = _printed_differences(TABLE8) + (
                f" The paper's string column is i x {printed['string'][0]} Hz exactly, "
                "multiplied after rounding."
                if multiple
                else ""
            )
        return (
            f"Table {'7' if target == 'prototype' else '8'} does not follow from Table "
            f"{'1' if target == 'prototype' else '2'} at l_end ({_agreeing(ours, printed)} of 15 "
            f"entries agree). Its string column fixes √(T/ρ)/l: {inputs_text} gives {value:.5g} "
            f"here, the string column exactly, the beam column within {beam_dev:.2%}, and "
            f"{_agreeing(fitted, printed)} of the 15 entries to the printed digits. {tail}"
        )

    return note


def _epsilon_note(inputs: Inputs) -> str:
    coarse = inputs.comparison(PAPER_MODES).energy_error_percent
    finer = inputs.comparison(FINER_MODES).energy_error_percent
    printed = float(PRINTED_EPSILON)
    trend = "falls" if finer < coarse else "does not fall"
    closer = abs(finer - printed) < abs(coarse - printed)
    verdict = (
        f"so the paper's {PRINTED_EPSILON} % is nearer our value at n = {FINER_MODES} and "
        f"n = {PAPER_MODES} is not yet converged for ε"
        if closer
        else f"and the paper's {PRINTED_EPSILON} % is not nearer our value at n = {FINER_MODES}"
    )
    return (
        f"ε at the paper's n = {PAPER_MODES} with our simulation is {coarse:.2f} %; it {trend} "
        f"with n ({finer:.2f} % at n = {FINER_MODES}; the convergence table of 'hoistcable "
        f"convergence' goes to n = {max(CONVERGENCE_MODES)}), {verdict}. Inputs: prototype "
        "quintic (Table 5), model under the Table 6 profile, responses converted with the "
        "scales of the case's prototype and model (Table 2)."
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
                    lambda i, t=target, col=column, k=mode - 1: _frequencies(i.case.target(t))[
                        _COLUMNS[col]
                    ][k],
                    _frequency_note(target, column, mode),
                )
    yield Row(
        "Sec. 7, Eq. (64)",
        f"energy error ε of the model's prediction, n = {PAPER_MODES}",
        "%",
        PRINTED_EPSILON,
        lambda i: i.comparison(PAPER_MODES).energy_error_percent,
        _epsilon_note,
    )

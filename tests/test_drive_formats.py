"""Drive-format servo tables read back by readers written here from the formats' rules (Galil
PVT commands and DMC syntax, CiA 402 objects, XYVA points, TwinCAT MC_MotionFunctionPoint
rows), not from the writers' code, from the bytes written (ASCII, CR LF lines), and compared
with the profile."""

import dataclasses
import json
import math
import re

import numpy as np
import pytest

from hoistcable.analysis.cli.commands import main
from hoistcable.planning.drive_formats import (
    CSP_CYCLES_S,
    DRIVE_FORMATS,
    DriveFormatError,
    DriveOptions,
    InterpolationBoundError,
    TorqueFeedForward,
    drive_table,
    write_drive_table,
    write_drive_tables,
)
from hoistcable.planning.profile import PiecewiseProfile
from hoistcable.planning.quintic import plan_quintic
from hoistcable.planning.ruckig_trajectory import plan_ruckig
from hoistcable.planning.scaled import model_profile
from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.parameters import Drive


def cpm(drive):
    # counts per metre of car travel: one pulley turn moves the car π d, gives gear x counts
    return drive.gear_ratio * drive.counts_per_revolution / (math.pi * drive.pulley_diameter_m)


# -- readers -------------------------------------------------------------------------------------
def controller_lines(raw):
    """The lines of a file as a controller's reader takes them: ASCII, every line ended by
    CR LF, no CR or LF inside a line."""
    assert raw.isascii(), "a controller file is ASCII"
    text = raw.decode("ascii")
    assert text.endswith("\r\n"), "the last line ends in CR LF too"
    lines = text.split("\r\n")[:-1]
    assert not any("\r" in line or "\n" in line for line in lines), "a bare CR or LF"
    return lines


def solve_segment(h, p0, p1, v0=None, v1=None, a0=None, a1=None):
    """Coefficients (ascending in local time) of the lowest-degree polynomial matching the
    given end values, by a linear solve of its conditions."""
    rows, rhs = [], []
    conditions = [(0, 0, p0), (0, h, p1), (1, 0, v0), (1, h, v1), (2, 0, a0), (2, h, a1)]
    conditions = [c for c in conditions if c[2] is not None]
    n = len(conditions)
    for order, tau, value in conditions:
        row = [
            math.factorial(k) / math.factorial(k - order) * tau ** (k - order) if k >= order else 0
            for k in range(n)
        ]
        rows.append(row)
        rhs.append(value)
    return np.linalg.solve(np.array(rows, dtype=float), np.array(rhs, dtype=float))


def piecewise_eval(starts, coefficients, t):
    """Position of a piecewise polynomial at sorted times t inside [starts[0], end]."""
    idx = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(starts) - 1)
    out = np.empty_like(t)
    for i in np.unique(idx):
        mask = idx == i
        out[mask] = np.polynomial.polynomial.polyval(t[mask] - starts[i], coefficients[i])
    return out


def reader_error(starts, ends, coefficients, profile, scale, points=17):
    """Largest |reader's polynomial - profile x scale| at ``points`` points a segment."""
    worst = 0.0
    for t0, t1, c in zip(starts, ends, coefficients, strict=True):
        t = np.linspace(t0, t1, points)
        worst = max(
            worst,
            float(
                np.max(
                    np.abs(
                        np.polynomial.polynomial.polyval(t - t0, c) - profile.position(t) * scale
                    )
                )
            ),
        )
    return worst


def read_galil(raw):
    """PV entries as (p, v, t), the count of entries sent before BT, the comment lines, as
    the controller reads the commands: a carriage return or a semicolon ends an instruction
    (DMC command basics), an apostrophe begins a comment (NO) that runs to that end."""
    lines = controller_lines(raw)
    comments = [line for line in lines if line.startswith("'")]
    entries, before_bt, begun = [], None, False
    for line in lines:
        for instruction in line.split(";"):
            if instruction.startswith("'") or not instruction.strip():
                continue
            if instruction == "BTA":
                before_bt, begun = len(entries), True
                continue
            m = re.fullmatch(r"PVA=(-?\d+),(-?\d+),(\d+)", instruction)
            assert m, f"not a Galil PV command: {instruction!r}"
            entries.append(tuple(int(x) for x in m.groups()))
    assert begun
    return entries, before_bt, comments


def read_commented_csv(raw):
    lines = controller_lines(raw)
    header = [line[2:] for line in lines if line.startswith("# ")]
    body = [line for line in lines if not line.startswith("#")]
    names = body[0].split(",")
    rows = [line.split(",") for line in body[1:]]
    assert all(len(r) == len(names) for r in rows)
    return header, {n: [r[k] for r in rows] for k, n in enumerate(names)}


# -- Galil PVT ---------------------------------------------------------------------------
@pytest.mark.parametrize("suffix", [".dmc", ".pvt.csv"])
def test_galil_read_back(case, tmp_path, suffix):
    drive = case.model.drive
    profile = model_profile(case)
    table = drive_table("galil", profile, drive, cycle_s=4 / 1024)
    raw = write_drive_table(table, tmp_path / f"model{suffix}").read_bytes()
    if suffix == ".dmc":
        entries, before_bt, comments = read_galil(raw)
        assert before_bt <= 255  # the PVT buffer of one axis holds 255 segments
        # no comment holds a command separator, and each is one short line
        assert comments and all(";" not in c and len(c) <= 78 for c in comments)
    else:
        lines = controller_lines(raw)
        assert lines[0] == "p,v,t"
        entries = [tuple(int(x) for x in line.split(",")) for line in lines[1:]]
    assert entries[-1] == (0, 0, 0)  # the end of PVT motion
    segments = entries[:-1]
    t_samples = np.array([s[2] for s in segments])
    assert np.all(t_samples == 4)  # segment times exact: whole samples of 1/1024 s
    t = np.concatenate(([0.0], np.cumsum(t_samples) / 1024)) + profile.start_time_s
    assert t[-1] >= profile.end_time_s > t[-2]
    position = np.concatenate(([0], np.cumsum([s[0] for s in segments])))
    exact = profile.position(t) * cpm(drive)
    assert np.max(np.abs(position - exact)) <= 0.5 + 1e-6  # rounded to the nearest count
    velocity = [0] + [s[1] for s in segments]
    # the controller's cubic through each segment's end positions and velocities
    coefficients = [
        solve_segment(t[k + 1] - t[k], position[k], position[k + 1], velocity[k], velocity[k + 1])
        for k in range(len(segments))
    ]
    err = reader_error(t[:-1], t[1:], coefficients, profile, cpm(drive))
    assert err == pytest.approx(table.error.position_counts, rel=1e-6)  # same 17 points
    assert err <= 1.0


def test_galil_comments_hold_no_command(case, tmp_path):
    # a ';' ends a Galil instruction, so one in a comment would start a command there:
    # none is anywhere in the file, and every line that is no comment is a PV or BT command
    table = drive_table("galil", model_profile(case), case.model.drive, cycle_s=4 / 1024)
    raw = write_drive_table(table, tmp_path / "model.dmc").read_bytes()
    assert b";" not in raw  # nowhere, so no comment can be cut short
    lines = controller_lines(raw)
    commands = [line for line in lines if not line.startswith("'")]
    assert all(re.fullmatch(r"PVA=-?\d+,-?\d+,\d+|BTA", c) for c in commands)
    assert commands.count("BTA") == 1 and commands.count("PVA=0,0,0") == 1


def test_galil_splits_into_blocks_of_255(case, tmp_path):
    profile = plan_quintic(150, 5, 0.75, 1 / 6)  # the prototype's 38 s trip
    table = drive_table("galil", profile, case.prototype.drive, cycle_s=8 / 1024)
    raw = write_drive_table(table, tmp_path / "prototype.dmc").read_bytes()
    entries, before_bt, _ = read_galil(raw)
    assert len(entries) == math.ceil(38 * 128) + 1  # 8 samples = 1/128 s, end line
    assert before_bt == 255
    assert table.info["blocks"] == math.ceil(len(entries) / 255)
    blocks, size = [], None
    for line in controller_lines(raw):
        if line.startswith("' block "):
            blocks.append(size) if size is not None else None
            size = 0
        elif line.startswith("PVA="):
            size += 1
    blocks.append(size)
    assert max(blocks) <= 255 and sum(blocks) == len(entries)


def test_galil_segment_time_range(case):
    with pytest.raises(ParameterError, match="2 to 2048 samples"):
        drive_table("galil", model_profile(case), case.model.drive, cycle_s=1e-3)


# -- CiA 402 CSP ---------------------------------------------------------------------------
def normalised_0x60C2(cycle):
    """(value, index) of 0x60C2 by its rule: cycle = value x 10^index with value a whole
    UNSIGNED8 1..255 and index an INTEGER8 -128..63 of the smallest magnitude."""
    for magnitude in range(129):
        for index in (-magnitude, magnitude):
            value = cycle / 10.0**index
            if -128 <= index <= 63 and 1 <= round(value) <= 255:
                if math.isclose(value, round(value), rel_tol=1e-9):
                    return round(value), index
    raise AssertionError(cycle)


@pytest.mark.parametrize("cycle", CSP_CYCLES_S)
def test_csp_interpolation_time_period(case, cycle, tmp_path):
    table = drive_table(
        "csp", model_profile(case), case.model.drive, cycle_s=cycle, bound_counts=1e9
    )
    raw = write_drive_table(table, tmp_path / "csp.csv").read_bytes()
    header, _cols = read_commented_csv(raw)
    joined = "\n".join(header)
    assert "0x6060 = 8" in joined  # cyclic synchronous position
    m = re.search(r"0x60C2:01 = (\d+), 0x60C2:02 = (-?\d+)", joined)
    value, index = int(m.group(1)), int(m.group(2))
    assert 1 <= value <= 255 and -128 <= index <= 63  # UNSIGNED8 and CiA 402's INTEGER8 range
    assert value * 10.0**index == pytest.approx(cycle, rel=1e-12)  # read back: the cycle
    assert (value, index) == normalised_0x60C2(cycle)


@pytest.mark.parametrize(
    ("cycle", "expected"),
    # by hand: 1 ms and 2 ms are 1 and 2 x 10^-3, 0.5 ms is 5 x 10^-4, 125 us is 125 x 10^-6
    [(1e-3, (1, -3)), (2e-3, (2, -3)), (500e-6, (5, -4)), (125e-6, (125, -6))],
)
def test_csp_interpolation_time_period_usual_form(case, cycle, expected, tmp_path):
    table = drive_table(
        "csp", model_profile(case), case.model.drive, cycle_s=cycle, bound_counts=1e9
    )
    header, _ = read_commented_csv(write_drive_table(table, tmp_path / "c.csv").read_bytes())
    m = re.search(r"0x60C2:01 = (\d+), 0x60C2:02 = (-?\d+)", "\n".join(header))
    assert (int(m.group(1)), int(m.group(2))) == expected


def test_csp_read_back_and_torque_offset(case, tmp_path):
    drive, profile = case.model.drive, model_profile(case)
    torque = TorqueFeedForward(inertia_kg_m2=2e-4, rated_torque_N_m=1.3)
    options = DriveOptions(interpolation="cubic", torque=torque)
    table = drive_table("csp", profile, drive, cycle_s=1e-3, options=options)
    _header, cols = read_commented_csv(write_drive_table(table, tmp_path / "c.csv").read_bytes())
    k = np.array(cols["cycle"], dtype=int)
    t = np.array(cols["time_s"], dtype=float)
    assert np.array_equal(k, np.arange(k.size)) and np.all(t == k * 1e-3 + profile.start_time_s)
    target = np.array(cols["target_position_0x607A_counts"], dtype=int)
    assert np.all(np.abs(target) < 2**31)
    assert np.max(np.abs(target - profile.position(t) * cpm(drive))) <= 0.5 + 1e-6
    velocity = np.array(cols["velocity_offset_0x60B1_counts_s"], dtype=int)
    assert np.max(np.abs(velocity - profile.velocity(t) * cpm(drive))) <= 0.5 + 1e-6
    # 0x60B2 = J x motor angular acceleration / rated torque, per mille, INT16
    alpha = profile.acceleration(t) * 2 / drive.pulley_diameter_m
    expected = np.rint(1000 * 2e-4 * alpha / 1.3)
    assert np.array_equal(np.array(cols["torque_offset_0x60B2_permille"], dtype=int), expected)
    # the cubic through the positions and velocity offsets
    coefficients = [
        solve_segment(1e-3, target[i], target[i + 1], velocity[i], velocity[i + 1])
        for i in range(k.size - 1)
    ]
    err = reader_error(t[:-1], t[1:], coefficients, profile, cpm(drive))
    assert err == pytest.approx(table.error.position_counts, rel=1e-6)


def test_csp_without_inertia_says_so(case, tmp_path):
    table = drive_table("csp", model_profile(case), case.model.drive, cycle_s=125e-6)
    raw = write_drive_table(table, tmp_path / "c.csv").read_bytes()
    header, cols = read_commented_csv(raw)
    assert any("0x60B2 omitted" in h for h in header)
    assert not any("0x60B2" in name for name in cols)


def test_csp_checks_int32(case):
    fine = Drive(
        pulley_diameter_m=0.8,
        motor_speed_limit_rpm=130,
        motor_working_speed_rpm=120,
        counts_per_revolution=2**30,
    )
    # 150 m on a 0.8 m sheave is 59.7 turns: 6.4e10 counts at 2^30 a turn, beyond INT32
    with pytest.raises(DriveFormatError, match=r"INT32 \(-2147483648 to 2147483647\)"):
        drive_table("csp", plan_quintic(150, 5, 0.75, 1 / 6), fine, cycle_s=1e-3)


def test_csp_cycle_must_be_a_power_of_two_of_125_us(case):
    with pytest.raises(ParameterError, match="2\\^k x 125 µs"):
        drive_table("csp", model_profile(case), case.model.drive, cycle_s=3e-3)


# -- cam tables --------------------------------------------------------------------------
def test_cam_points_read_back(case, tmp_path):
    drive, profile = case.model.drive, model_profile(case)
    table = drive_table("cam-points", profile, drive, cycle_s=5e-3)
    _, cols = read_commented_csv(write_drive_table(table, tmp_path / "xyva.csv").read_bytes())
    t = np.array(cols["master_time_s"], dtype=float)
    p, v, a = (
        np.array(cols[n], dtype=float)
        for n in (
            "slave_position_counts",
            "slave_velocity_counts_s",
            "slave_acceleration_counts_s2",
        )
    )
    assert t[0] == profile.start_time_s and t[-1] == pytest.approx(profile.end_time_s, abs=1e-15)
    scale = cpm(drive)
    np.testing.assert_allclose(p, profile.position(t) * scale, rtol=0, atol=1e-6)
    # XYVA: the fifth-degree polynomial through neighbouring points' p, v, a
    coefficients = [
        solve_segment(t[i + 1] - t[i], p[i], p[i + 1], v[i], v[i + 1], a[i], a[i + 1])
        for i in range(t.size - 1)
    ]
    err = reader_error(t[:-1], t[1:], coefficients, profile, scale)
    assert err == pytest.approx(table.error.position_counts, rel=1e-6)
    assert err <= 1.0


# TwinCAT Tc2_MC2_Camming: MC_MotionFunctionPoint's fields in order, MC_MotionFunctionType
# POLYNOM1 / POLYNOM5 (rest to rest) / POLYNOM5_MM, MC_MotionPointType REST / VELOCITY /
# TURN / MOTION
STRUCT = [
    "PointIndex",
    "FunctionType",
    "PointType",
    "RelIndexNextPoint",
    "MasterPos",
    "SlavePos",
    "SlaveVelo",
    "SlaveAcc",
    "SlaveJerk",
]
POLYNOM1, POLYNOM5, POLYNOM5_MM = 1, 5, 15
REST, VELOCITY, TURN, MOTION = 1, 2, 4, 8


def read_motion_function(raw):
    """The motion function's points, checked against the rules of the struct, and the
    polynomial the NC runs from each point to the next: POLYNOM1 the line through the two
    positions, POLYNOM5 the quintic from rest to rest, POLYNOM5_MM the quintic through both
    points' p, v, a. Returns the point times, those polynomials and the columns."""
    _, cols = read_commented_csv(raw)
    assert list(cols) == STRUCT
    index = [int(x) for x in cols["PointIndex"]]
    assert index == list(range(1, len(index) + 1))  # strictly rising, no gaps, from 1
    assert all(int(x) == 1 for x in cols["RelIndexNextPoint"])
    t, p, v, a = (np.array(cols[n], dtype=float) for n in STRUCT[4:8])
    assert np.all(np.diff(t) > 0)
    kinds = [int(x) for x in cols["PointType"]]
    for vk, ak, kind in zip(v, a, kinds, strict=True):
        expected = (REST if ak == 0 else TURN) if vk == 0 else (VELOCITY if ak == 0 else MOTION)
        assert kind == expected
    functions = [int(x) for x in cols["FunctionType"]]
    coefficients = []
    for i in range(t.size - 1):
        h = t[i + 1] - t[i]
        if functions[i] == POLYNOM1:
            coefficients.append(solve_segment(h, p[i], p[i + 1]))
        elif functions[i] == POLYNOM5:
            assert kinds[i] == kinds[i + 1] == REST
            coefficients.append(solve_segment(h, p[i], p[i + 1], 0, 0, 0, 0))
        else:
            assert functions[i] == POLYNOM5_MM
            args = (p[i], p[i + 1], v[i], v[i + 1], a[i], a[i + 1])
            coefficients.append(solve_segment(h, *args))
    return t, coefficients, cols


def rebuilt_error_counts(t, coefficients, profile, drive, samples=100_001):
    grid = np.linspace(t[0], t[-1], samples)
    return float(
        np.max(
            np.abs(piecewise_eval(t[:-1], coefficients, grid) - profile.position(grid) * cpm(drive))
        )
    )


def test_poly5_rebuilds_the_quintic(case, tmp_path):
    drive, profile = case.model.drive, model_profile(case)
    table = drive_table("cam-poly5", profile, drive)
    raw = write_drive_table(table, tmp_path / "poly5.csv").read_bytes()
    t, coefficients, cols = read_motion_function(raw)
    np.testing.assert_array_equal(t, profile.breakpoints_s)  # a point at each region boundary
    # Sec. 6: region 4 runs at constant velocity, the six others accelerate; at rest at both
    # ends
    assert [int(x) for x in cols["FunctionType"][:-1]] == [15, 15, 15, 1, 15, 15, 15]
    assert int(cols["PointType"][0]) == int(cols["PointType"][-1]) == REST
    # the segments are the quintic's own polynomials, so within 1 count, and in fact only
    # rounding of ~1e7 counts remains (1e-16 of it, ~1e-9 counts): 1e-6 counts is required
    err = rebuilt_error_counts(t, coefficients, profile, drive)
    assert err <= 1e-6 and table.error.position_counts <= 1e-6


def test_poly5_rebuilds_ruckig_a_quartic_and_an_infinite_jerk_quintic(case, tmp_path):
    drive = case.model.drive
    ruckig = plan_ruckig(2.2, 3.5, 20.0, 1000.0)
    quartic = PiecewiseProfile(
        np.array([0.0, 0.5, 1.0]), np.array([[0, 0, 0, 0, 1.0], [0.0625, 0.5, 1.5, 2.0, -1.0]])
    )
    # beta = 0: the acceleration jumps at the ends and where cruising begins and ends, each
    # time beside a POLYNOM1 segment or outside the table, so one acceleration a point holds
    infinite_jerk = plan_quintic(2.2, 3.5, 20.0, 0.0)
    for k, profile in enumerate((ruckig, quartic, infinite_jerk)):
        table = drive_table("cam-poly5", profile, drive)
        raw = write_drive_table(table, tmp_path / f"{k}.csv").read_bytes()
        t, coefficients, _ = read_motion_function(raw)
        # exact up to rounding, as above: at most 1e-9 of the ~1e7 counts travelled
        assert rebuilt_error_counts(t, coefficients, profile, drive) <= 1e-9 * max(
            1.0, profile.travel_m * cpm(drive)
        )


def test_poly5_refuses_an_acceleration_jump_between_curves(case):
    # beta = 0 without cruise: +a_max then -a_max, two parabolas meeting at one point
    drive = case.prototype.drive
    profile = plan_quintic(2, 5, 0.75, 0.0)
    with pytest.raises(DriveFormatError, match="acceleration jumps by") as info:
        drive_table("cam-poly5", profile, drive)
    jump = float(re.search(r"jumps by ([0-9.e+]+)", str(info.value)).group(1))
    assert jump == pytest.approx(2 * 0.75 * cpm(drive), rel=1e-5)  # 6 digits printed
    assert "\n" not in str(info.value)


def test_standard_tables_note_what_does_not_fit(case, tmp_path):
    rows = write_drive_tables(plan_quintic(2, 5, 0.75, 0.0), case.prototype.drive, tmp_path, "t")
    poly5 = [r for r in rows if r["format"] == "cam-poly5"]
    assert len(poly5) == 1 and poly5[0]["file"] is None
    assert "acceleration jumps" in poly5[0]["note"]
    written = [r["file"] for r in rows if r["file"]]
    assert len(written) == len(rows) - 1 and all((tmp_path / f).is_file() for f in written)
    assert not list(tmp_path.glob("*poly5*"))


# -- the controller's velocity range ---------------------------------------------------------
VELOCITY_COLUMNS = {
    "csv": None,  # motor speed in rpm: checked through counts/s below
    "pvt": "motor_velocity_counts_s",
    "csp": "velocity_offset_0x60B1_counts_s",
    "cam-points": "slave_velocity_counts_s",
    "cam-poly5": "SlaveVelo",
}


@pytest.mark.parametrize("name", list(DRIVE_FORMATS))
def test_every_table_checks_the_controller_velocity_range(case, name, tmp_path):
    profile = model_profile(case)
    peak = profile.peak_velocity_m_s * cpm(case.model.drive)  # 18.1e6 counts/s
    narrow = dataclasses.replace(case.model.drive, max_counts_per_s=10_000_000)
    with pytest.raises(ParameterError) as info:
        drive_table(name, profile, narrow, bound_counts=1e9)
    error = info.value
    assert error.key == "peak_counts_per_s" and error.value == math.ceil(peak)
    assert "[-10000000, 10000000] counts/s" in str(error) and "\n" not in str(error)
    # a range that just holds the peak takes the table, and every velocity in it
    just = dataclasses.replace(case.model.drive, max_counts_per_s=math.ceil(peak))
    table = drive_table(name, profile, just, bound_counts=1e9)
    suffix = ".dmc" if name == "galil" else ".csv"
    raw = write_drive_table(table, tmp_path / f"t{suffix}").read_bytes()
    if name == "galil":
        velocities = [v for _, v, _ in read_galil(raw)[0]]
    else:
        cols = read_commented_csv(raw)[1]
        column = VELOCITY_COLUMNS[name]
        if column is None:
            rpm = np.array(cols["motor_speed_rpm"], dtype=float)
            velocities = rpm / 60 * just.gear_ratio * just.counts_per_revolution
        else:
            velocities = np.array(cols[column], dtype=float)
    # the quintic cruises at its peak (region 4), so the written values reach it, rounded to
    # a whole count/s in the integer formats: within 0.5 of the exact peak, none beyond the
    # range (the float formats agree to ~1e-9 of 1.8e7 counts/s)
    assert abs(np.max(np.abs(velocities)) - peak) <= 0.5 + 1e-6
    assert np.max(np.abs(velocities)) <= just.max_counts_per_s


def test_drive_velocity_range_is_a_whole_positive_number(case):
    for bad in (0, 2.5, -1):
        with pytest.raises(ParameterError, match="max_counts_per_s"):
            dataclasses.replace(case.model.drive, max_counts_per_s=bad)


def test_cli_velocity_range_from_the_case_is_one_line(tmp_path, capsys):
    config = tmp_path / "narrow.toml"
    config.write_text("base = 'paper'\n[model.drive]\nmax_counts_per_s = 10000000\n")
    out = tmp_path / "model.dmc"
    args = ["servo-table", "--config", str(config), "--format", "galil", "-o", str(out)]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "peak_counts_per_s = " in err
    assert "[-10000000, 10000000] counts/s" in err and "max_counts_per_s" in err
    assert not out.exists()


# -- every controller file: ASCII, CR LF -----------------------------------------------------
@pytest.mark.parametrize("name", list(DRIVE_FORMATS))
def test_every_table_is_ascii_with_crlf_lines(case, name, tmp_path):
    table = drive_table(name, model_profile(case), case.model.drive, bound_counts=1e9)
    raw = write_drive_table(table, tmp_path / "t.txt").read_bytes()
    lines = controller_lines(raw)
    assert raw.count(b"\n") == raw.count(b"\r") == len(lines)  # each LF after a CR, once
    assert len(lines) >= table.rows + 1  # a header row or comments, and every row


# -- the interpolation-error check ---------------------------------------------------------
def test_coarse_table_is_found_too_coarse(case, tmp_path):
    drive, profile = case.model.drive, model_profile(case)
    with pytest.raises(InterpolationBoundError, match="more than the bound of 1 counts"):
        drive_table("csp", profile, drive, cycle_s=32e-3)
    # written anyway with a loose bound, an independent linear read of it misses by far more
    table = drive_table("csp", profile, drive, cycle_s=32e-3, bound_counts=1e9)
    _, cols = read_commented_csv(write_drive_table(table, tmp_path / "c.csv").read_bytes())
    t = np.array(cols["time_s"], dtype=float)
    target = np.array(cols["target_position_0x607A_counts"], dtype=float)
    coefficients = [
        solve_segment(t[i + 1] - t[i], target[i], target[i + 1]) for i in range(t.size - 1)
    ]
    err = reader_error(t[:-1], t[1:], coefficients, profile, cpm(drive))
    # linear interpolation misses by about a h^2 / 8 (25 m/s^2, 32 ms, 5.1e6 counts/m)
    assert err > 100 and err == pytest.approx(table.error.position_counts, rel=1e-6)


@pytest.mark.parametrize("name", ["csp", "galil", "cam-points", "pvt"])
def test_auto_picks_the_longest_cycle_that_meets_the_bound(case, name):
    drive, profile = case.model.drive, model_profile(case)
    table = drive_table(name, profile, drive, cycle_s="auto")
    assert table.error.position_counts <= 1.0
    cycles = DRIVE_FORMATS[name].auto_cycles_s(profile, DriveOptions())
    chosen = [c for c in cycles if c >= table.cycle_s * (1 - 1e-9)]
    longer = chosen[:-1]
    assert longer, "auto should not pick the longest candidate for the model's quintic"
    twice = drive_table(name, profile, drive, cycle_s=longer[-1], bound_counts=1e9)
    assert twice.error.position_counts > 1.0


def test_cli_json_reports_the_errors(tmp_path, capsys):
    out = tmp_path / "model.pvt.csv"
    code = main(["servo-table", "--format", "galil", "--cycle", "auto", "--json", "-o", str(out)])
    assert code == 0
    report = json.loads(capsys.readouterr().out)
    assert report["format"] == "galil" and out.read_bytes().startswith(b"p,v,t\r\n")
    assert 0 < report["interpolation_error_counts"] <= 1.0
    assert 0 < report["interpolation_error_m_s"] < 0.01


def test_cli_coarse_cycle_is_one_line(tmp_path, capsys):
    code = main(["servo-table", "--format", "csp", "--cycle", "0.032", "-o", str(tmp_path / "c")])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "--cycle = 0.032" in err
    assert not (tmp_path / "c").exists()

"""Validation of parameter sets and of TOML case files."""

import copy
import math
import subprocess
import sys

import pytest

from hoistcable.symbolic.config import _builtin_case_table, case_from_mapping, load_case
from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.parameters import Drive, Elevator


def paper_table():
    return copy.deepcopy(_builtin_case_table("paper"))


def with_value(path: str, value):
    """The paper case table with one dotted key set to ``value``."""
    table = paper_table()
    *parents, leaf = path.split(".")
    node = table
    for name in parents:
        node = node[name]
    node[leaf] = value
    return table


def test_paper_case_values(case):
    # Table 1 and Table 2 as printed.
    p, m = case.prototype.elevator, case.model.elevator
    assert (p.initial_length_m, p.final_length_m, p.nominal_tension_N) == (171.0, 21.0, 7414.0)
    assert (m.initial_length_m, m.final_length_m, m.nominal_tension_N) == (2.51, 0.31, 144.0)
    assert p.gravity_sign == 1 and m.gravity_sign == -1
    assert p.travel_m == pytest.approx(150.0, rel=1e-12)
    assert m.travel_m == pytest.approx(2.2, rel=1e-12)


def test_pulley_linear_inertia_from_its_dimensions(case):
    # Sec. 5.2: aluminium pulleys 0.019 m wide, radius 0.032 m, 2800 kg/m^3 give m_l = 0.085 kg
    # (m_l = m/2 of Eq. 31); 3 printed digits -> the last one within half a unit.
    loop = case.model.band_loop
    assert loop.pulley_linear_inertia_kg == pytest.approx(0.5 * math.pi * 0.032**2 * 0.019 * 2800)
    assert abs(loop.pulley_linear_inertia_kg - 0.085) < 0.0005 + 0.0006  # printed 0.085, truncated


@pytest.mark.parametrize(
    "key",
    [
        "prototype.elevator.initial_length_m",
        "prototype.elevator.car_mass_kg",
        "prototype.elevator.linear_density_kg_m",
        "prototype.elevator.nominal_tension_N",
        "prototype.elevator.bending_stiffness_N_m2",
        "model.band_loop.axial_stiffness_N",
        "model.band_loop.segment_l5_m",
        "model.drive.pulley_diameter_m",
    ],
)
@pytest.mark.parametrize("bad", [0.0, -1.0])
def test_non_positive_values_are_rejected(key, bad):
    with pytest.raises(ParameterError) as info:
        case_from_mapping(with_value(key, bad))
    assert info.value.key == key
    assert str(bad) in str(info.value) and "> 0" in str(info.value)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_values_are_rejected(bad):
    key = "model.elevator.nominal_tension_N"
    with pytest.raises(ParameterError, match="finite") as info:
        case_from_mapping(with_value(key, bad))
    assert info.value.key == key


def test_string_where_a_number_belongs():
    key = "prototype.elevator.linear_density_kg_m"
    with pytest.raises(ParameterError, match="got a str") as info:
        case_from_mapping(with_value(key, "heavy"))
    assert info.value.key == key and "'heavy'" in str(info.value)


def test_boolean_is_not_a_number():
    with pytest.raises(ParameterError, match="got a bool"):
        case_from_mapping(with_value("prototype.elevator.car_mass_kg", True))


def test_final_length_must_be_below_initial_length():
    with pytest.raises(ParameterError, match="must be < initial_length_m = 171") as info:
        case_from_mapping(with_value("prototype.elevator.final_length_m", 171.0))
    assert info.value.key == "prototype.elevator.final_length_m"


def test_unknown_key_suggests_the_closest():
    table = paper_table()
    table["model"]["elevator"]["nominal_tension"] = 150.0
    with pytest.raises(ParameterError, match="did you mean 'nominal_tension_N'") as info:
        case_from_mapping(table)
    assert info.value.key == "model.elevator.nominal_tension"


def test_unknown_section_is_reported():
    table = paper_table()
    table["modle"] = {}
    with pytest.raises(ParameterError, match="did you mean 'model'"):
        case_from_mapping(table)


def test_missing_key():
    table = paper_table()
    del table["prototype"]["elevator"]["car_mass_kg"]
    with pytest.raises(ParameterError, match="required") as info:
        case_from_mapping(table)
    assert info.value.key == "prototype.elevator.car_mass_kg"


def test_other_rules():
    with pytest.raises(ParameterError, match=r"\+1 or -1"):
        case_from_mapping(with_value("model.elevator.gravity_sign", 0))
    with pytest.raises(ParameterError, match="2π"):
        case_from_mapping(with_value("model.band_loop.motor_wrap_angle_rad", 7.0))
    with pytest.raises(ParameterError, match=">= 0"):
        case_from_mapping(with_value("model.band_loop.guide_friction_N", -6.2))
    with pytest.raises(ParameterError, match=r"must be < elevator\.final_length_m"):
        case_from_mapping(with_value("model.disturbance.particle_offset_m", 0.5))
    with pytest.raises(ParameterError, match="motor_speed_limit_rpm"):
        Drive(pulley_diameter_m=0.065, motor_speed_limit_rpm=1000, motor_working_speed_rpm=1050)


def test_dataclasses_are_frozen_and_normalised(case):
    e = case.prototype.elevator
    with pytest.raises(AttributeError):
        e.car_mass_kg = 1.0  # type: ignore[misc]
    made = Elevator(
        initial_length_m=10,
        final_length_m=1,
        car_mass_kg=1,
        nominal_tension_N=100,
        linear_density_kg_m=1,
        max_velocity_m_s=1,
        max_acceleration_m_s2=1,
        bending_stiffness_N_m2=1,
    )
    assert isinstance(made.initial_length_m, float)


def test_user_file_overrides_a_builtin_case(tmp_path, case):
    path = tmp_path / "mine.toml"
    path.write_text('base = "paper"\n[model.elevator]\nnominal_tension_N = 150.0\n')
    mine = load_case(path)
    assert mine.model.elevator.nominal_tension_N == 150.0
    assert mine.model.elevator.initial_length_m == case.model.elevator.initial_length_m
    assert mine.prototype == case.prototype
    assert mine.name == "mine"


def test_user_file_errors(tmp_path):
    with pytest.raises(ParameterError, match="cannot be read"):
        load_case(tmp_path / "absent.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("base = \n")
    with pytest.raises(ParameterError, match="must be valid TOML"):
        load_case(bad)
    other = tmp_path / "other.toml"
    other.write_text('base = "skyscraper"\n')
    with pytest.raises(ParameterError, match="must be a built-in case"):
        load_case(other)


def test_cli_prints_one_line_and_exits_2(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('base = "paper"\n[prototype.elevator]\nnominal_tension_N = -5\n')
    run = subprocess.run(
        [sys.executable, "-m", "hoistcable", "design", "--config", str(path)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert run.returncode == 2
    assert run.stdout == ""
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1, run.stderr
    assert "prototype.elevator.nominal_tension_N = -5" in lines[0] and "> 0" in lines[0]
    assert "Traceback" not in run.stderr

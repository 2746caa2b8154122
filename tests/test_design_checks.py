"""The lab (``[lab]`` table) and the verdict on a model design: each check passes on the
paper's model where the paper's lab allowed it and fails on a design built to break it."""

import dataclasses
import json
import math
from pathlib import Path

import pytest

from hoistcable.analysis.cli.commands import main
from hoistcable.analysis.design.checks import (
    CHECKS,
    check_design,
    design_from_case_model,
    design_profile,
    model_system,
)
from hoistcable.analysis.design.search import screen
from hoistcable.symbolic.config import lab_from_mapping, load_case, load_lab, paper_lab
from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.scaling import practical_model

TOWER = Path(__file__).resolve().parent.parent / "examples" / "tower_578m.toml"


def verdict(case, system, lab=None, profile=None):
    lab = lab or paper_lab()
    design = design_from_case_model(case, lab, "model", system)
    checks = check_design(case, design, lab, profile=profile)
    assert [c.name for c in checks] == list(CHECKS)
    return {c.name: c for c in checks}


def replace(system, **tables):
    return dataclasses.replace(
        system,
        **{
            name: dataclasses.replace(getattr(system, name), **values)
            for name, values in tables.items()
        },
    )


def test_paper_lab_holds_the_papers_values():
    lab = paper_lab()
    steel = lab.material("steel")
    assert steel.youngs_modulus_Pa == 207e9  # Sec. 4
    # Eq. (10): ρm = 0.0392 kg/m for 12.7 mm x 0.38 mm (density given to 4 digits)
    assert steel.density_kg_m3 * 0.0127 * 0.00038 == pytest.approx(0.0392, rel=1e-3)
    assert 0.0127 in lab.band_widths_m and 0.00038 in lab.band_thicknesses_m
    assert lab.motor("servomotor").speed_limit_rpm == 1120.0 and 0.065 in lab.pulley_diameters_m
    assert 0.07 <= lab.friction_coefficient <= 0.12 and lab.height_available_m == 3.0


@pytest.mark.parametrize(
    ("table", "key"),
    [
        ({"band_widths_m": [0.0127, -1.0]}, "lab.band_widths_m[1] = -1.0"),
        ({"motor_speed_fractions": [1.2]}, "lab.motor_speed_fractions[0] = 1.2"),
        ({"motor_speed_range": [0.5, 0.2]}, "lab.motor_speed_range = [0.5, 0.2]"),
        ({"motor_speed_range": [0.0, 0.9]}, "lab.motor_speed_range[0] = 0.0"),
        ({"gear_ratios": []}, "lab.gear_ratios = []"),
        ({"height_m": 3.0}, "lab.height_m = '<unknown key>'"),
        ({"materials": [{"name": "gold", "youngs_modulus_Pa": 79e9}]}, "lab.materials[0]."),
        ({"stress_margin": 0.5}, "lab.stress_margin = 0.5"),
    ],
)
def test_bad_lab_values_are_named(table, key):
    with pytest.raises(ParameterError) as error:
        lab_from_mapping(table)
    assert str(error.value).startswith(key)


def test_bad_lab_table_in_a_config_is_one_line_exit_2(tmp_path, capsys):
    path = tmp_path / "lab.toml"
    path.write_text('base = "paper"\n[lab]\nfriction_coefficient = -0.1\n')
    assert main(["design", "--config", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        "hoistcable: error: lab.friction_coefficient = -0.1: must be a finite number > 0 "
        "in [1e-12, 1e+15]"
    ]


def test_lab_table_overrides_the_papers(tmp_path):
    path = tmp_path / "lab.toml"
    path.write_text('base = "paper"\n[lab]\nheight_available_m = 4.5\n')
    lab = load_lab(path)
    assert lab.height_available_m == 4.5 and lab.motors == paper_lab().motors


def test_paper_model_passes_all_but_slip(case):
    checks = verdict(case, case.model)
    failed = [name for name, c in checks.items() if not c.ok]
    # Sec. 5.2: the bare pulley's typical μ of 0.07-0.12 is below the 0.16 needed, so the
    # model slipped; ours needs 0.154 under the Eq. (51) profile (the paper's 0.16 comes from
    # T7 = 179 N, T8 = 123 N at the start of region 2, rounded)
    assert failed == ["no_slip"]
    assert checks["no_slip"].value == pytest.approx(0.16, rel=0.05)
    # independent: peak speed 3.53 m/s (Eq. 8) on the 65 mm pulley
    rpm = case.model.elevator.max_velocity_m_s * 60 / (math.pi * 0.065)
    assert checks["motor_speed"].value == pytest.approx(rpm, rel=2e-3)  # Π5 to 0.06 %
    # Fig. 2 / Table 3: the return run l5 = 2.90 m is the tallest part; frame "about 3 m"
    assert checks["model_height"].value == pytest.approx(2.90, abs=1e-12)


def test_coated_pulley_holds_the_band(case):
    lab = lab_from_mapping({"friction_coefficient": 0.2})
    assert verdict(case, case.model, lab)["no_slip"].ok


def test_friction_coefficient_too_low_slips(case):
    lab = lab_from_mapping({"friction_coefficient": 0.07})
    assert not verdict(case, case.model, lab)["no_slip"].ok


def test_band_too_thin_for_the_tension(case):
    # a 10 µm foil at the paper's 144 N: 180 N / (12.7 mm x 10 µm) = 1.4 GPa alone
    thin = replace(case.model, band={"thickness_m": 1e-5})
    checks = verdict(case, thin)
    assert not checks["band_stress"].ok
    assert checks["band_stress"].value > 180 / (0.0127 * 1e-5)


def test_slack_band(case):
    # Eqs. (20)-(21): T0 enters every band tension additively (T_iv = T0v + offsets, and
    # Δl_t grows by T0 l_t / (EA)), so under the same profile lowering T0 by the least
    # tension plus 1 N leaves exactly −1 N somewhere in the loop
    lab = paper_lab()
    profile = design_profile(case, case.model)
    least = verdict(case, case.model)["band_in_tension"].value
    T0 = case.model.elevator.nominal_tension_N - least - 1.0
    slack = replace(case.model, elevator={"nominal_tension_N": T0})
    design = design_from_case_model(case, lab, "slack", slack)
    checks = {c.name: c for c in check_design(case, design, lab, profile)}
    assert not checks["band_in_tension"].ok
    assert checks["band_in_tension"].value == pytest.approx(-1.0, abs=1e-9)
    assert not checks["no_slip"].ok  # a slack band cannot be driven by friction


def test_towers_practical_design_goes_slack():
    # the practical design of the tower keeps the lab's band and speed: T0 = 7.6 N
    case, lab = load_case(TOWER), load_lab(TOWER)
    e = practical_model(case)
    assert e.nominal_tension_N == pytest.approx(7.6, abs=0.1)
    checks = verdict(case, model_system(case, e), lab)
    assert not checks["band_in_tension"].ok


def test_motor_too_slow(case):
    slow = replace(
        case.model, drive={"motor_speed_limit_rpm": 1000.0, "motor_working_speed_rpm": 950.0}
    )
    checks = verdict(case, slow)
    assert not checks["motor_speed"].ok and checks["motor_speed"].limit == 1000.0


def test_motor_too_weak(case):
    lab = lab_from_mapping(
        {"motors": [{"name": "small", "speed_limit_rpm": 1120.0, "peak_torque_N_m": 1.0}]}
    )
    # the paper's T7 − T8 = 179 − 123 = 56 N on the 32.5 mm radius needs 1.8 N m
    checks = verdict(case, case.model, lab)
    assert not checks["motor_torque"].ok
    assert checks["motor_torque"].value == pytest.approx(56 * 0.0325, rel=0.05)


def test_lab_too_low_and_drive_too_slow_for_the_setpoints(case):
    lab = lab_from_mapping({"height_available_m": 2.5, "servo_min_cycle_s": 0.01})
    checks = verdict(case, case.model, lab)
    assert not checks["model_height"].ok and not checks["servo_cycle"].ok


def test_papers_model_under_the_towers_profile_runs_past_the_particle():
    case = load_case(TOWER)
    # under Eq. (51) with l0m/l0p, the tower's Π4 = 20/598 puts l_end at 8.4 cm, below the
    # model's particle at 0.21 m
    eq51 = dataclasses.replace(case, model_scaling_given="eq51")
    checks = verdict(eq51, case.model, load_lab(TOWER))
    assert not checks["final_band_length"].ok
    assert checks["final_band_length"].value == pytest.approx(2.51 * 20 / 598, rel=1e-6)
    # which is why the case's own scaling is table6 (the ratio of the travels): the model's
    # car stops at its l_end, 0.31 m (Table 2)
    assert case.model_scaling == "table6"
    checks = verdict(case, case.model, load_lab(TOWER))
    assert checks["final_band_length"].ok
    assert checks["final_band_length"].value == pytest.approx(0.31, rel=1e-6)


@pytest.mark.slow
def test_tower_needs_more_than_the_papers_lab():
    case = load_case(TOWER)
    paper, tower = paper_lab(), load_lab(TOWER)
    base = dataclasses.replace(case, model=load_case(None).model)
    # with the paper's pulley and band loop no choice holds the band on the motor pulley,
    # at any speed of the lab's range
    feasible, failing = screen(base, paper)
    assert not feasible and all(
        not {c.name: c for c in checks}["no_slip"].ok for _, _, checks in failing
    )
    assert screen(case, tower)[0]


def test_design_json_has_checks_for_every_design(capsys):
    assert main(["design", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    for key in ("fully_scaled_design", "practical_design", "case_model"):
        checks = data[key]["checks"]
        assert [c["name"] for c in checks] == list(CHECKS)
        assert all(set(c) >= {"name", "value", "limit", "ok"} for c in checks)
        assert data[key]["feasible"] == all(c["ok"] for c in checks)
    # the fully scaled model is 103 m tall (Sec. 4): not in a 3 m lab
    failed = {c["name"] for c in data["fully_scaled_design"]["checks"] if not c["ok"]}
    assert "model_height" in failed
    assert all(r["matched"] for r in data["fully_scaled_design"]["pi_comparison"])


@pytest.mark.parametrize("group", ["Pi7", "Pi8", "Pi9"])
def test_one_at_a_time_matches_one_group_only(case, group):
    from hoistcable.analysis.design.search import _matched
    from hoistcable.symbolic.pigroups import characteristic_pi_groups

    e = case.model.elevator
    p = characteristic_pi_groups(case.prototype.elevator)
    before = characteristic_pi_groups(e)
    after = characteristic_pi_groups(_matched(e, group, p[group]))
    for name, value in after.items():
        expected = p[group] if name == group else before[name]
        assert value == pytest.approx(expected, rel=1e-12), name

"""The design search: its ε is the ``compare`` path's, and within the paper's lab it does
at least as well as the paper's model on the same basis."""

import dataclasses
import json
import math
import tomllib

import numpy as np
import pytest

from hoistcable.analysis.cli.commands import main
from hoistcable.analysis.design.checks import design_profile, model_system
from hoistcable.analysis.design.search import (
    SEARCH_BASIS,
    SEARCH_MODES,
    SPEED_SAMPLES,
    DesignChoice,
    choices,
    optimize_design,
    predicted_error_percent,
    screen,
    search_step_s,
)
from hoistcable.analysis.design.summary import (
    design_summary,
    format_optimization,
    optimization_summary,
)
from hoistcable.analysis.studies.comparison import (
    compare_model_with_prototype,
    compare_with_prototype_result,
    simulate_prototype,
)
from hoistcable.planning.catalog import named_profile
from hoistcable.symbolic.config import case_from_mapping, lab_from_mapping, load_case, paper_lab
from hoistcable.symbolic.integrators import full_model_method
from hoistcable.symbolic.pigroups import characteristic_pi_groups
from hoistcable.symbolic.scaling import fully_scaled_model


def small_lab(**lists):
    """The paper's lab with short lists, so that a test simulates a few designs."""
    base = {
        "band_widths_m": [0.0127, 0.0254],
        "band_thicknesses_m": [0.00038],
        "initial_lengths_m": [2.25],
        "car_masses_kg": [0.8],
        "pulley_diameters_m": [0.065],
        "motor_speed_fractions": [0.85],
        "materials": [
            {
                "name": "steel",
                "youngs_modulus_Pa": 207e9,
                "density_kg_m3": 8122.0,
                "yield_strength_Pa": 1.6e9,
            }
        ],
    }
    table = {**base, **lists}
    return lab_from_mapping({k: v for k, v in table.items() if v is not None})


def test_paper_band_rebuilt_is_the_practical_design(case):
    # the lab choice of Sec. 4 (12.7 x 0.38 steel, 2.51 m, 1.17 kg, 65 mm, 1050 rpm) gives
    # T0 by Eq. (14) at 1050 rpm on 65 mm: 3.574 m/s -> 144 (3.574/3.53)^2 = 147.6 N
    v = 1050 / 60 * 3.141592653589793 * 0.065
    choice = DesignChoice("steel", 0.0127, 0.00038, 2.51, 1.17, 0.065, 1.0, "servomotor", v)
    design = choice.build(case, paper_lab())
    e = design.system.elevator
    assert design.system.drive.motor_working_speed_rpm == pytest.approx(1050, rel=1e-12)
    assert choice.motor_speed_fraction(paper_lab()) == pytest.approx(0.9375, rel=1e-12)
    assert e.max_velocity_m_s == pytest.approx(v, rel=1e-12)
    # ρ from the lab's density, 0.0392 to 0.02 %: T0 to the same
    assert e.nominal_tension_N == pytest.approx(7414 * v**2 * 0.0392 / (25 * 1.005), rel=1e-3)


def test_search_error_equals_a_fresh_compare(case):
    lab = small_lab()
    result = optimize_design(case, lab, modes=6, workers=0, cross=False)
    assert result.screened == 2 and result.best is not None and result.basis == "layered"
    system = result.best.design.system
    fresh = compare_model_with_prototype(
        dataclasses.replace(case, model=system),
        modes=6,
        basis="layered",
        model_profile=design_profile(case, system),
        method="gauss",
        model_step_s=search_step_s(case, system, result.prototype),
    )
    # the same simulations in the same order: equal to the compiled Gauss steps' round-off
    assert result.best.value == pytest.approx(fresh.energy_error_percent, rel=1e-9)


def test_every_design_takes_the_prototype_runs_steps(case):
    # search_step_s maps the prototype's Gauss step by the time ratio: the design's trip,
    # on the prototype's output grid mapped the same way, has the same number of steps
    prototype = simulate_prototype(case, modes=6, basis="layered", method="gauss")
    v = 0.85 * 1120 / 60 * 3.141592653589793 * 0.065
    choice = DesignChoice("steel", 0.0254, 0.00038, 2.25, 0.8, 0.065, 1.0, "servomotor", v)
    system = choice.build(case, paper_lab()).system
    comparison = compare_with_prototype_result(
        dataclasses.replace(case, model=system),
        prototype,
        modes=6,
        model_profile=design_profile(case, system),
        model_method="gauss",
        model_step_s=search_step_s(case, system, prototype),
    )
    assert comparison.model.stats["nsteps"] == prototype.stats["nsteps"]


@pytest.mark.slow
def test_fanned_out_search_finds_the_serial_ones_best(case):
    # the same calls on two worker processes and in this process: the same ε for every
    # design (the same compiled code on the same inputs) and so the same best
    lab = small_lab(
        band_widths_m=[0.0254], initial_lengths_m=[2.25, 2.51], car_masses_kg=[0.8, 1.17]
    )
    prototype = simulate_prototype(case, modes=6, basis="layered", method="gauss")
    options = {"modes": 6, "prototype": prototype, "cross": False}
    serial = optimize_design(case, lab, **options, workers=0)
    fanned = optimize_design(case, lab, **options, workers=2)
    assert len(serial.simulated) == 4 and not serial.failed
    assert [s.value for s in fanned.simulated] == [s.value for s in serial.simulated]
    assert fanned.best.choice == serial.best.choice


def test_search_beats_the_papers_model_in_the_papers_lab(case):
    # at the search's basis and n, against the paper's model (Tables 2-3) under the same
    # Eq. (51) profile and the same prototype run; the small lab holds the paper's band
    # (12.7 mm) and a wider one of the paper's lab
    prototype = simulate_prototype(
        case, modes=SEARCH_MODES, basis=SEARCH_BASIS, method=full_model_method(SEARCH_BASIS)
    )
    reference = predicted_error_percent(case, case.model, prototype, modes=SEARCH_MODES)
    result = optimize_design(case, small_lab(), prototype=prototype, workers=0, cross=False)
    assert result.best is not None and result.best.feasible
    assert result.best.value <= reference


def test_completely_similar_model_predicts_the_prototype(case):
    # Sec. 4: with Π2-Π9 matched (the fully scaled model, Eqs. 11-13) and the prototype's
    # kind of top-of-car tension (T0 + m_e a, no band loop), the model's response is the
    # prototype's scaled: ε = 0 up to the integrators' tolerance (rtol 1e-8; 5e-6 % seen)
    system = dataclasses.replace(
        model_system(case, fully_scaled_model(case)), band_loop=None, drive=None
    )
    prototype = simulate_prototype(case, modes=8)
    assert predicted_error_percent(case, system, prototype, modes=8) < 1e-3


def load_lab_table(text):
    return case_from_mapping(tomllib.loads(text)).lab


LAB_TABLE = """base = "paper"
[lab]
band_widths_m = [0.0254]
band_thicknesses_m = [0.00038]
initial_lengths_m = [2.25]
car_masses_kg = [0.8]
pulley_diameters_m = [0.065]
motor_speed_fractions = [0.85, 0.9375]
"""


def test_optimization_summary_and_its_text(case):
    lab = load_lab_table(LAB_TABLE)
    data = optimization_summary(case, lab, modes=6, workers=0, cross=False)
    assert data["basis"] == "layered" and data["modes"] == 6 and data["objective"] == "epsilon"
    best = data["optimized_design"]
    assert data["search"]["candidates_screened"] == 3 * 2  # three materials, two speeds
    assert best["feasible"] and all(c["ok"] for c in best["checks"])
    assert best["parameters"]["band_width_m"] == 0.0254
    assert best["objective"] == "epsilon"
    assert best["objective_value"] == best["predicted_error_percent"] > 0
    # Π1-Π6 match by the Eq. (51) scaling of every design
    assert {"Pi1", "Pi2", "Pi4", "Pi5", "Pi6"} <= set(best["matched"])
    assert data["objectives_table"]["optimized_design"] == {"epsilon": best["objective_value"]}
    text = format_optimization({**design_summary(case, lab), **data})
    assert "Optimized design for epsilon" in text and "epsilon = " in text
    assert "optimized" in text


@pytest.mark.slow
def test_design_optimize_json_and_text(tmp_path, capsys):
    # the gain of a given profile (ruckig at the quintic's limits: no NLP), every design
    # scored on every objective
    path = tmp_path / "lab.toml"
    path.write_text(LAB_TABLE)
    case = load_case(path)
    profile = tmp_path / "ruckig.json"
    named_profile(case, "ruckig").save(profile)  # its file records the case it is for
    command = ["design", "--optimize", "--modes", "6", "--workers", "0", "--config", str(path)]
    command += ["--objective", "gain", "--profile", str(profile)]
    assert main([*command, "--json"]) == 0
    out, err = capsys.readouterr()
    assert err == ""  # no progress under --json
    data = json.loads(out)
    best = data["optimized_design"]
    assert best["objective"] == "gain" and data["gain_profile"]["source"] == "given"
    gain = 100 * abs(best["predicted_gain_percent"] - best["prototype_gain_percent"])
    assert best["objective_value"] == pytest.approx(gain / abs(best["prototype_gain_percent"]))
    row = data["objectives_table"]["optimized_design"]
    assert set(row) == {"epsilon", "gain", "sway", "frequency"}
    assert row["gain"] == best["objective_value"]
    assert row["epsilon"] == best["predicted_error_percent"] > 0
    assert row["sway"] == best["sway_error_percent"] > 0
    # the best is the least of the simulated designs' gain errors: the other one's is larger
    assert all(v is not None for v in data["objectives_table"]["practical_design"].values())
    assert main(command) == 0
    out, err = capsys.readouterr()
    assert "Optimized design for gain" in out and "predicts the profile's gain as" in out
    # a progress line per simulated design and reference (two feasible designs, the
    # paper's model and the practical design) on stderr
    lines = err.splitlines()
    assert len(lines) == 4 and lines[-1].startswith("[4/4 done, 0 failed, ")


@pytest.mark.parametrize(
    ("options", "key"),
    [
        (["--objective", "gain"], "--objective = 'gain': is an option of --optimize"),
        (["--optimize", "--profile", "p.json"], "--profile = 'p.json': is the profile of"),
    ],
)
def test_objective_options_are_one_line(options, key, capsys):
    assert main(["design", *options]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"hoistcable: error: {key}") and len(err.splitlines()) == 1


def test_design_workers_with_scheduler_is_one_line(capsys):
    command = ["design", "--optimize", "--workers", "2", "--scheduler", "tcp://127.0.0.1:1"]
    assert main(command) == 2
    err = capsys.readouterr().err
    assert err.startswith("hoistcable: error: --workers = 2:") and len(err.splitlines()) == 1


@pytest.mark.slow
def test_design_optimize_through_a_running_scheduler(tmp_path, capsys, running_scheduler):
    # the search's calls on the workers of a running cluster give the ε of the same calls
    # in this process, to the last bit (the same compiled code on the same inputs)
    address, _ = running_scheduler
    path = tmp_path / "lab.toml"
    path.write_text(LAB_TABLE)
    command = ["design", "--optimize", "--json", "--modes", "6", "--config", str(path)]
    assert main([*command, "--scheduler", address]) == 0
    remote = json.loads(capsys.readouterr().out)
    assert main([*command, "--workers", "0"]) == 0
    local = json.loads(capsys.readouterr().out)
    assert remote["search"]["simulated"] == local["search"]["simulated"] == 2
    for key in ("predicted_error_percent", "parameters"):
        assert remote["optimized_design"][key] == local["optimized_design"][key]
    assert remote["reference_error_percent"] == local["reference_error_percent"]


def test_speeds_reach_down_to_the_fully_scaled_models(case):
    # the lab's working speeds are a range: the fastest at the top of motor_speed_range,
    # the slowest the fully scaled model's speed at the design's l0, where T0 (Eq. 14)
    # gives the prototype's Π8 in size (the inverted band: of the other sign)
    lab = small_lab(motor_speed_fractions=None)
    assert lab.continuous_speed and lab.motor_speed_range == (0.05, 0.9375)
    speeds = sorted(c.car_speed_m_s for c in choices(case, lab) if c.band_width_m == 0.0254)
    assert len(speeds) == SPEED_SAMPLES
    assert speeds[-1] == pytest.approx(0.9375 * 1120 / 60 * math.pi * 0.065, rel=1e-12)
    assert np.allclose(np.diff(np.log(speeds)), np.log(speeds[1] / speeds[0]), rtol=1e-9)
    slowest = DesignChoice("steel", 0.0254, 0.00038, 2.25, 0.8, 0.065, 1.0, "servomotor", speeds[0])
    p = characteristic_pi_groups(case.prototype)["Pi8"]
    m = characteristic_pi_groups(slowest.build(case, lab).system)["Pi8"]
    assert m == pytest.approx(-p, rel=1e-9)
    assert speeds[0] > 0.05 * 1120 / 60 * math.pi * 0.065  # the range's bottom is lower


def test_refinement_in_speed_stays_among_feasible_designs(case):
    # the golden-section steps of the best set of hardware lie between its neighbouring
    # speed samples, clipped to the speeds that pass every check
    lab = small_lab(motor_speed_fractions=None, band_widths_m=[0.0254])
    feasible, _ = screen(case, lab)
    speeds = sorted(c.car_speed_m_s for c, _, _ in feasible)
    result = optimize_design(case, lab, modes=6, workers=0, cross=False, refined=1, refine_steps=3)
    assert result.refined == 3 and len(result.simulated) == len(feasible) + 3
    assert all(s.feasible for s in result.simulated)
    first = min(s.value for s in result.simulated[: len(feasible)])
    assert result.best.value <= first
    refined = [s.choice.car_speed_m_s for s in result.simulated[len(feasible) :]]
    assert all(min(speeds) / 1.5 < v < max(speeds) * 1.0001 for v in refined)

"""The design search: its ε is the ``compare`` path's, and within the paper's lab it does
at least as well as the paper's model on the same basis."""

import dataclasses
import json

import pytest

from hoistcable.analysis.cli import main
from hoistcable.analysis.comparison import (
    compare_model_with_prototype,
    compare_with_prototype_result,
    simulate_prototype,
)
from hoistcable.analysis.design_checks import design_profile, model_system
from hoistcable.analysis.design_search import (
    SEARCH_BASIS,
    SEARCH_MODES,
    DesignChoice,
    optimize_design,
    predicted_error_percent,
    search_step_s,
)
from hoistcable.symbolic.config import lab_from_mapping, paper_lab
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
    return lab_from_mapping({**base, **lists})


def test_paper_band_rebuilt_is_the_practical_design(case):
    # the lab choice of Sec. 4 (12.7 x 0.38 steel, 2.51 m, 1.17 kg, 65 mm, 1050 rpm) gives
    # T0 by Eq. (14) at 1050 rpm on 65 mm: 3.574 m/s -> 144 (3.574/3.53)^2 = 147.6 N
    choice = DesignChoice("steel", 0.0127, 0.00038, 2.51, 1.17, 0.065, "servomotor", 0.9375)
    e = choice.build(case, paper_lab()).system.elevator
    v = 1050 / 60 * 3.141592653589793 * 0.065
    assert e.max_velocity_m_s == pytest.approx(v, rel=1e-12)
    # ρ from the lab's density, 0.0392 to 0.02 %: T0 to the same
    assert e.nominal_tension_N == pytest.approx(7414 * v**2 * 0.0392 / (25 * 1.005), rel=1e-3)


def test_search_error_equals_a_fresh_compare(case):
    lab = small_lab()
    result = optimize_design(case, lab, modes=6, workers=0)
    assert result.screened == 2 and result.best is not None and result.basis == "layered"
    system = result.best.design.system
    fresh = compare_model_with_prototype(
        dataclasses.replace(case, model=system),
        modes=6,
        basis="layered",
        model_profile=design_profile(case, system),
        model_step_s=search_step_s(case, system, result.prototype),
    )
    # the same simulations in the same order: equal to the compiled Gauss steps' round-off
    assert result.best.error_percent == pytest.approx(fresh.energy_error_percent, rel=1e-9)


def test_every_design_takes_the_prototype_runs_steps(case):
    # search_step_s maps the prototype's Gauss step by the time ratio: the design's trip,
    # on the prototype's output grid mapped the same way, has the same number of steps
    prototype = simulate_prototype(case, modes=6, basis="layered")
    choice = DesignChoice("steel", 0.0254, 0.00038, 2.25, 0.8, 0.065, "servomotor", 0.85)
    system = choice.build(case, paper_lab()).system
    comparison = compare_with_prototype_result(
        dataclasses.replace(case, model=system),
        prototype,
        modes=6,
        model_profile=design_profile(case, system),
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
    prototype = simulate_prototype(case, modes=6, basis="layered")
    serial = optimize_design(case, lab, modes=6, prototype=prototype, workers=0)
    fanned = optimize_design(case, lab, modes=6, prototype=prototype, workers=2)
    assert len(serial.simulated) == 4 and not serial.failed
    assert [s.error_percent for s in fanned.simulated] == [
        s.error_percent for s in serial.simulated
    ]
    assert fanned.best.choice == serial.best.choice


def test_search_beats_the_papers_model_in_the_papers_lab(case):
    # at the search's basis and n, against the paper's model (Tables 2-3) under the same
    # Eq. (51) profile and the same prototype run; the small lab holds the paper's band
    # (12.7 mm) and a wider one of the paper's lab
    prototype = simulate_prototype(case, modes=SEARCH_MODES, basis=SEARCH_BASIS)
    reference = predicted_error_percent(case, case.model, prototype, modes=SEARCH_MODES)
    result = optimize_design(case, small_lab(), prototype=prototype, workers=0)
    assert result.best is not None and result.best.feasible
    assert result.best.error_percent <= reference


def test_completely_similar_model_predicts_the_prototype(case):
    # Sec. 4: with Π2-Π9 matched (the fully scaled model, Eqs. 11-13) and the prototype's
    # kind of top-of-car tension (T0 + m_e a, no band loop), the model's response is the
    # prototype's scaled: ε = 0 up to the integrators' tolerance (rtol 1e-8; 5e-6 % seen)
    system = dataclasses.replace(
        model_system(case, fully_scaled_model(case)), band_loop=None, drive=None
    )
    prototype = simulate_prototype(case, modes=8)
    assert predicted_error_percent(case, system, prototype, modes=8) < 1e-3


LAB_TABLE = """base = "paper"
[lab]
band_widths_m = [0.0254]
band_thicknesses_m = [0.00038]
initial_lengths_m = [2.25]
car_masses_kg = [0.8]
pulley_diameters_m = [0.065]
motor_speed_fractions = [0.85, 0.9375]
"""


def test_design_optimize_json_and_text(tmp_path, capsys):
    path = tmp_path / "lab.toml"
    path.write_text(LAB_TABLE)
    command = ["design", "--optimize", "--modes", "6", "--workers", "0", "--config", str(path)]
    assert main([*command, "--json"]) == 0
    out, err = capsys.readouterr()
    assert err == ""  # no progress under --json
    data = json.loads(out)
    assert data["basis"] == "layered" and data["modes"] == 6
    best = data["optimized_design"]
    assert data["search"]["candidates_screened"] == 3 * 2  # three materials, two speeds
    assert best["feasible"] and all(c["ok"] for c in best["checks"])
    assert best["parameters"]["band_width_m"] == 0.0254
    assert best["predicted_error_percent"] > 0
    # Π1-Π6 match by the Eq. (51) scaling of every design
    assert {"Pi1", "Pi2", "Pi4", "Pi5", "Pi6"} <= set(best["matched"])
    assert main(command) == 0
    out, err = capsys.readouterr()
    assert "Optimized design (layered basis, n = 6)" in out and "predicted ε" in out
    assert "optimized" in out
    # a progress line per simulated design and reference (two feasible designs, the
    # paper's model and the practical design) on stderr
    lines = err.splitlines()
    assert len(lines) == 4 and lines[-1].startswith("[4/4 done, 0 failed, ")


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

"""The design search: its ε is the ``compare`` path's, and within the paper's lab it does
at least as well as the paper's model on the same basis."""

import dataclasses
import json

import pytest

from hoistcable.analysis.cli import main
from hoistcable.analysis.comparison import compare_model_with_prototype, simulate_prototype
from hoistcable.analysis.design_checks import design_profile, model_system
from hoistcable.analysis.design_search import DesignChoice, optimize_design, predicted_error_percent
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


@pytest.mark.slow
def test_search_error_equals_a_fresh_compare(case):
    lab = small_lab()
    result = optimize_design(case, lab, modes=10)
    assert result.screened == 2 and result.best is not None
    system = result.best.design.system
    fresh = compare_model_with_prototype(
        dataclasses.replace(case, model=system),
        modes=10,
        model_profile=design_profile(case, system),
    )
    # the same simulations in the same order: equal to CVODES's reproducibility
    assert result.best.error_percent == pytest.approx(fresh.energy_error_percent, rel=1e-9)


@pytest.mark.slow
def test_search_beats_the_papers_model_in_the_papers_lab(case):
    # at the paper's n = 30, against the paper's model (Tables 2-3) under the same Eq. (51)
    # profile and the same prototype run; the small lab holds the paper's band (12.7 mm)
    # and a wider one of the paper's lab
    modes = 30
    prototype = simulate_prototype(case, modes=modes)
    reference = predicted_error_percent(case, case.model, prototype, modes=modes)
    result = optimize_design(case, small_lab(), modes=modes, prototype=prototype)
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
    assert main(["design", "--optimize", "--json", "--modes", "6", "--config", str(path)]) == 0
    data = json.loads(capsys.readouterr().out)
    best = data["optimized_design"]
    assert data["search"]["candidates_screened"] == 3 * 2  # three materials, two speeds
    assert best["feasible"] and all(c["ok"] for c in best["checks"])
    assert best["parameters"]["band_width_m"] == 0.0254
    assert best["predicted_error_percent"] > 0
    # Π1-Π6 match by the Eq. (51) scaling of every design
    assert {"Pi1", "Pi2", "Pi4", "Pi5", "Pi6"} <= set(best["matched"])
    assert main(["design", "--optimize", "--modes", "6", "--config", str(path)]) == 0
    out = capsys.readouterr().out
    assert "Optimized design (n = 6)" in out and "predicted ε" in out and "optimized" in out

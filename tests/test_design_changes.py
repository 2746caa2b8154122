"""The smallest change that makes a design feasible when no design of the lab is: it makes
the design pass, and half of it does not."""

import math

import pytest

from hoistcable.analysis.design.changes import LEVERS, nearest_feasible
from hoistcable.analysis.design.checks import check_design, design_from_case_model, model_system
from hoistcable.analysis.design.search import screen
from hoistcable.symbolic.config import lab_from_mapping
from hoistcable.symbolic.scaling import practical_model

# the paper's hardware alone (12.7 mm x 0.38 mm steel, l0 = 2.51 m, 1.17 kg car, 65 mm
# pulley), every speed of the lab's range: each fails at least no_slip (the paper's model
# needs μ = 0.154, Sec. 5.2, against the bare pulley's 0.12)
PAPER_HARDWARE = {
    "band_widths_m": [0.0127],
    "band_thicknesses_m": [0.00038],
    "initial_lengths_m": [2.51],
    "car_masses_kg": [1.17],
    "pulley_diameters_m": [0.065],
    "materials": [
        {
            "name": "steel",
            "youngs_modulus_Pa": 207e9,
            "density_kg_m3": 8122.0,
            "yield_strength_Pa": 1.6e9,
        }
    ],
}


@pytest.fixture(scope="module")
def changes(case):
    lab = lab_from_mapping(PAPER_HARDWARE)
    feasible, failing = screen(case, lab, speed_samples=2)  # the range's two ends
    assert not feasible and len(failing) == 2
    return lab, nearest_feasible(case, lab, failing)


def _half_way(case, lab, change):
    """The checks of the design and lab with the lever half the way from its current value
    to the one needed."""
    lever = next(lever for lever in LEVERS if lever.parameter == change.parameter)
    half = change.current_value + 0.5 * (change.value_needed - change.current_value)
    _, design, after = lever.apply(case, lab, *change.before, half)
    return {c.name: c for c in check_design(case, design, after)}


def test_every_change_makes_its_design_feasible(case, changes):
    _, found = changes
    assert found and all(c.check == "no_slip" for c in found)
    feasible = [c for c in found if c.feasible]
    # a closed form (μ, φ) and a solved one at least: the levers that act on no_slip alone
    # and those that move the tensions
    assert {"lab.friction_coefficient", "model.band_loop.motor_wrap_angle_rad"} <= {
        c.parameter for c in feasible
    }
    for change in feasible:
        # the checks stored with the change are the design's with it, computed again
        again = check_design(case, change.design, change.lab)
        assert all(c.ok for c in again), change.text


def test_half_of_the_change_does_not_do(case, changes):
    lab, found = changes
    for change in (c for c in found if c.feasible):
        checks = _half_way(case, lab, change)
        assert not checks[change.check].ok, change.text


def test_where_no_change_does_each_check_gets_its_own(case):
    # a frame 0.4 m too low for the loop's 2.9 m return run (Table 3) and the bare pulley:
    # no one parameter makes the paper's design pass both, so per check the change that
    # makes that check pass, the other still failing; and half of it does not do
    lab = lab_from_mapping({**PAPER_HARDWARE, "height_available_m": 2.5})
    feasible, failing = screen(case, lab, speed_samples=1)
    assert not feasible
    found = nearest_feasible(case, lab, failing)
    assert {c.check for c in found} == {"no_slip", "model_height"}
    height = next(c for c in found if c.parameter == "lab.height_available_m")
    assert height.value_needed == pytest.approx(2.90, abs=1e-12)
    for change in found:
        checks = {c.name: c for c in change.checks}
        assert not change.feasible and checks[change.check].ok, change.text
        assert [n for n, c in checks.items() if not c.ok] == [
            ({"no_slip", "model_height"} - {change.check}).pop()
        ]
        assert not _half_way(case, lab, change)[change.check].ok, change.text


def test_friction_needed_is_the_designs_own(case, changes):
    # Eq. (35): the closed form is the μ the design needs, its no_slip value; the paper's
    # hardware needs least at its fastest speed (T0 grows with v², the frictions do not)
    lab, found = changes
    mu = next(c for c in found if c.parameter == "lab.friction_coefficient")
    assert mu.value_needed == pytest.approx(0.154, abs=0.002)  # the paper's 0.16, Sec. 5.2
    assert mu.choice.car_speed_m_s == pytest.approx(0.9375 * 1120 / 60 * math.pi * 0.065)
    # φ needs the same ln(T7/T8): φ μ_lab = μ_needed φ_now
    phi = next(c for c in found if c.parameter == "model.band_loop.motor_wrap_angle_rad")
    assert phi.value_needed * lab.friction_coefficient == pytest.approx(
        mu.value_needed * 2.39, rel=1e-9
    )


def test_loosened_slip_bound_finds_the_practical_design(case):
    # the practical design of Sec. 4 (Eq. 14 at 3.53 m/s on the paper's band) fails only
    # slip; with the lab's μ at what it needs, and the lab's top working speed the one that
    # gives 3.53 m/s on the 65 mm pulley, the search's screening finds it feasible. The
    # lab's steel gives ρ 0.007 % below Table 2's 0.0392 kg/m (density to 4 digits), so
    # the lab's design needs a μ a hair different: 0.1 % of room
    system = model_system(case, practical_model(case))
    base = lab_from_mapping(PAPER_HARDWARE)
    checks = {
        c.name: c for c in check_design(case, design_from_case_model(case, base, "p", system), base)
    }
    assert [n for n, c in checks.items() if not c.ok] == ["no_slip"]
    top = case.model.elevator.max_velocity_m_s / (1120 / 60 * math.pi * 0.065)
    lab = lab_from_mapping(
        {
            **PAPER_HARDWARE,
            "friction_coefficient": checks["no_slip"].value * 1.001,
            "motor_speed_range": [0.05, top],
        }
    )
    feasible, _ = screen(case, lab)
    e = system.elevator
    found = [
        d.system.elevator
        for _, d, _ in feasible
        if math.isclose(d.system.elevator.max_velocity_m_s, e.max_velocity_m_s, rel_tol=1e-12)
    ]
    assert len(found) == 1
    # the same design: T0 by Eq. (14) and a_max by Π6 to the density's 0.007 %
    assert found[0].nominal_tension_N == pytest.approx(e.nominal_tension_N, rel=2e-4)
    assert found[0].max_acceleration_m_s2 == pytest.approx(e.max_acceleration_m_s2, rel=2e-4)
    assert found[0].initial_length_m == e.initial_length_m


@pytest.mark.slow
def test_report_and_verdict_name_the_smallest_change(case):
    # the report's design section and its verdict read the search's data: with no design
    # feasible they show the smallest changes, the friction first (Sec. 5.2's coating)
    from hoistcable.analysis.design.summary import design_summary, optimization_summary
    from hoistcable.analysis.report.sections import _verdict_html
    from hoistcable.analysis.report.verdicts import case_verdicts, verdicts_html

    lab = lab_from_mapping(PAPER_HARDWARE)
    data = {
        **design_summary(case, lab),
        **optimization_summary(case, lab, modes=4, basis="clamped", workers=0, cross=False),
    }
    assert data["optimized_design"] is None
    changes = data["nearest_feasible"]
    mu = next(c for c in changes if c["parameter"] == "lab.friction_coefficient")
    assert mu["feasible"] and mu["objective_value"] > 0  # its design simulated
    assert {"check", "parameter", "value_needed", "design", "checks"} <= set(mu)
    page = _verdict_html(data)
    assert "smallest change" in page and f"{mu['value_needed']:.4g}" in page
    v = case_verdicts(case, {"design": data})
    assert v["lab"]["nearest_changes"][0]["value_needed"] == mu["value_needed"]
    assert f"{mu['value_needed']:.3g}" in verdicts_html(v)

"""Tensions of Sec. 5: the band-loop walk against the paper's closed forms and against
invariants (constant total elongation, Newton's law across the motor)."""

import dataclasses

import casadi as ca
import numpy as np
import pytest

from hoistcable.analysis.studies.tension_study import tension_study
from hoistcable.planning.catalog import named_profile
from hoistcable.symbolic.config import case_from_mapping
from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.parameters import Counterweight
from hoistcable.symbolic.tension import BandLoopTensions, prototype_tensions, top_of_car_tension
from tests.test_parameters import with_value

LENGTHS = np.linspace(0.31, 2.51, 23)
ACCELERATIONS = np.array([-25.44, -3.0, 0.0, 7.5, 25.44])


@pytest.fixture(scope="module")
def loop(case):
    return BandLoopTensions(case.model)


def elongation_EA(loop, l, tensions):
    """EA x elongation of the straight segments for given end tensions (Eqs. 23-24)."""
    return sum(
        0.5 * (tensions[up] + tensions[down]) * n for up, down, n in loop.segment_ends(l).values()
    )


def test_walk_matches_printed_eq21(loop):
    np.testing.assert_allclose(
        loop.top_of_car_constant_velocity(LENGTHS), loop.eq21_top_of_car(LENGTHS), rtol=1e-13
    )


def test_walk_matches_eq33(loop):
    for a in ACCELERATIONS:
        np.testing.assert_allclose(
            loop.increments(LENGTHS, a)[7],
            loop.eq33_motor_inlet_increment(LENGTHS, a),
            rtol=1e-13,
            atol=1e-13,
        )


def test_increments_follow_eq34(case, loop):
    # Eq. (34) written out from ΔT7, independently of the walk.
    e, b = case.model.elevator, case.model.band_loop
    rho, m, m_l, a = e.linear_density_kg_m, e.car_mass_kg, b.pulley_linear_inertia_kg, 25.44
    l = 1.3
    d = loop.increments(l, a)
    chain = {7: d[7]}
    chain[6] = chain[7] - rho * b.segment_l4_m * a
    chain[5] = chain[6] - m_l * a
    chain[4] = chain[5] - rho * b.segment_l3_m * a
    chain[3] = chain[4] - m_l * a
    chain[2] = chain[3] - rho * b.segment_l2_m * a
    chain[1] = chain[2]
    chain[0] = chain[1] - rho * l * a
    chain[13] = chain[0] - m * a
    chain[12] = chain[13] - rho * (b.car_side_total_m - l) * a
    chain[11] = chain[12] - m_l * a
    chain[10] = chain[11] - rho * b.segment_l6_m * a
    chain[9] = chain[10] - m_l * a
    chain[8] = chain[9] - rho * b.segment_l5_m * a
    for node, value in chain.items():
        assert d[node] == pytest.approx(value, rel=1e-12, abs=1e-12), node


def test_total_elongation_is_constant(loop):
    # The frame and pulleys are rigid: the loop's stretch is the same at every position and
    # acceleration (Sec. 5.2), the increments add no stretch (Eq. 26-29).
    EA = loop.loop.axial_stiffness_N
    for l in LENGTHS:
        for a in ACCELERATIONS:
            stretch = elongation_EA(loop, l, loop.tensions(l, a)) / EA
            assert stretch == pytest.approx(loop.total_elongation_m, rel=1e-12)


def test_newton_across_the_motor(case, loop):
    # The motor's extra pull accelerates everything in the loop: band, car, four pulleys.
    e, b = case.model.elevator, case.model.band_loop
    mass = (
        e.linear_density_kg_m * loop.total_length_m + e.car_mass_kg + 4 * b.pulley_linear_inertia_kg
    )
    for l in LENGTHS:
        v = loop.constant_velocity(l)
        T = loop.tensions(l, 10.0)
        assert (T[7] - T[8]) - (v[7] - v[8]) == pytest.approx(mass * 10.0, rel=1e-12)
        # Eq. (22) at constant velocity
        g, rho = e.gravity_m_s2, e.linear_density_kg_m
        eq22 = b.guide_friction_N + b.car_friction_N + 4 * b.pulley_friction_N - e.car_mass_kg * g
        eq22 += rho * (b.segment_l5_m - (b.car_side_total_m - l) - b.segment_l2_m - l) * g
        assert v[7] - v[8] == pytest.approx(eq22, rel=1e-12)


def test_strain_gauge_condition(case, loop):
    assert loop.top_of_car_constant_velocity(case.model.elevator.initial_length_m) == pytest.approx(
        144.0, rel=1e-14
    )


def test_tension_in_segment_is_linear(loop):
    T = loop.tensions(1.0, 5.0)
    assert loop.tension_in_segment("l", 0.0, 1.0, 5.0) == pytest.approx(T[0])
    assert loop.tension_in_segment("l", 1.0, 1.0, 5.0) == pytest.approx(T[1])
    assert loop.tension_in_segment("l", 0.5, 1.0, 5.0) == pytest.approx(0.5 * (T[0] + T[1]))
    with pytest.raises(ParameterError, match="segment"):
        loop.tension_in_segment("l9", 0.5, 1.0)


def test_prototype_paper_values(case):
    e = case.prototype.elevator
    acc = prototype_tensions(e, 171.0 - 0.2, 0.75)
    dec = prototype_tensions(e, 171.0 - 149.8, -0.75)
    assert acc["T0a"] == pytest.approx(7981, abs=0.5) and dec["T0a"] == pytest.approx(6847, abs=0.5)
    assert acc["T1a"] == pytest.approx(9793.67, abs=0.01) and dec["T1a"] == pytest.approx(
        7040, abs=0.5
    )


def test_prototype_counterweight_eq18(case):
    e = case.prototype.elevator
    cw = Counterweight(mass_kg=900.0, sheave_span_m=3.0, rope_length_at_start_m=25.0)
    l, a = 100.0, 0.6
    T = prototype_tensions(e, l, a, cw)
    l_cw = 25.0 + (171.0 - l)
    g, rho = e.gravity_m_s2, e.linear_density_kg_m
    # Eq. (18) with T0 = m_e g: here T0 = 7414 N, so the car term uses T0 / g.
    m_e = e.nominal_tension_N / g
    eq18 = (m_e - 900.0 + rho * (l - l_cw)) * g + (
        e.car_mass_kg + 900.0 + rho * (l + 3.0 + l_cw)
    ) * a
    assert T["T1a"] - T["T2a"] == pytest.approx(eq18, rel=1e-12)


@pytest.mark.parametrize("target", ["prototype", "model"])
def test_casadi_and_numeric_T0a_agree(case, target):
    system = case.target(target)
    l, ldd = ca.SX.sym("l"), ca.SX.sym("l_ddot")
    f = ca.Function("T0a", [l, ldd], [top_of_car_tension(system, l, ldd)])
    e = system.elevator
    for length in np.linspace(e.final_length_m, e.initial_length_m, 7):
        for acc in (-2.0 * e.max_acceleration_m_s2, 0.0, e.max_acceleration_m_s2):
            numeric = top_of_car_tension(system, length, -acc)
            assert float(f(length, -acc)) == pytest.approx(float(numeric), rel=1e-13)


def test_car_position_outside_the_range(loop):
    with pytest.raises(
        ParameterError, match=r"length_m = 2\.6: must be in \[l_end, l0\] = \[0\.31, 2\.51\] m"
    ):
        loop.tensions(2.6, 0.0)
    with pytest.raises(ParameterError, match=r"length_m = 0\.2"):
        loop.tensions(np.array([1.0, 0.2]), 0.0)


@pytest.mark.parametrize(
    ("key", "value", "match"),
    [
        ("model.band_loop.car_friction_N", -1.0, ">= 0"),
        ("model.band_loop.segment_l3_m", 0.0, "> 0"),
        ("model.band_loop.motor_wrap_angle_rad", 0.0, "2π"),
        ("model.band_loop.motor_wrap_angle_rad", 6.5, "2π"),
        ("model.band_loop.car_side_total_m", 2.5, "segment l7"),
    ],
)
def test_bad_loop_parameters(key, value, match):
    with pytest.raises(ParameterError, match=match) as info:
        case_from_mapping(with_value(key, value))
    assert info.value.key == key


def test_slip_warning(case):
    profile = named_profile(case, "quintic", "model")
    study = tension_study(case.model, profile, friction_coefficient=0.12)
    assert study.figures["peak_ratio_region"] == 2  # the start of region 2 (Sec. 5.2)
    assert len(study.warnings) == 1 and "band slip" in study.warnings[0]
    assert not tension_study(case.model, profile, friction_coefficient=0.2).warnings


def test_car_friction_hypothesis_reproduces_sec52(case):
    # The explanation in the reproduction table: with F_e = 6.2 N every printed figure of
    # Sec. 5.2 follows (to the paper's truncation). Tolerances: one unit of the last digit.
    loop = dataclasses.replace(case.model.band_loop, car_friction_N=6.2)
    system = dataclasses.replace(case.model, band_loop=loop)
    f = tension_study(system, named_profile(case, "quintic", "model")).figures
    assert f["top_of_car_constant_velocity_end_N"] == pytest.approx(141.4, abs=0.05)
    assert f["peak_ratio_T8_N"] == pytest.approx(123, abs=0.5)
    assert f["region4_top_of_car_N"][1] == pytest.approx(141.7, abs=0.05)
    assert 0.95 <= f["total_elongation_mm"] < 0.96
    assert 0.155 <= f["required_friction_coefficient"] <= 0.16

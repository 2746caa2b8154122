"""Physics checks of the cable simulation (Sec. 7)."""

import dataclasses

import casadi as ca
import numpy as np
import pytest

from hoistcable.analysis.comparison import compare_model_with_prototype, energy_error_percent
from hoistcable.planning.catalog import named_profile
from hoistcable.planning.motion import car_motion
from hoistcable.symbolic.frequencies import fixed_beam_frequencies, galerkin_frequencies
from hoistcable.symbolic.parameters import Case, Disturbance, System
from hoistcable.symbolic.scaling import Similarity, fully_scaled_design
from hoistcable.symbolic.simulation import SimulationError, simulate


def at_rest(length_m: float) -> ca.Function:
    t = ca.SX.sym("t")
    return ca.Function("motion", [t], [length_m + 0 * t, 0 * t, 0 * t])


def test_energy_is_conserved_without_motion_and_gravity(case):
    # v = a = 0 and g = 0: no energy enters or leaves; E stays constant.
    e = dataclasses.replace(case.prototype.elevator, gravity_m_s2=0.0)
    system = dataclasses.replace(case.prototype, elevator=e)
    l = e.initial_length_m
    period = 2 * l / np.sqrt(e.nominal_tension_N / e.linear_density_kg_m)  # fundamental
    result = simulate(system, at_rest(l), 30 * period, modes=12, intervals=300, rtol=1e-11)
    drift = np.max(np.abs(result.energy_J / result.energy_J[0] - 1))
    assert drift < 1e-8


def test_initial_energy_is_the_analytic_energy_of_the_quartic(case):
    # E(0) = ½ ∫ T y_x² + EI y_xx² dx for y = 16 y_max ξ² (1−ξ)², T = T0 + ρ e g (l − x), at
    # rest: polynomials, integrated exactly; the Galerkin projection converges to it.
    e, d = case.prototype.elevator, case.prototype.disturbance
    l, y = e.initial_length_m, d.amplitude_m
    xi = np.polynomial.Polynomial([0, 0, 1, -2, 1]) * 16 * y  # y(ξ)
    T = np.polynomial.Polynomial(
        [
            e.nominal_tension_N + e.linear_density_kg_m * e.gravity_m_s2 * l,
            -e.linear_density_kg_m * e.gravity_m_s2 * l,
        ]
    )
    dy, ddy = xi.deriv(), xi.deriv(2)
    integrand = 0.5 * (T * dy**2 / l + e.bending_stiffness_N_m2 * ddy**2 / l**3)
    exact = integrand.integ()(1.0) - integrand.integ()(0.0)
    errors = [
        simulate(case.prototype, at_rest(l), 0.01, modes=n, intervals=1).energy_J[0] / exact - 1
        for n in (20, 40)
    ]
    # the projection of Eq. (59) converges like n^-5 (measured 4.8): order > 4, and 1e-7 at 40
    assert np.log2(errors[0] / errors[1]) > 4.0
    assert abs(errors[1]) < 1e-7


def test_galerkin_frequencies_converge_to_the_fixed_beam(case):
    # At fixed length the n-mode model tends to the clamped beam of Eq. (A.2); the model
    # band resolves its bending boundary layer √(EI/T) = 9 mm, so the error falls fast:
    # measured order ≥ 3 between n = 20 and 40 (4.1 here), and the error is small.
    e = case.model.elevator
    args = (e.nominal_tension_N, e.linear_density_kg_m, e.bending_stiffness_N_m2, e.final_length_m)
    exact = fixed_beam_frequencies(*args, modes=5)
    errors = [np.max(np.abs(galerkin_frequencies(*args, n)[:5] / exact - 1)) for n in (10, 20, 40)]
    order = np.log2(errors[1] / errors[2])
    assert order > 3.0 and errors[2] < 3e-5
    # the prototype's boundary layer (√(EI/T)/l = 6.5e-4) is far below the resolution of
    # 40 modes: still converging, about first order
    p = case.prototype.elevator
    args = (p.nominal_tension_N, p.linear_density_kg_m, p.bending_stiffness_N_m2, p.final_length_m)
    exact = fixed_beam_frequencies(*args, modes=5)
    errors = [np.max(np.abs(galerkin_frequencies(*args, n)[:5] / exact - 1)) for n in (20, 40)]
    assert 0.9 < np.log2(errors[0] / errors[1]) < 2.0


def test_energy_grows_during_retraction(case):
    # Sec. 7: "the energies of vibration increase in general during retraction"
    profile = named_profile(case, "quintic", "prototype")
    result = simulate(case.prototype, car_motion(profile, 171.0), 38.0, modes=10, intervals=200)
    assert result.energy_J[-1] > 5 * result.energy_J[0]


def test_a_fully_scaled_model_predicts_the_prototype_exactly(case):
    # With every pi group matched (Eqs. 11-13, upright, T0a = T0 + m_e a as the prototype),
    # Eq. (6) says Π1m = Π1p: the converted response equals the prototype's, so ε → 0.
    p = case.prototype
    m = fully_scaled_design(p, linear_density_kg_m=0.0392, bending_stiffness_N_m2=0.012)
    s = Similarity.between(p, m)
    disturbance = Disturbance(
        amplitude_m=s.to_model("length", p.disturbance.amplitude_m),
        particle_offset_m=s.to_model("length", p.disturbance.particle_offset_m),
    )
    model = System(name="model", elevator=m, disturbance=disturbance)
    scaled = Case(name="fully scaled", prototype=p, model=model)
    from hoistcable.planning.quintic import quintic_for

    comparison = compare_model_with_prototype(
        scaled,
        modes=10,
        intervals=200,
        prototype_profile=quintic_for(p.elevator),
        model_profile=quintic_for(m),
        rtol=1e-10,
    )
    assert comparison.energy_error_percent < 1e-5
    np.testing.assert_allclose(
        comparison.predicted["particle_displacement_m"],
        comparison.prototype.particle_displacement_m,
        atol=1e-9,
    )


def test_paper_case_energy_error(case):
    # ε of Eq. (64) at the paper's n = 30: our value is 9.70 % (paper 9.2 %, reached at
    # n = 60-100; see the reproduction table). A regression bound of ±0.05 %.
    comparison = compare_model_with_prototype(case, modes=30)
    assert comparison.energy_error_percent == pytest.approx(9.698, abs=0.05)
    assert energy_error_percent(comparison.prototype.energy_J, comparison.prototype.energy_J) == 0.0


def test_cvodes_failure_is_a_clear_error(case):
    profile = named_profile(case, "quintic", "prototype")
    with pytest.raises(SimulationError, match="CVODES failed for the prototype at n = 10"):
        simulate(
            case.prototype, car_motion(profile, 171.0), 38.0, modes=10, intervals=2, max_num_steps=5
        )


def test_field_and_particle_agree(case):
    profile = named_profile(case, "quintic", "prototype")
    r = simulate(case.prototype, car_motion(profile, 171.0), 38.0, modes=10, intervals=50)
    xi_particle = 1 - 14.18 / r.length_m
    at_particle = np.array([r.field(np.array([x]))[k, 0] for k, x in enumerate(xi_particle)])
    np.testing.assert_allclose(at_particle, r.particle_displacement_m, rtol=1e-12, atol=1e-15)
    # the initial shape is reproduced by the projection (Eq. 59) at mid-span
    assert r.field(np.array([0.5]))[0, 0] == pytest.approx(0.068, rel=1e-4)

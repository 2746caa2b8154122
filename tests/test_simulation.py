"""Physics checks of the cable simulation (Sec. 7)."""

import dataclasses

import casadi as ca
import numpy as np
import pytest

from hoistcable.analysis.studies.comparison import (
    compare_model_with_prototype,
    energy_error_percent,
)
from hoistcable.planning.catalog import named_profile
from hoistcable.planning.motion import car_motion
from hoistcable.symbolic import ParameterError
from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.frequencies import fixed_beam_frequencies
from hoistcable.symbolic.integrators import FAILED, METHODS, NOT_FINITE, REACHED_END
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
    # At fixed length the n-mode model (clamped basis, uniform T = T0, no gravity) tends to
    # the clamped beam of Eq. (A.2). These are measured rates of these n, not laws: the
    # model band resolves its bending boundary layer √(EI/T) = 9 mm, so its error falls
    # fast (measured order 4.1 between n = 20 and 40; asserted > 3, and the error small)
    def errors(system, sizes):
        e = system.elevator
        T, l = e.nominal_tension_N, e.final_length_m
        args = (T, e.linear_density_kg_m, e.bending_stiffness_N_m2, l)
        exact = fixed_beam_frequencies(*args, modes=5)
        return [
            np.max(
                np.abs(CableModel(system, n).frozen_frequencies_Hz(l, tension_N=T)[:5] / exact - 1)
            )
            for n in sizes
        ]

    model = errors(case.model, (10, 20, 40))
    assert np.log2(model[1] / model[2]) > 3.0 and model[2] < 3e-5
    # the prototype's boundary layer (√(EI/T)/l = 6.5e-4) is far below the resolution of
    # 40 modes: still converging, about first order (measured 1.12; asserted in (0.9, 2))
    prototype = errors(case.prototype, (20, 40))
    assert 0.9 < np.log2(prototype[0] / prototype[1]) < 2.0


def test_energy_grows_during_retraction(case):
    # Sec. 7 finds that "the energies of vibration increase in general during retraction": a
    # trend, not a law (dE/dt = −½ EI l̇ y_xx(0)² + ½ ∫ [Ṫ0a − ρ l⃛ (l − x)] y_x² dx, the
    # module docstring of symbolic/cable.py: the sheave's term feeds energy in while the
    # cable shortens, the tension's work has either sign). Measured on the paper's quintic
    # trip at n = 10: E(T)/E(0) = 7.69; asserted > 5 on this trip only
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


def test_a_cvodes_failure_is_a_value_and_raises_where_asked(case):
    # the same trip fails with 5 CVODES steps per output interval and succeeds with the
    # default: success is the outcome of the run, not a constant
    motion = car_motion(named_profile(case, "quintic", "prototype"), 171.0)
    run = {"modes": 10, "intervals": 2}
    failed = simulate(case.prototype, motion, 38.0, max_num_steps=5, **run)
    assert not failed.success and failed.status == FAILED
    assert failed.message.startswith(
        "CVODES (Adams) failed for the prototype at n = 10: CV_TOO_MUCH_WORK"
    )
    # what was computed: the start and the inputs on the grid; nothing after the start
    assert np.all(np.isfinite(failed.q[0])) and np.all(np.isnan(failed.q[1:]))
    assert np.all(np.isfinite(failed.length_m)) and np.isfinite(failed.energy_J[0])
    with pytest.raises(SimulationError, match="CV_TOO_MUCH_WORK") as raised:
        failed.raise_for_status()
    assert raised.value.result is failed
    with pytest.raises(SimulationError, match=r"CVODES \(Adams\) failed for the prototype"):
        simulate(case.prototype, motion, 38.0, max_num_steps=5, check=True, **run)
    done = simulate(case.prototype, motion, 38.0, check=True, **run)
    assert done.success and done.status == REACHED_END
    assert done.message == "CVODES (Adams) reached the end of the grid"
    assert done.raise_for_status() is done and np.all(np.isfinite(done.q))


def _compressed_string(case: Case, tension_N: float) -> CableModel:
    """One sine mode of a horizontal string (g = 0, EI = 0, ρ = 1 kg/m) at uniform T."""
    p = case.prototype
    e = dataclasses.replace(
        p.elevator,
        initial_length_m=2.0,
        final_length_m=0.5,
        linear_density_kg_m=1.0,
        gravity_m_s2=0.0,
    )
    d = dataclasses.replace(p.disturbance, particle_offset_m=0.01)
    system = dataclasses.replace(p, elevator=e, disturbance=d)
    return CableModel(
        system, 1, "sine", tension="constant", tension_N=tension_N, bending_stiffness_N_m2=0.0
    )


def test_a_diverging_gauss_run_says_from_when_and_keeps_what_it_computed(case):
    # a string of length 1 m under compression T = −1 N: q̈ = π² q, so the one sine mode
    # started at rest from a sin(πξ) grows as q(0) cosh(πt) until the floats overflow near
    # t = 227 s (q(0) e^(πt)/2 reaches 1e307)
    model = _compressed_string(case, -1.0)
    t = ca.SX.sym("t")
    motion = ca.Function("motion", [t], [1.0 + 0 * t, 0 * t, 0 * t])
    a = 0.01

    def run(end_s: float):  # one output a second, steps of 0.01 s
        start = {"initial_displacement": lambda xi: a * np.sin(np.pi * xi)}
        return simulate(
            model, motion, end_s, intervals=int(end_s), method="gauss", step_s=0.01, **start
        )

    result = run(300.0)
    assert not result.success and result.status == NOT_FINITE
    finite = np.all(np.isfinite(np.hstack([result.q, result.q_dot])), axis=1)
    first = int(np.argmin(finite))
    assert np.all(finite[:first]) and not np.any(finite[first:])
    assert result.message == (
        f"the Gauss method: the {model.name} solution is not finite from t = "
        f"{result.time_s[first]:.6g} s"
    )
    # it stopped at the overflow: within one interval's growth (e^π = 23) and the step's
    # products (π² q) of the largest float, so above 1e-4 of it (measured 4.4e-3)
    assert result.q[first - 1, 0] > 1e-4 * np.finfo(float).max
    q0 = a / np.sqrt(2)  # ∫ √2 sin(πξ) a sin(πξ) dξ
    t_ok = result.time_s[:first]
    # what it computed is the exact growth: the Gauss method's error for a real exponent
    # z = π h is z⁵/720 a step, 9.6e-7 relative over 227 s at h = 0.01 s (measured 9.6e-7)
    np.testing.assert_allclose(result.q[:first, 0], q0 * np.cosh(np.pi * t_ok), rtol=2e-6)
    # stopped at 150 s the states are finite (q about 1e200) but the energy, of order q²,
    # overflows from about 115 s: not a success either
    short = run(150.0)
    assert np.all(np.isfinite(short.q)) and not short.success and short.status == NOT_FINITE
    late = int(np.argmin(np.isfinite(short.energy_J)))
    assert 110 < short.time_s[late] < 120
    assert short.message == (
        "the Gauss method reached the end of the grid, but its energy or the particle's "
        f"motion is not finite from t = {short.time_s[late]:.6g} s"
    )


def test_a_right_hand_side_or_option_a_method_cannot_take_is_refused(case):
    motion = car_motion(
        named_profile(case, "quintic", "model"), case.model.elevator.initial_length_m
    )
    t = ca.SX.sym("t")
    still = ca.Function("ends", [t], [ca.DM.zeros(6) + 0 * t])
    damped = CableModel(case.model, 4, damping_ratio=0.01)
    short = {"intervals": 4}
    with pytest.raises(ParameterError, match=r"backend = 'native'.*moving ends.*mx or jit"):
        simulate(case.model, motion, 0.1, modes=4, ends=still, backend="native", **short)
    with pytest.raises(ParameterError, match=r"backend = 'native'.*undamped"):
        simulate(damped, motion, 0.1, backend="native", **short)
    with pytest.raises(
        ParameterError, match=r"backend = 'mx'.*not an option of the Gauss method.*adams, bdf"
    ):
        simulate(case.model, motion, 0.1, modes=4, method="gauss", backend="mx", **short)
    with pytest.raises(ParameterError, match=r"step_s = 0.001.*not an option of CVODES"):
        simulate(case.model, motion, 0.1, modes=4, method="adams", step_s=1e-3, **short)
    with pytest.raises(ParameterError, match=r"method = 'rk4'.*adams, bdf, reduced, magnus, gauss"):
        simulate(case.model, motion, 0.1, modes=4, method="rk4", **short)
    # left to the method, the right-hand side is the first that can run the model, and the
    # result names it
    assert simulate(case.model, motion, 0.1, modes=4, **short).stats["backend"] == "native"
    swayed = simulate(case.model, motion, 0.1, modes=4, ends=still, **short)
    assert swayed.stats["backend"] == "mx" and swayed.success
    assert simulate(damped, motion, 0.1, **short).stats["backend"] == "mx"


def test_every_method_takes_what_it_says(case):
    # each registered method runs the moving ends and the damping it declares, and says so
    motion = car_motion(
        named_profile(case, "quintic", "model"), case.model.elevator.initial_length_m
    )
    t = ca.SX.sym("t")
    still = ca.Function("ends", [t], [ca.DM.zeros(6) + 0 * t])
    for name, method in METHODS.items():
        model = CableModel(case.model, 4, damping_ratio=0.01 if method.damping else 0.0)
        ends = still if method.ends else None
        r = simulate(model, motion, 0.1, intervals=4, method=name, ends=ends)
        assert r.success and r.stats["method"] == name
        assert r.message == f"{method.label} reached the end of the grid"
        assert ("backend" in r.stats) == bool(method.backends)


def test_field_and_particle_agree(case):
    profile = named_profile(case, "quintic", "prototype")
    r = simulate(case.prototype, car_motion(profile, 171.0), 38.0, modes=10, intervals=50)
    xi_particle = 1 - 14.18 / r.length_m
    at_particle = np.array([r.field(np.array([x]))[k, 0] for k, x in enumerate(xi_particle)])
    np.testing.assert_allclose(at_particle, r.particle_displacement_m, rtol=1e-12, atol=1e-15)
    # the initial shape is reproduced by the projection (Eq. 59) at mid-span
    assert r.field(np.array([0.5]))[0, 0] == pytest.approx(0.068, rel=1e-4)

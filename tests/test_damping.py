"""Modal damping ζ of the cable model: one operator, C(l) = 2ζ K(l)^(1/2) acting on the
dynamic part q − q_ps, in the time domain (symbolic/cable.py) and in the frequency-domain
steady state (symbolic/sway.py)."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from hoistcable.symbolic import ParameterError, paper_case
from hoistcable.symbolic.cable import CableModel, shift_functions
from hoistcable.symbolic.simulation import simulate
from hoistcable.symbolic.sway import RopeSway

CASE = paper_case()


def _frozen(length_m: float) -> ca.Function:
    t = ca.SX.sym("t")
    return ca.Function("motion", [t], [length_m + 0 * t, 0 * t, 0 * t])


def _harmonic_ends(a: float, ratio: float, omega: float) -> ca.Function:
    """u_top = a cos ωt, u_car = ratio u_top and their rates."""
    t = ca.SX.sym("t")
    u, v = a * ca.cos(omega * t), -a * omega * ca.sin(omega * t)
    rows = [u, v, -(omega**2) * u]
    return ca.Function("ends", [t], [ca.vertcat(*rows, *(ratio * r for r in rows))])


@pytest.mark.parametrize(("basis", "modes"), [("layered", 22), ("clamped", 20)])
def test_free_decay_has_the_logarithmic_decrement_of_zeta(basis, modes):
    # started in the first mode of K at rest with zero velocity, its coordinate is the
    # damped oscillator η0 e^(−ζωt)(cos ω_d t + ζ/√(1−ζ²) sin ω_d t): at multiples of
    # T_d = 2π/ω_d, ln(η(kT_d)/η((k+1)T_d)) = 2πζ/√(1−ζ²). Measured within 2e-8 (layered,
    # Gauss method) and 7e-8 (clamped, CVODES) of it; tolerance 1e-6 (the Chebyshev fit of
    # C(l) is good to 2.4e-7, the integrators to about 1e-7)
    zeta, length = 0.02, 60.0
    model = CableModel(CASE.prototype, modes, basis, damping_ratio=zeta)
    lam, V = np.linalg.eigh(model.rest_stiffness(length))
    period = 2 * np.pi / np.sqrt(lam[0] * (1 - zeta**2))
    first = V[:, 0] * 0.1

    def shape(xi):
        return model.basis.evaluate(xi, 0) @ first / np.sqrt(length)

    cycles, per = 10, 20
    result = simulate(
        model, _frozen(length), cycles * period, intervals=cycles * per, initial_displacement=shape
    )
    eta = (result.q @ V[:, 0])[::per]
    decrement = np.log(eta[:-1] / eta[1:])
    np.testing.assert_allclose(decrement, 2 * np.pi * zeta / np.sqrt(1 - zeta**2), rtol=1e-6)


def test_harmonic_steady_state_of_the_time_domain_is_the_frequency_domains():
    # the prototype's rope at l = 100 m (f1 = 0.443 Hz) under u_top = a cos ωt at 0.95 ω1,
    # u_car = 0.4 u_top, ζ = 0.05 (amplification 6.5). Started on the frequency-domain
    # steady state, the time domain stays on it for 4 decay times 1/(ζ ω1): measured 1e-7
    # of the peak; tolerance 1e-6. The steady state of damping q̇ alone (not q̇ − q̇_ps)
    # differs by 1.4e-3 of the peak: the test tells the two operators apart.
    zeta, length, a, ratio = 0.05, 100.0, 0.05, 0.4
    model = CableModel(CASE.prototype, 22, "layered", damping_ratio=zeta)
    omega = 0.95 * 2 * np.pi * model.frozen_frequencies_Hz(length)[0]
    rope = RopeSway(model)
    Q = rope.remainder(length, omega, a, ratio * a, zeta)[0]
    psi = model.basis.evaluate

    def field(xi, coefficients, top):
        ends = shift_functions(xi) @ np.array([top, ratio * top])
        return ends + psi(xi, 0) @ coefficients / np.sqrt(length)

    end = 4 / (zeta * omega / 0.95)
    result = simulate(
        model,
        _frozen(length),
        end,
        intervals=200,
        initial_displacement=lambda xi: field(xi, Q.real, a).real,
        initial_velocity=lambda xi: field(xi, (1j * omega * Q).real, 0.0).real,
        ends=_harmonic_ends(a, ratio, omega),
        method="gauss",  # the model itself: the reduced one keeps the lowest modes only
    )
    xi = np.linspace(0, 1, 51)
    Y = field(xi, Q, a).astype(complex)
    want = (Y[None, :] * np.exp(1j * omega * result.time_s)[:, None]).real
    assert np.max(np.abs(result.field(xi) - want)) < 1e-6 * np.max(np.abs(Y))
    # the other operator, for the record of what the test can tell apart
    K, C = rope.stiffness(length), model.damping_matrix(length)
    p = rope.projections
    P = (ratio - 1) * a * rope._tension_forcing(length) - omega**2 * np.sqrt(length) * a * (
        p.m0 + ratio * p.m1
    )
    plain = np.linalg.solve(K - omega**2 * np.eye(model.n) + 1j * omega * C, -P)
    assert np.max(np.abs(field(xi, plain, a) - Y)) > 1e-3 * np.max(np.abs(Y))


def test_pseudo_static_remainder_is_the_frequency_domains():
    # g(l) from the strong-form projections of the moving-end force (Q0, Q1, R) against
    # −K⁻¹ P_K of the weak form (∫ T ψ_k' h1', by parts): equal to rounding (measured 5e-13)
    model = CableModel(CASE.prototype, 22, "layered")
    rope = RopeSway(model)
    for length in (21.0, 80.0, 171.0):
        g = model.pseudo_static_remainder(length)
        weak = -np.linalg.solve(rope.stiffness(length), rope._tension_forcing(length))
        np.testing.assert_allclose(g, weak, rtol=0, atol=1e-10 * np.abs(g).max())


def test_damping_fit_is_the_exact_matrix_between_its_nodes():
    # the CasADi expression of C(l) against the eigendecomposition at lengths off the
    # fit's nodes: the fit's own measured error (2.4e-7) bounds it, tolerance 1e-6
    model = CableModel(CASE.prototype, 22, "layered", damping_ratio=0.03)
    l = ca.MX.sym("l")
    C_of = ca.Function("C", [l], [model.damping_terms(l)[0]])
    assert model.damping_fit["error"] < 1e-6
    for length in (21.0, 57.3, 123.4, 171.0):
        exact = model.damping_matrix(length)
        fitted = np.asarray(C_of(length))
        assert np.abs(fitted - exact).max() < 1e-6 * np.abs(exact).max()


def test_zero_damping_is_the_undamped_model_to_the_bit():
    # ζ = 0 adds no term: the paper's model, bit for bit, on the paper's quintic trip
    from hoistcable.planning.catalog import named_profile
    from hoistcable.planning.motion import car_motion

    profile = named_profile(CASE, "quintic", "prototype")
    motion = car_motion(profile, CASE.prototype.elevator.initial_length_m)
    plain = simulate(CableModel(CASE.prototype, 18, "layered"), motion, 10.0, intervals=50)
    zero = simulate(
        CableModel(CASE.prototype, 18, "layered", damping_ratio=0.0), motion, 10.0, intervals=50
    )
    damped = simulate(
        CableModel(CASE.prototype, 18, "layered", damping_ratio=0.01), motion, 10.0, intervals=50
    )
    assert np.array_equal(plain.q, zero.q) and np.array_equal(plain.energy_J, zero.energy_J)
    # and a damped model is not: it loses energy the undamped one keeps
    assert damped.energy_J[-1] < plain.energy_J[-1]


def test_damping_ratio_is_checked():
    for bad in (-0.1, 1.0, float("nan")):
        with pytest.raises(ParameterError, match="damping_ratio"):
            CableModel(CASE.prototype, 8, "clamped", damping_ratio=bad)

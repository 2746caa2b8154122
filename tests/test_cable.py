"""The cable model against exact solutions and invariants: the constant-speed string, the
frozen-length frequencies of the clamped tensioned beam (Appendix A) and the energy."""

from __future__ import annotations

import dataclasses
import functools

import casadi as ca
import numpy as np
import pytest

from hoistcable.symbolic import paper_case
from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.frequencies import fixed_beam_frequencies
from hoistcable.symbolic.galerkin import modal_ode
from hoistcable.symbolic.simulation import simulate
from hoistcable.symbolic.tension import top_of_car_tension

CASE = paper_case()


def _string_system(length_m: float):
    """A horizontal cable (g = 0) of ρ = 1 kg/m, observed 1 % of its length from the car."""
    e = dataclasses.replace(
        CASE.prototype.elevator,
        initial_length_m=length_m,
        final_length_m=length_m / 4,
        linear_density_kg_m=1.0,
        gravity_m_s2=0.0,
    )
    d = dataclasses.replace(CASE.prototype.disturbance, particle_offset_m=length_m / 100)
    return dataclasses.replace(CASE.prototype, elevator=e, disturbance=d)


def _exact_string(n: int, c: float, v: float, L0: float):
    """y_n(x, t) and its local rate y_t for y_tt + 2v y_xt + (v² − c²) y_xx = 0 on
    0 < x < L0 + v t, y = 0 at both ends (s = L − x, A = c L/|v|, κ = (c+|v|)/(c−|v|))."""
    k = 2 * np.pi * n / np.log((c + abs(v)) / (c - abs(v)))
    sign = np.sign(v)

    def y(x, t):
        L = L0 + v * t
        s, A = L - x, c * L / abs(v)
        return np.cos(k * np.log(A + s)) - np.cos(k * np.log(A - s))

    def y_t(x, t):
        L = L0 + v * t
        s, A = L - x, c * L / abs(v)
        return -k * np.sin(k * np.log(A + s)) * (c * sign + v) / (A + s) + k * np.sin(
            k * np.log(A - s)
        ) * (c * sign - v) / (A - s)

    return y, y_t


def string_error(speed_ratio: float, mode: int, **options) -> float:
    """The largest error of the simulated constant-speed string against the exact y_n,
    relative to its amplitude: c = 1 m/s (T = ρ = 1), 48 sine functions, the length
    changing by a factor 3 (growing or shrinking); ``options`` go to simulate."""
    c, L0 = 1.0, 1.0
    v = speed_ratio * c
    L_end = 3 * L0 if v > 0 else L0 / 3
    system = _string_system(max(L0, L_end))
    model = CableModel(
        system, 48, "sine", tension="constant", tension_N=1.0, bending_stiffness_N_m2=0.0
    )
    t = ca.SX.sym("t")
    motion = ca.Function("motion", [t], [L0 + v * t, v + 0 * t, 0 * t])
    y, y_t = _exact_string(mode, c, v, L0)
    result = simulate(
        model,
        motion,
        (L_end - L0) / v,
        intervals=200,
        initial_displacement=lambda xi: y(xi * L0, 0.0),
        initial_velocity=lambda xi: y_t(xi * L0, 0.0),
        rtol=1e-10,
        check=True,
        **options,
    )
    xi = np.linspace(0, 1, 101)
    got = result.field(xi)
    want = y(xi[None, :] * result.length_m[:, None], result.time_s[:, None])
    return float(np.max(np.abs(got - want)) / np.max(np.abs(want)))


@pytest.mark.parametrize("speed_ratio", [0.1, 0.3, -0.1, -0.3])
@pytest.mark.parametrize("mode", [1, 3])
def test_constant_speed_string_matches_the_exact_solution(speed_ratio, mode):
    # The sine series of y_n converges like i^-3 (y_xx ≠ 0 at the moving end), so 48
    # terms leave about 1e-4 of the amplitude (2 everywhere); 5e-3 allows for the
    # steepening of mode 3 at the short end of a shrinking run.
    assert string_error(speed_ratio, mode, backend="mx") < 5e-3


@pytest.mark.parametrize("target", ["prototype", "model"])
def test_layered_basis_gives_the_clamped_beam_frequencies(target):
    # Appendix A, Eq. (A.2): uniform T = T0, no gravity; the first five modes to 1e-6 at
    # l0 and l_end (the goal of a converged basis), with 26 functions.
    system = CASE.target(target)
    e = system.elevator
    model = CableModel(system, 26, "layered")
    for length in (e.initial_length_m, e.final_length_m):
        got = model.frozen_frequencies_Hz(length, tension_N=e.nominal_tension_N)[:5]
        exact = fixed_beam_frequencies(
            e.nominal_tension_N, e.linear_density_kg_m, e.bending_stiffness_N_m2, length, 5
        )
        assert np.max(np.abs(got / exact - 1)) < 1e-6


def test_layered_basis_stays_orthonormal_and_converges_monotonically():
    # The model takes the mass matrix as the identity, so the basis must be orthonormal
    # (measured below 1e-9 from n = 12 to 52 on both targets; 1e-8 allows 10x; the Gram
    # eigenvector orthonormalisation left up to 7e-4). With the orthonormality, the five
    # frequencies' largest error over l0 and l_end cannot grow with n within a width count
    # (nested spans, Rayleigh-Ritz; the rule has 4 widths at n = 26-34): measured 6.2e-8,
    # 6.2e-8, 6.0e-8 on the prototype; 1.1 allows the round-off at that level.
    system = CASE.prototype
    e = system.elevator
    worst = []
    for n in (26, 30, 34):
        model = CableModel(system, n, "layered")
        b = model.basis
        psi = b.evaluate(b.nodes, 0)
        gram = psi.T @ (b.weights[:, None] * psi)
        assert np.max(np.abs(gram - np.eye(n))) < 1e-8
        errors = []
        for length in (e.initial_length_m, e.final_length_m):
            got = model.frozen_frequencies_Hz(length, tension_N=e.nominal_tension_N)[:5]
            exact = fixed_beam_frequencies(
                e.nominal_tension_N, e.linear_density_kg_m, e.bending_stiffness_N_m2, length, 5
            )
            errors.append(np.max(np.abs(got / exact - 1)))
        worst.append(max(errors))
    assert worst[2] <= 1.1 * worst[1] <= 1.21 * worst[0] and worst[2] < 1e-7


def test_clamped_basis_converges_slowly_for_the_string_like_prototype():
    # the reason for the layered basis: 30 clamped modes are still high at l_end (measured
    # 0.84 %; asserted between 0.5 % and 1.2 %)
    e = CASE.prototype.elevator
    got = CableModel(CASE.prototype, 30).frozen_frequencies_Hz(
        e.final_length_m, tension_N=e.nominal_tension_N
    )[0]
    exact = fixed_beam_frequencies(
        e.nominal_tension_N, e.linear_density_kg_m, e.bending_stiffness_N_m2, e.final_length_m, 1
    )[0]
    assert 5e-3 < got / exact - 1 < 1.2e-2


def test_clamped_model_equals_the_galerkin_equations():
    # the model's right-hand side against the independent transcription of Eq. (58)
    system = CASE.prototype
    e = system.elevator
    model = CableModel(system, 12)
    x = np.random.default_rng(1).normal(size=24)
    motion = [100.0, -3.0, 0.5]
    p = [e.linear_density_kg_m, e.bending_stiffness_N_m2, e.gravity_m_s2, e.gravity_sign]
    want = modal_ode(12)(x, *motion, top_of_car_tension(system, motion[0], motion[2]), p)
    got = model.rhs(x, motion)
    assert float(ca.norm_inf(got - want)) < 1e-12 * float(ca.norm_inf(want))


@pytest.mark.parametrize("basis", ["clamped", "layered"])
def test_energy_is_constant_while_the_car_stands_still(basis):
    # CVODES at rtol 1e-12 for both bases (Adams; the layered one is stiff but short here)
    system = CASE.prototype
    t = ca.SX.sym("t")
    motion = ca.Function("motion", [t], [80.0 + 0 * t, 0 * t, 0 * t])
    result = simulate(
        system, motion, 5.0, modes=16, basis=basis, rtol=1e-12, intervals=50, method="adams"
    )
    E = result.energy_J
    assert np.max(np.abs(E / E[0] - 1)) < 1e-9  # rtol 1e-12 over about 30 periods


def test_gauss_method_agrees_with_cvodes():
    # two independent integrators of the same 10-mode clamped model on the paper's trip:
    # CVODES Adams at rtol 1e-10 and the fixed-step Gauss method at a tenth of its default
    # step (its error there is below 1e-6 of the amplitude, order 3-4 in h)
    from hoistcable.planning.catalog import named_profile
    from hoistcable.planning.motion import car_motion
    from hoistcable.symbolic.simulation import gauss_step_s

    system = CASE.prototype
    profile = named_profile(CASE, "quintic", "prototype")
    motion = car_motion(profile, system.elevator.initial_length_m)
    model = CableModel(system, 10)
    cvodes = simulate(model, motion, profile.end_time_s, intervals=200, rtol=1e-10)
    h = gauss_step_s(model, system.elevator.final_length_m) / 10
    gauss = simulate(model, motion, profile.end_time_s, intervals=200, method="gauss", step_s=h)
    y = cvodes.particle_displacement_m
    assert np.max(np.abs(gauss.particle_displacement_m - y)) < 1e-5 * np.max(np.abs(y))
    assert np.max(np.abs(gauss.energy_J / cvodes.energy_J - 1)) < 1e-6


def test_gauss_method_keeps_the_energy_of_the_stiff_layered_model_at_rest():
    # the two-stage Gauss method conserves quadratic invariants of a constant linear
    # system exactly: the layered model's energy at rest stays constant to round-off
    # although its boundary-layer modes are far too fast for the step
    system = CASE.prototype
    t = ca.SX.sym("t")
    motion = ca.Function("motion", [t], [60.0 + 0 * t, 0 * t, 0 * t])
    result = simulate(system, motion, 10.0, modes=18, basis="layered", intervals=20, method="gauss")
    assert result.stats["step_s"] * 2 * np.pi * 1e4 > 10  # the stiff modes are not resolved
    assert np.max(np.abs(result.energy_J / result.energy_J[0] - 1)) < 1e-9


def test_exported_layered_model_is_the_simulators():
    from hoistcable.symbolic.export import export_functions, theta_of

    system = CASE.prototype
    model = CableModel(system, 18, "layered")
    x = np.random.default_rng(4).normal(size=36)
    motion = [120.0, -4.0, 0.3]
    got = export_functions(system, 18, basis="layered")["ode"](x, *motion, theta_of(system))
    want = model.rhs(x, motion)
    assert float(ca.norm_inf(got - want)) < 1e-12 * float(ca.norm_inf(want))


def test_clamped_basis_converges_at_first_order_for_the_string_like_prototype():
    # the fundamental's relative error at l_end against Eq. (A.2) falls like n^-p with a
    # measured p of 1.10 (n = 25 -> 50) and 1.34 (50 -> 100): slow, algebraic convergence
    # while the clamped functions' layers (width 1/(κ_i π), 3e-3 at n = 100) are wider than
    # the cable's (ε = 6.5e-4); p rises towards that crossover near n = 1/(π ε) = 490. The
    # rise over these three n is the measured trend, asserted as measured, not a law
    e = CASE.prototype.elevator
    exact = fixed_beam_frequencies(
        e.nominal_tension_N, e.linear_density_kg_m, e.bending_stiffness_N_m2, e.final_length_m, 1
    )[0]
    sizes = (25, 50, 100)
    err = [
        CableModel(CASE.prototype, n).frozen_frequencies_Hz(
            e.final_length_m, tension_N=e.nominal_tension_N
        )[0]
        / exact
        - 1
        for n in sizes
    ]
    orders = [np.log(err[k] / err[k + 1]) / np.log(sizes[k + 1] / sizes[k]) for k in range(2)]
    assert 1.0 < orders[0] < orders[1] < 1.6, orders


@pytest.mark.slow
def test_energy_change_equals_the_work_fed_in_at_the_sheave():
    # constant speed and constant tension: dE/dt = −½ EI l̇ y_xx(0, t)² (module docstring
    # of symbolic/cable.py), integrated over the run: E(T) − E(0) = ∫ P dt. The band's
    # bending makes the term large; y_xx at the wall converges slowly in n (the layer is
    # resolved by the layered basis only), so the balance closes as n grows: measured 1.4 %
    # at n = 26, 0.7 % at 34, 0.06 % at 44 (the clamped basis misses y_xx(0) by 2-4x). The
    # fall from 26 to 34 is that measured trend, not a law of the basis
    system = CASE.model
    speed = -2.0
    t = ca.SX.sym("t")
    motion = ca.Function("motion", [t], [2.5 + speed * t, speed + 0 * t, 0 * t])
    errors = []
    for n in (26, 34):
        model = CableModel(system, n, "layered", tension="constant", tension_N=144.0)
        r = simulate(model, motion, 0.5, intervals=2000, method="gauss", step_s=5e-5)
        curvature = model.curvature_at_sheave(r.q, r.length_m)
        power = -0.5 * model.bending_stiffness_N_m2 * speed * curvature**2
        work = np.trapezoid(power, r.time_s)
        errors.append(abs(r.energy_J[-1] - r.energy_J[0] - work) / work)
    assert errors[1] < errors[0] < 0.03
    assert errors[1] < 0.012


def test_legendre_basis_gives_the_bands_frequencies():
    # an independent family (clamped polynomials): the band's first five frequencies to
    # 1e-6 at l0 and l_end from 40 functions (measured 3e-8 and 8e-12)
    system = CASE.model
    e = system.elevator
    model = CableModel(system, 40, "legendre")
    for length in (e.initial_length_m, e.final_length_m):
        got = model.frozen_frequencies_Hz(length, tension_N=e.nominal_tension_N)[:5]
        exact = fixed_beam_frequencies(
            e.nominal_tension_N, e.linear_density_kg_m, e.bending_stiffness_N_m2, length, 5
        )
        assert np.max(np.abs(got / exact - 1)) < 1e-6


def _moving_string_system():
    return _string_system(2.0)


@pytest.mark.parametrize("method", ["gauss", "adams"])
def test_tilted_string_stays_straight_while_the_car_end_moves(method):
    # y = a x solves the string with g = 0 for any l(t): D²y/Dt² = l̈ a and (T y_x)_x =
    # T_x a = ρ l̈ a. The car end follows u_car = a l(t); the remainder w = a l (ξ − σ1(ξ))
    # is then forced through every term of the moving-end force (c_G, c_H, c_E, c_D). The
    # sine series of ξ − 3ξ² + 2ξ³ converges like i^-3: 1e-4 of a l at n = 24.
    system = _moving_string_system()
    model = CableModel(
        system, 24, "sine", tension="constant", tension_N=1.0, bending_stiffness_N_m2=0.0
    )
    a = 0.01
    t = ca.SX.sym("t")
    l, l_dot, l_ddot = 1.5 + 0.4 * ca.cos(t), -0.4 * ca.sin(t), -0.4 * ca.cos(t)
    motion = ca.Function("motion", [t], [l, l_dot, l_ddot])
    ends = ca.Function("ends", [t], [ca.vertcat(0 * t, 0 * t, 0 * t, a * l, a * l_dot, a * l_ddot)])
    options = {"rtol": 1e-10} if method == "adams" else {}
    result = simulate(
        model,
        motion,
        6.0,
        intervals=120,
        initial_displacement=lambda xi: a * 1.9 * xi,
        ends=ends,
        method=method,
        **options,
    )
    xi = np.linspace(0, 1, 41)
    want = a * result.length_m[:, None] * xi[None, :]
    assert np.max(np.abs(result.field(xi) - want)) < 3e-4 * a
    # the particle sits 1 % of the length from the car, where the truncated series errs most
    # (4.5e-4 a already at t = 0, the projection of the start)
    d = system.disturbance.particle_offset_m
    assert np.max(np.abs(result.particle_displacement_m - a * (result.length_m - d))) < 1e-3 * a


def test_string_under_harmonic_end_motion_matches_the_closed_form():
    # frozen length, uniform T, EI = 0, no gravity: y = U sin ωt [sin k(l − x) + r sin kx] /
    # sin kl (k = ω/c) solves the string with u_top = U sin ωt and u_car = r U sin ωt; the
    # model starts on it (y = 0, y_t from it) and must stay on it
    system = _moving_string_system()
    L, c, U, r, omega = 1.2, 1.0, 0.01, 0.4, 4.0
    k = omega / c
    model = CableModel(
        system, 32, "sine", tension="constant", tension_N=1.0, bending_stiffness_N_m2=0.0
    )
    t = ca.SX.sym("t")
    motion = ca.Function("motion", [t], [L + 0 * t, 0 * t, 0 * t])
    u = U * ca.sin(omega * t)
    ends = ca.Function(
        "ends",
        [t],
        [
            ca.vertcat(
                u,
                U * omega * ca.cos(omega * t),
                -(omega**2) * u,
                r * u,
                r * U * omega * ca.cos(omega * t),
                -(omega**2) * r * u,
            )
        ],
    )

    def shape(x):
        return (np.sin(k * (L - x)) + r * np.sin(k * x)) / np.sin(k * L)

    result = simulate(
        model,
        motion,
        5.0,
        intervals=100,
        initial_displacement=lambda xi: 0 * xi,
        initial_velocity=lambda xi: U * omega * shape(xi * L),
        ends=ends,
    )
    xi = np.linspace(0, 1, 41)
    want = U * np.sin(omega * result.time_s)[:, None] * shape(xi * L)[None, :]
    # the remainder y − s is smooth with nonzero y_xx at the ends: its sine series
    # converges like i^-3, 32 terms leave about 1e-4 of U
    assert np.max(np.abs(result.field(xi) - want)) < 5e-4 * U


def test_ends_at_rest_give_the_model_without_sway():
    system = CASE.prototype
    from hoistcable.planning.catalog import named_profile
    from hoistcable.planning.motion import car_motion

    profile = named_profile(CASE, "quintic", "prototype")
    motion = car_motion(profile, system.elevator.initial_length_m)
    model = CableModel(system, 18, "layered")
    t = ca.SX.sym("t")
    still = ca.Function("ends", [t], [ca.DM.zeros(6) + 0 * t])
    kw = dict(intervals=100, method="gauss")  # the model itself
    plain = simulate(model, motion, profile.end_time_s, **kw)
    swayed = simulate(model, motion, profile.end_time_s, ends=still, **kw)
    assert np.array_equal(plain.q, swayed.q)
    assert np.array_equal(plain.particle_displacement_m, swayed.particle_displacement_m)
    # the energy by quadrature of the whole field against Eq. (61)
    assert np.max(np.abs(swayed.energy_J / plain.energy_J - 1)) < 1e-9


def test_moving_end_force_agrees_with_the_frequency_domain_sway_model():
    # two derivations of the force of the moving ends: the strong form of the time-domain
    # model (symbolic/cable.py) and the weak form of the frequency-domain steady state
    # (symbolic/sway.py). Started on the undamped steady state of the prototype's rope at
    # l = 100 m (gravity and the rope's weight in the tension), the time-domain model must
    # stay on it; the difference is the Gauss method's error at a tenth of its step (6e-9)
    from hoistcable.symbolic.simulation import gauss_step_s
    from hoistcable.symbolic.sway import RopeSway

    system = CASE.prototype
    model = CableModel(system, 22, "layered")
    length, omega, a, ratio = 100.0, 2.0, 0.05, 0.4
    sway = RopeSway(model)
    Q = sway.remainder(length, omega, a, ratio * a, 0.0)[0]
    psi = model.basis.evaluate
    root = np.sqrt(length)

    def field(xi, coefficients, top):
        from hoistcable.symbolic.cable import shift_functions

        return shift_functions(xi) @ np.array([top, ratio * top]) + psi(xi, 0) @ coefficients / root

    t = ca.SX.sym("t")
    motion = ca.Function("motion", [t], [length + 0 * t, 0 * t, 0 * t])
    u = a * ca.cos(omega * t)
    ends = ca.Function(
        "ends",
        [t],
        [
            ca.vertcat(
                u,
                -a * omega * ca.sin(omega * t),
                -(omega**2) * u,
                ratio * u,
                -ratio * a * omega * ca.sin(omega * t),
                -(omega**2) * ratio * u,
            )
        ],
    )
    h = gauss_step_s(model, length) / 10
    result = simulate(
        model,
        motion,
        6.0,
        intervals=60,
        initial_displacement=lambda xi: field(xi, Q.real, a).real,
        initial_velocity=lambda xi: field(xi, (1j * omega * Q).real, 0.0).real,
        ends=ends,
        step_s=h,
        method="gauss",
    )
    xi = np.linspace(0, 1, 51)
    Y = field(xi, Q, a).astype(complex)
    want = (Y[None, :] * np.exp(1j * omega * result.time_s)[:, None]).real
    error = np.max(np.abs(result.field(xi) - want)) / np.max(np.abs(want))
    assert error < 1e-6


def test_frequencies_command_shows_the_basis_error(capsys):
    import json

    from hoistcable.analysis.cli.commands import main

    assert main(["frequencies", "--basis", "layered", "--json"]) == 0
    table = json.loads(capsys.readouterr().out)
    assert table["basis"] == "layered"
    # Eq. (A.2) against the layered model at l_end: the goal of 1e-6 for five modes
    assert max(abs(x) for x in table["galerkin_relative_error"]) < 1e-6


def _derived(model: CableModel) -> dict[str, np.ndarray]:
    """Every cached quantity of the model and its physical methods, as numbers: each
    CasADi Function at the same inputs (lengths near 1, so that l > 0), the rest as they
    are. A cached property added to CableModel is taken in without naming it here."""
    rng = np.random.default_rng(7)
    out = {}
    for name, value in vars(CableModel).items():
        if not isinstance(value, functools.cached_property):
            continue
        got = getattr(model, name)
        if isinstance(got, ca.Function):
            args = [rng.uniform(0.5, 1.5, got.size_in(i)) for i in range(got.n_in())]
            values = got(*args)
            values = values if isinstance(values, tuple) else (values,)
            got = np.concatenate([np.ravel(np.asarray(v)) for v in values])
        elif isinstance(got, dict):
            got = np.concatenate([np.ravel(np.asarray(v, dtype=float)) for v in got.values()])
        out[name] = np.asarray(got, dtype=float)
    e = model.system.elevator
    out["frozen_frequencies_Hz"] = model.frozen_frequencies_Hz(e.final_length_m)
    out["coefficients_on"] = model.coefficients_on(np.array([[50.0], [-2.0], [0.5]]))
    out["tension_along"] = np.asarray(model.tension_along(50.0, 0.5, np.array([0.0, 0.5, 1.0])))
    out["largest_tension_N"] = np.array([model.largest_tension_N()])
    out["highest_frequency_bound_Hz"] = np.array([model.highest_frequency_bound_Hz()])
    return out


@pytest.mark.parametrize("basis", ["clamped", "layered"])
def test_with_system_derives_every_quantity_from_the_new_system(basis):
    # the model's caches are filled first; the model of the new system must then hold the
    # new ρ and EI in everything, as one built anew from that system with the same basis
    p = CASE.prototype
    model = CableModel(p, 6, basis)
    before = _derived(model)
    e = dataclasses.replace(
        p.elevator,
        linear_density_kg_m=2 * p.elevator.linear_density_kg_m,
        bending_stiffness_N_m2=3 * p.elevator.bending_stiffness_N_m2,
    )
    changed = dataclasses.replace(p, elevator=e)
    moved = model.with_system(changed)
    assert moved.basis is model.basis and moved.system is changed
    after, fresh = _derived(moved), _derived(CableModel(changed, 6, model.basis))
    assert after.keys() == fresh.keys() == before.keys()
    for name in after:
        np.testing.assert_array_equal(after[name], fresh[name], err_msg=name)
    # only the basis's own integrals and projections do not depend on ρ and EI
    same = {name for name in after if np.array_equal(after[name], before[name])}
    assert same == {"rhs_of_coefficients", "shift_projections", "coefficient_matrices"}


def test_largest_tension_is_the_highest_over_the_trips_limits():
    # the prototype (e = +1): at the sheave, at l0, the car accelerating upward at a_max:
    # T0 + m_e a + ρ (g + a) l0 (Eqs. 19, 53), to rounding
    e = CASE.prototype.elevator
    a = e.max_acceleration_m_s2
    want = (
        e.nominal_tension_N
        + e.car_mass_kg * a
        + e.linear_density_kg_m * (e.gravity_m_s2 + a) * e.initial_length_m
    )
    assert CableModel(CASE.prototype, 4).largest_tension_N() == pytest.approx(want, rel=1e-13)
    # the inverted model (e = −1): the largest of the band loop's walk at the rope's two
    # ends (node 0 at the car, node 1 at the guide, Eqs. 20, 34) over the same l and ±a_max,
    # an independent path; it is not the old 1.25 T0 + ρ g l0
    from hoistcable.symbolic.tension import BandLoopTensions

    m = CASE.model.elevator
    loop = BandLoopTensions(CASE.model)
    lengths = np.linspace(m.final_length_m, m.initial_length_m, 401)
    walked = max(
        float(np.max(loop.tensions(lengths, sign * m.max_acceleration_m_s2, check=False)[node]))
        for node in (0, 1)
        for sign in (-1, 1)
    )
    got = CableModel(CASE.model, 4).largest_tension_N()
    assert got == pytest.approx(walked, rel=1e-12)
    assert abs(got / (1.25 * m.nominal_tension_N + m.linear_density_kg_m * 9.81 * 2.5) - 1) > 0.01


@pytest.mark.parametrize("target", ["prototype", "model"])
def test_frequency_bound_holds_at_every_length_and_acceleration(target):
    # Rayleigh: the frozen stiffness's quadratic form ∫ T w_x² + EI w_xx² is at most that
    # under the uniform largest tension, and falls with l; so no frozen frequency of the
    # trip (l from l_end to l0, l̇ = 0, |l̈| ≤ a_max, the c_H term antisymmetric and left
    # out) exceeds the bound, which is attained at l_end under that tension
    system = CASE.target(target)
    e = system.elevator
    model = CableModel(system, 12)
    bound = model.highest_frequency_bound_Hz()
    highest = 0.0
    for length in np.linspace(e.final_length_m, e.initial_length_m, 40):
        for l_ddot in (-e.max_acceleration_m_s2, 0.0, e.max_acceleration_m_s2):
            c = model.coefficients(length, 0.0, l_ddot)
            c[1] = 0.0  # c_H multiplies the antisymmetric A
            K = np.array(model.stiffness(c))
            omega2 = np.linalg.eigvalsh(0.5 * (K + K.T))[-1]
            highest = max(highest, np.sqrt(omega2) / (2 * np.pi))
    assert highest <= bound
    uniform = model.frozen_frequencies_Hz(e.final_length_m, tension_N=model.largest_tension_N())
    assert bound == uniform[-1]

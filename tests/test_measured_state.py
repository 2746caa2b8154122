"""Planning from a measured rope state: the modal state estimated from a few points, the NLP
with the initial state as a parameter, and the command line's refusals of bad files."""

import dataclasses

import numpy as np
import pytest

from hoistcable.analysis.cli.commands import main
from hoistcable.planning.measured_state import (
    RopeMeasurement,
    estimate_modal_state,
    modal_state,
    read_measurement,
)
from hoistcable.planning.optimal import COMFORT, optimize_profile, plan_family, verify_optimal
from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.simulation import quartic_disturbance

POINTS = np.array([0.2, 0.45, 0.75])  # x / l0: three points, none at a node of modes 1-3


@pytest.fixture(scope="module")
def model(case):
    return CableModel(case.prototype, 12, "layered")


def _known_state(model, low, high=()):
    """q = V a with the amplitudes ``low`` on modes 1-3 and ``high`` on modes 4, 5, ..."""
    l0 = model.system.elevator.initial_length_m
    V = model.frozen_modes(l0)[1]
    a = np.zeros(model.n)
    a[: len(low)] = low
    a[len(low) : len(low) + len(high)] = high
    return V, a, V @ a


def test_three_points_recover_the_lowest_modes(model):
    l0 = model.system.elevator.initial_length_m
    V, a, q = _known_state(model, [0.02, -0.01, 0.006], [0.0004, -0.0003, 0.0002])
    truth = modal_state(model, q)
    x = POINTS * l0
    estimate = estimate_modal_state(model, RopeMeasurement(x, truth.displacement(POINTS)))
    assert estimate.modes_estimated == 3 and estimate.points == 3
    recovered = V[:, :3].T @ estimate.state[: model.n]
    # The tolerance is the least-squares error bound: the modes above 3 add y_high at the
    # points, and the fitted amplitudes move by B⁺ y_high, at most ||y_high|| / σ_min(B)
    # (B = l^-1/2 Ψ(ξ) V_3, computed here from its definition).
    psi = model.basis.evaluate(POINTS, 0)
    B = psi @ V[:, :3] / np.sqrt(l0)
    y_high = psi @ (V[:, 3:] @ a[3:]) / np.sqrt(l0)
    bound = np.linalg.norm(y_high) / np.linalg.svd(B, compute_uv=False).min()
    error = np.linalg.norm(recovered - a[:3])
    assert 0 < error <= bound * (1 + 1e-9)
    assert bound < 0.1 * np.linalg.norm(a[:3])  # the bound is tight enough to mean something
    assert estimate.condition_number == pytest.approx(np.linalg.cond(B), rel=1e-12)


def test_velocities_of_a_moving_car_match_eq_60(model):
    # y and y_t of a state in the lowest three modes, the car moving at 2 m/s: the estimate
    # from three points and Eq. (60)'s quadrature over the whole field give the same state
    # (two independent routes: pointwise inversion of Eq. 56, and projection, Eq. 60);
    # to 1e-9 of its size, the quadrature's round-off.
    l0 = model.system.elevator.initial_length_m
    V, _, q = _known_state(model, [0.02, -0.01, 0.006])
    b = np.array([0.05, 0.02, -0.03])
    moving = modal_state(model, q, V[:, :3] @ b)
    moving = dataclasses.replace(moving, car_speed_m_s=2.0)
    measurement = RopeMeasurement(POINTS * l0, moving.displacement(POINTS), moving.velocity(POINTS))
    estimate = estimate_modal_state(model, measurement, car_speed_m_s=2.0)
    projected = model.initial_state(l0, 2.0, moving.displacement, moving.velocity)
    scale = np.abs(moving.state).max()
    np.testing.assert_allclose(estimate.state, moving.state, atol=1e-9 * scale)
    np.testing.assert_allclose(projected, moving.state, atol=1e-9 * scale)
    assert estimate.residual_rms_m_s == pytest.approx(0.0, abs=1e-12)


def test_meaningless_estimates_are_refused(model):
    l0 = model.system.elevator.initial_length_m
    x = POINTS * l0
    m = RopeMeasurement(x, np.array([0.01, 0.02, 0.0]))
    with pytest.raises(ParameterError, match="modes_estimated = 4"):
        estimate_modal_state(model, m, modes_estimated=4)
    fewer = estimate_modal_state(model, m, modes_estimated=2)
    assert fewer.modes_estimated == 2 and fewer.residual_rms_m > 0  # over-determined: a fit
    twins = RopeMeasurement(np.array([0.3, 0.3 + 1e-9]) * l0, np.array([0.01, 0.01]))
    with pytest.raises(ParameterError, match="condition number"):
        estimate_modal_state(model, twins)


def test_a_state_as_the_disturbance_plans_as_the_default(case):
    # the parameter route and the built-in Eq. (62) give the same NLP: the same optimum to
    # round-off; and a state scaled by 0.01 has the same optimum (E(T) is quadratic in the
    # state) to IPOPT's tolerance, with energies 1e-4 as large
    system = case.prototype
    small = {"modes": 6, "intervals": 40}
    default = optimize_profile(system, **small)
    model = CableModel(system, 6, "clamped")
    e = system.elevator
    x0 = model.initial_state(
        e.initial_length_m, 0.0, quartic_disturbance(system.disturbance.amplitude_m)
    )
    same = optimize_profile(system, initial_state=modal_state(model, x0[:6], x0[6:]), **small)
    assert same.info["build_reused"] and same.build_time_s == 0.0
    np.testing.assert_allclose(same.profile.coefficients, default.profile.coefficients, atol=1e-12)
    scaled = optimize_profile(system, initial_state=modal_state(model, 0.01 * x0[:6]), **small)
    np.testing.assert_allclose(
        scaled.profile.coefficients, default.profile.coefficients, rtol=1e-5, atol=1e-7
    )
    assert scaled.residual_energy_nlp_J == pytest.approx(1e-4 * default.residual_energy_nlp_J, 1e-5)
    warm = optimize_profile(
        system, initial_state=modal_state(model, x0[:6]), warm_start="last", **small
    )
    assert warm.info["warm_start"] == "last" and warm.iterations < default.iterations
    np.testing.assert_allclose(
        warm.profile.coefficients, default.profile.coefficients, rtol=1e-5, atol=1e-7
    )


def test_a_state_of_another_model_is_refused(case, model):
    state = modal_state(model, np.ones(model.n) * 1e-3)
    with pytest.raises(ParameterError, match="initial_state"):
        optimize_profile(case.prototype, modes=6, intervals=40, initial_state=state)


def test_a_family_chooses_by_the_exact_energy(case):
    # For a given profile E(T) is a quadratic form of the initial state; the family's
    # choice evaluates it through the amplification matrices, the NLP by simulating the
    # state: both routes give the same energies to round-off (1e-9 relative).
    system = case.prototype
    model = CableModel(system, 6, "clamped")
    V = model.frozen_modes(system.elevator.initial_length_m)[1]
    states = {f"mode {i + 1}": modal_state(model, 0.01 * V[:, i]) for i in range(2)}
    family = plan_family(system, states, modes=6, intervals=40)
    assert family.names == ("mode 1", "mode 2", "quintic")
    for name, state in states.items():
        direct = optimize_profile(system, modes=6, intervals=40, initial_state=state)
        chosen = family.plan(state)
        assert chosen.residual_energy_nlp_J <= direct.residual_energy_nlp_J * (1 + 1e-9)
        assert chosen.info["family"][name] == pytest.approx(direct.residual_energy_nlp_J, 1e-9)
        assert chosen.quintic_residual_energy_nlp_J == pytest.approx(
            direct.quintic_residual_energy_nlp_J, 1e-9
        )
    mixed = family.plan(modal_state(model, 0.01 * (V[:, 0] + V[:, 1])))
    assert mixed.residual_energy_nlp_J == min(mixed.info["family"].values())
    assert mixed.residual_energy_nlp_J <= mixed.quintic_residual_energy_nlp_J


@pytest.mark.slow
def test_planned_gain_holds_at_twice_the_resolution(case, model):
    # a known state in the lowest three modes, estimated from three points, planned with
    # comfort on the layered basis n = 12 and re-simulated at n = 24 (Gauss method at its
    # default step, 8 times finer than the NLP's): the gain over the quintic for that state
    # within 2 percentage points (the goal), and still a gain (measured: 1.53 % planned,
    # 0.68 % re-simulated)
    system = case.prototype
    l0 = system.elevator.initial_length_m
    truth = modal_state(model, _known_state(model, [0.02, -0.01, 0.006])[2])
    estimate = estimate_modal_state(model, RopeMeasurement(POINTS * l0, truth.displacement(POINTS)))
    result = optimize_profile(
        system, modes=12, basis="layered", intervals=40, comfort=COMFORT, initial_state=estimate
    )
    check = verify_optimal(result, system, modes=24)
    assert check["gain_nlp_percent"] > 0
    assert abs(check["gain_percent"] - check["gain_nlp_percent"]) <= 2.0
    assert check["gain_percent"] > 0
    assert result.summary()["initial_state"]["condition_number"] == estimate.condition_number


BAD_FILES = {
    "header": ("x_m,z_m\n40,0.01\n", "header"),
    "outside": ("x_m,y_m\n40,0.01\n171,0.02\n", "line 3: x_m = 171 must be inside"),
    "unsorted": ("x_m,y_m\n90,0.01\n40,0.02\n", "line 3: x_m = 40 is below"),
    "duplicate": ("x_m,y_m\n40,0.01\n40,0.02\n", "line 3: x_m = 40 repeats"),
    "nan": ("x_m,y_m\n40,nan\n", "line 2: a value is not finite"),
    "text": ("x_m,y_m\n40,abc\n", "line 2:"),
    "empty": ("", "is empty"),
    "no points": ("x_m,y_m\n", "no points"),
    "short row": ("x_m,y_m,y_t_m_s\n40,0.01\n", "line 2: has 2 values"),
}


@pytest.mark.parametrize("name", sorted(BAD_FILES))
def test_bad_files_give_one_line_and_status_2(name, tmp_path, capsys):
    text, expected = BAD_FILES[name]
    path = tmp_path / "state.csv"
    path.write_text(text)
    assert (
        main(["optimize", "--basis", "clamped", "--modes", "4", "--initial-state", str(path)]) == 2
    )
    err = capsys.readouterr().err.strip()
    assert err.startswith("hoistcable: error: --initial-state") and "\n" not in err
    assert expected in err


def test_more_modes_than_points_gives_one_line(tmp_path, capsys):
    path = tmp_path / "state.csv"
    path.write_text("x_m,y_m\n40,0.01\n90,0.02\n")
    assert (
        main(
            [
                "optimize",
                "--basis",
                "clamped",
                "--modes",
                "4",
                "--initial-state",
                str(path),
                "--estimate-modes",
                "3",
            ]
        )
        == 2
    )
    err = capsys.readouterr().err.strip()
    assert err.startswith("hoistcable: error: --estimate-modes = 3") and "\n" not in err


def test_units_in_the_header(tmp_path):
    path = tmp_path / "state.csv"
    path.write_text("x_m,y_mm,y_t_mm_s\n40,10,-5\n90,20,0\n")
    m = read_measurement(path, 171.0)
    np.testing.assert_array_equal(m.y_m, [0.01, 0.02])
    np.testing.assert_array_equal(m.y_t_m_s, [-0.005, 0.0])

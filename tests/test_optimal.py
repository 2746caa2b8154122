"""The NLP-optimal profiles: feasibility on the exact pieces, rest to rest, no
worse than the warm start, re-simulation with CVODES, clear failure."""

import numpy as np
import pytest

from hoistcable.planning.optimal import OptimizationError, optimize_profile, verify_optimal
from hoistcable.planning.profile import PiecewiseProfile, ProfileError

SMALL = {"modes": 6, "intervals": 40}


@pytest.fixture(scope="module")
def result(case):
    return optimize_profile(case.prototype, **SMALL)


def test_solved_and_rest_to_rest(case, result):
    assert result.success and result.status == "Solve_Succeeded" and result.message == ""
    # the profile is IPOPT's solution, its last iterate, and says so in its info
    assert result.iteration == result.iterations == result.iterates[-1].iteration
    assert result.profile.info["solver_status"] == "Solve_Succeeded"
    assert result.profile.info["solver_success"] is True
    p = result.profile
    assert p.kind == "optimal" and p.duration_s == pytest.approx(38.0)
    assert p.end_position_m == pytest.approx(150.0, abs=1e-6)
    assert (
        abs(p.velocity(p.end_time_s - 1e-12)) < 1e-6
        and abs(p.acceleration(p.end_time_s - 1e-12)) < 1e-6
    )


def test_limits_hold_between_the_nodes(case, result):
    # peaks from the exact polynomial pieces, not the NLP's nodes; IPOPT's bound relaxation
    # is off, so only its constraint tolerance (1e-8) remains
    p, e = result.profile, case.prototype.elevator
    assert p.peak_velocity_m_s <= e.max_velocity_m_s * (1 + 1e-8)
    assert p.peak_acceleration_m_s2 <= e.max_acceleration_m_s2 * (1 + 1e-8)
    assert p.peak_jerk_m_s3 <= 0.84375 * (1 + 1e-8)  # the quintic's peak jerk, the default
    t = np.linspace(0, 38, 200001)
    assert np.max(np.abs(p.velocity(t))) <= p.peak_velocity_m_s * (1 + 1e-12)


def test_no_worse_than_the_warm_start(result):
    # the warm start is the quintic's acceleration at the nodes; IPOPT only descends
    assert result.residual_energy_nlp_J <= result.quintic_residual_energy_nlp_J
    # a measured size, not a law: 7.5 % in the NLP for this n and N; 1 % asks that the
    # optimiser did more than stay at its start
    assert result.summary()["gain_nlp_percent"] > 1.0


def test_resimulated_with_more_modes(case, result):
    check = verify_optimal(result, case.prototype, modes=12)
    assert check["within_limits"] and check["end_position_error_m"] < 1e-6
    assert check["check_modes"] == 12
    # the gain shrinks when the check uses more modes: a measured trend, not a law (here
    # 7.5 % planned at n = 6, 3.0 % re-simulated at 12; benchmarks/RESULTS.md has it at
    # n = 10 and 30). The optimum is tuned to the NLP's coarse model, so a finer one
    # usually loses some of it; the result reports both so that nobody trusts the NLP's
    # own figure alone
    assert check["gain_percent"] < check["gain_nlp_percent"]


def test_round_trip_as_json(result, tmp_path):
    path = result.profile.save(tmp_path / "opt.json")
    back = PiecewiseProfile.load(path)
    np.testing.assert_array_equal(back.coefficients, result.profile.coefficients)


def test_infeasible_grid_is_explained(case):
    # 38 s needs jerk ramps of about the quintic's 1.33 s; 1.58 s steps cannot make it
    r = optimize_profile(case.prototype, modes=4, intervals=24)
    assert not r.success and r.status == "Infeasible_Problem_Detected"
    assert not r.iterates[r.iteration].feasible  # no iterate met the constraints: the last
    assert r.iteration == r.iterates[-1].iteration
    with pytest.raises(OptimizationError, match=r"Infeasible_Problem_Detected.*too coarse"):
        r.raise_for_status()


def test_a_failed_solve_raises_where_asked(case):
    with pytest.raises(
        OptimizationError,
        match="IPOPT did not solve the final-energy problem: Maximum_Iterations_Exceeded",
    ) as raised:
        optimize_profile(case.prototype, max_iter=2, require_success=True, **SMALL)
    assert raised.value.result is not None and raised.value.result.iterations == 2


def test_integral_and_min_time(case, result):
    integral = optimize_profile(case.prototype, objective="integral", **SMALL)
    assert integral.success and integral.profile.duration_s == pytest.approx(38.0)
    # a binding bound: 10 % less energy than the warm start; it holds at the optimum, which
    # takes longer than the fastest feasible trip below (measured 40.9 s; at 1 % less, IPOPT
    # took its 300 iterations for the same check)
    bound = 0.9 * result.quintic_residual_energy_nlp_J
    tight = optimize_profile(case.prototype, objective="min-time", energy_max_J=bound, **SMALL)
    assert tight.success and tight.residual_energy_nlp_J <= bound * (1 + 1e-6)
    # a loose bound: the fastest feasible trip on this grid, never quicker than ruckig's
    # time-optimal 37.56 s at the same limits (a law); quicker than the quintic's 38 s is
    # measured (37.64 s on this grid of 40 jerk steps)
    loose = optimize_profile(case.prototype, objective="min-time", energy_max_J=10 * bound, **SMALL)
    assert 37.5555 < loose.profile.duration_s < 38.0 < tight.profile.duration_s


def test_bad_inputs(case):
    with pytest.raises(ProfileError, match="objective"):
        optimize_profile(case.prototype, objective="fast")
    with pytest.raises(ProfileError, match="energy_max_J"):
        optimize_profile(case.prototype, objective="min-time")


def test_robust_objective_and_amplification(case):
    # The sum of E(T) over W0-orthonormal initial states is the trace of the amplification
    # matrix; its eigenvalues are the ratios E(T)/E(0), so mean ≤ worst, both positive.
    small = {"modes": 3, "intervals": 40}
    plain = optimize_profile(case.prototype, robust_metrics=True, **small)
    robust = optimize_profile(case.prototype, objective="robust", **small)
    for r in (plain, robust):
        for entry in r.info["amplification"].values():
            assert 0 < entry["mean"] <= entry["worst"]
    # the robust optimum has the lower mean amplification of the two optima: measured
    # (2.390 against 2.431 for the E(T) optimum, 2.406 at the warm start), not a law, as
    # IPOPT finds a local optimum of each
    assert robust.info["amplification"]["optimal"]["mean"] <= plain.info["amplification"][
        "optimal"
    ]["mean"] * (1 + 1e-9)
    assert robust.info["amplification"]["optimal"]["mean"] <= robust.info["amplification"][
        "warm_start"
    ]["mean"] * (1 + 1e-9)


def test_continuous_jerk_class(case):
    # Piecewise-constant snap: the jerk is continuous (the quintic's class), |snap| ≤ the
    # quintic's 6 a_max / t1² = 2.53 m/s⁴, and v, a, j within their limits between nodes.
    r = optimize_profile(
        case.prototype, modes=4, intervals=40, duration_s=39.0, continuous_jerk=True
    )
    p, e = r.profile, case.prototype.elevator
    assert r.success and p.degree == 4 and p.info["control"] == "snap"
    assert p.largest_jerk_jump_m_s3 <= 1e-9 * p.peak_jerk_m_s3
    snap = 24 * np.abs(p.coefficients[:, 4])
    assert snap.max() <= 6 * 0.75 / (4 / 3) ** 2 * (1 + 1e-9)
    assert p.peak_velocity_m_s <= e.max_velocity_m_s * (1 + 1e-8)
    assert p.peak_acceleration_m_s2 <= e.max_acceleration_m_s2 * (1 + 1e-8)
    assert p.peak_jerk_m_s3 <= 0.84375 * (1 + 1e-8)
    assert p.end_position_m == pytest.approx(150.0, abs=1e-6)
    assert r.residual_energy_nlp_J <= r.quintic_residual_energy_nlp_J


def test_continuous_jerk_at_38_s_is_too_tight_for_a_coarse_grid(case):
    with pytest.raises(OptimizationError, match="snap steps may be too coarse"):
        optimize_profile(
            case.prototype, modes=4, intervals=40, continuous_jerk=True, require_success=True
        )


def test_a_registered_objective_is_planned_like_a_built_in_one(case, monkeypatch):
    # a new objective is a class and its registration: twice E(T) has the minimiser of E(T)
    # (the same NLP up to the objective's scale), so the optimum's E(T) agrees to IPOPT's
    # tolerance (tol 1e-8 on a smooth minimum: measured 9e-11 relative; 1e-6 allowed) and
    # its objective is 2 E(T) to rounding
    from hoistcable.planning.objectives import OBJECTIVES, Cost, Objective

    class TwiceFinalEnergy(Objective):
        name = "twice-final-energy"

        def cost(self, trip):
            return Cost(2 * trip.final_energy)

    monkeypatch.setitem(OBJECTIVES, TwiceFinalEnergy.name, TwiceFinalEnergy)
    small = {"modes": 4, "intervals": 40}
    once = optimize_profile(case.prototype, **small)
    twice = optimize_profile(case.prototype, objective="twice-final-energy", **small)
    assert twice.success and twice.objective == "twice-final-energy"
    assert twice.residual_energy_nlp_J == pytest.approx(once.residual_energy_nlp_J, rel=1e-6)
    assert twice.objective_value == pytest.approx(2 * twice.residual_energy_nlp_J, rel=1e-12)

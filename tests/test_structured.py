"""The structured optimum: the seven-region family as the decision variables."""

import numpy as np
import pytest

from hoistcable.planning.optimal import verify_optimal
from hoistcable.planning.quintic import quintic_for
from hoistcable.planning.structured import optimize_structured, structured_profile


def test_the_quintic_is_a_design_of_the_family(case):
    # Eq. (48) with beta = 1/6: D = t3 = 8 s, A = a_max, t_d = T − t3 = 30 s
    q = quintic_for(case.prototype.elevator)
    design = {
        "acceleration_s": 8.0,
        "acceleration_beta": 1 / 6,
        "peak_acceleration_m_s2": 0.75,
        "deceleration_s": 8.0,
        "deceleration_beta": 1 / 6,
        "deceleration_start_s": 30.0,
    }
    p = structured_profile(design)
    t = np.linspace(-1.0, 40.0, 4001)
    # the same quintic pieces, built by Taylor steps instead of Eq. (48)'s coefficients:
    # equal to rounding of positions of 150 m (1e-12 relative)
    assert np.abs(p.position(t) - q.position(t)).max() < 1e-9
    assert np.abs(p.jerk(t) - q.jerk(t)).max() < 1e-12
    assert p.largest_jerk_jump_m_s3 < 1e-12


def test_at_the_quintics_limits_and_time_only_the_quintic_is_feasible(case):
    # at T = 38 s with the quintic's own v, a and j limits, v_c = v_max, A_a = A_d = a_max
    # and both jerks at j_max are active with the travel and T: seven conditions on six
    # variables, so the family holds the quintic alone and the optimum gains nothing
    r = optimize_structured(case.prototype, modes=4)
    assert r.success and r.status == "Solve_Succeeded" and r.message == ""
    assert r.iteration == r.iterations and r.profile.info["solver_success"] is True
    assert r.residual_energy_nlp_J == pytest.approx(r.quintic_residual_energy_nlp_J, rel=1e-6)


@pytest.mark.slow
def test_with_the_comfort_jerk_limit_it_gains_and_holds_the_limits(case):
    # with |j| ≤ 1.5 m/s³ (the passenger limit of Sec. 1) the family has freedom
    r = optimize_structured(case.prototype, modes=4, max_jerk_m_s3=1.5)
    p, e = r.profile, case.prototype.elevator
    # IPOPT descends from the quintic, a feasible design (the gain is measured: 1.6 % at
    # n = 10 in benchmarks/RESULTS.md)
    assert r.residual_energy_nlp_J <= r.quintic_residual_energy_nlp_J
    # limits in closed form and on the exact pieces, to IPOPT's tolerance
    assert p.peak_velocity_m_s <= e.max_velocity_m_s * (1 + 1e-8)
    assert p.peak_acceleration_m_s2 <= e.max_acceleration_m_s2 * (1 + 1e-8)
    assert p.peak_jerk_m_s3 <= 1.5 * (1 + 1e-8)
    assert p.end_position_m == pytest.approx(e.travel_m, abs=1e-6)
    assert p.duration_s == pytest.approx(38.0, abs=1e-8)
    # a = 0 in the cruise: only what the 10 Hz filter carries over its edges (see the
    # quintic's test in test_ride_quality.py); 2e-3 is a bound on a measured value (6e-4 at
    # n = 10 in benchmarks/RESULTS.md), not a law of the filter
    assert r.info["ride_quality"]["cruise_peak_to_peak_m_s2"] < 2e-3
    check = verify_optimal(r, case.prototype, modes=8)
    assert check["within_limits"]


def test_cli_structured(capsys):
    import json

    from hoistcable.analysis.cli.commands import main

    args = ["optimize", "--structured", "--basis", "clamped", "--modes", "4"]
    args += ["--check-modes", "8", "--json"]
    assert main([*args, "--max-jerk", "1.5"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert set(data["info"]["design"]) == {
        "acceleration_s",
        "acceleration_beta",
        "peak_acceleration_m_s2",
        "deceleration_s",
        "deceleration_beta",
        "deceleration_start_s",
    }
    assert data["check"]["within_limits"]
    assert main([*args, "--max-jerk", "0"]) == 2
    assert "max_jerk_m_s3" in capsys.readouterr().err

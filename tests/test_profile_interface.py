"""The one profile interface: numpy and CasADi agree, rest outside, JSON round trip, ruckig
converted exactly."""

import json

import casadi as ca
import numpy as np
import pytest
import ruckig

from hoistcable.planning.catalog import named_profile
from hoistcable.planning.profile import PiecewiseProfile, ProfileError
from hoistcable.planning.quintic import plan_quintic
from hoistcable.planning.ruckig_trajectory import plan_ruckig
from hoistcable.symbolic.errors import ParameterError

TIMES = np.linspace(-2.0, 41.0, 997)


@pytest.fixture(scope="module")
def profiles():
    return {
        "quintic": plan_quintic(150.0, 5.0, 0.75, 1 / 6),
        "ruckig": plan_ruckig(150.0, 5.0, 0.75, 0.84375),
        "short": plan_quintic(0.5, 5.0, 0.75, 0.3),
    }


@pytest.mark.parametrize("name", ["quintic", "ruckig", "short"])
@pytest.mark.parametrize("sym", [ca.SX, ca.MX])
def test_casadi_expressions_match_numpy(profiles, name, sym):
    profile = profiles[name]
    t = sym.sym("t")
    f = ca.Function("f", [t], list(profile.casadi_expressions(t)))
    got = np.vstack([np.array(x).ravel() for x in f.map(TIMES.size)(TIMES.reshape(1, -1))])
    expected = np.vstack(
        [
            profile.position(TIMES),
            profile.velocity(TIMES),
            profile.acceleration(TIMES),
            profile.jerk(TIMES),
        ]
    )
    np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-12)


def test_casadi_derivatives_are_consistent(profiles):
    # d/dt of the CasADi position is the velocity output: AD against the analytic derivative.
    profile = profiles["quintic"]
    t = ca.SX.sym("t")
    p, v, a, _ = profile.casadi_expressions(t)
    f = ca.Function("f", [t], [ca.jacobian(p, t) - v, ca.jacobian(v, t) - a])
    for tk in np.linspace(0.1, 37.9, 50):
        assert abs(float(f(tk)[0])) < 1e-12 and abs(float(f(tk)[1])) < 1e-12


def test_rest_outside_the_movement(profiles):
    p = profiles["quintic"]
    assert p.position(-5.0) == 0.0 and p.position(100.0) == pytest.approx(150.0, rel=1e-14)
    for f in (p.velocity, p.acceleration, p.jerk):
        assert f(-5.0) == 0.0 and f(100.0) == 0.0


def test_unsorted_times_give_the_same_values(profiles):
    p = profiles["quintic"]
    rng = np.random.default_rng(1)
    shuffled = rng.permutation(TIMES)
    np.testing.assert_array_equal(
        p.acceleration(shuffled),
        p.acceleration(np.sort(shuffled))[np.argsort(np.argsort(shuffled))],
    )
    assert p.position(np.array([[1.0, 2.0], [3.0, 4.0]])).shape == (2, 2)


def test_finite_differences_of_position_give_velocity(profiles):
    p = profiles["ruckig"]
    t = np.linspace(0.5, 37.0, 200)
    h = 1e-5
    fd = (p.position(t + h) - p.position(t - h)) / (2 * h)
    np.testing.assert_allclose(fd, p.velocity(t), atol=1e-8)  # O(h²) x |p'''| ~ 1e-10


def test_json_round_trip(profiles, tmp_path):
    for name, profile in profiles.items():
        path = profile.save(tmp_path / f"{name}.json")
        back = PiecewiseProfile.load(path)
        np.testing.assert_array_equal(back.coefficients, profile.coefficients)
        np.testing.assert_array_equal(back.breakpoints_s, profile.breakpoints_s)
        assert back.kind == profile.kind and back.info["travel_m"] == profile.info["travel_m"]
    with pytest.raises(ParameterError, match="exists already"):
        profile.save(path)
    profile.save(path, force=True)


def test_bad_profile_files(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(
        json.dumps(
            {
                "format": "hoistcable.profile/1",
                "breakpoints_s": [0, 1, 2],
                "position_coefficients": [[0, 1]],
            }
        )
    )
    with pytest.raises(ProfileError, match="one a region"):
        PiecewiseProfile.load(bad)
    bad.write_text("{}")
    with pytest.raises(ProfileError, match="format = None: must be"):
        PiecewiseProfile.load(bad)
    bad.write_text(
        json.dumps(
            {
                "format": "hoistcable.profile/1",
                "breakpoints_s": [0, 2, 1],
                "position_coefficients": [[0], [0]],
            }
        )
    )
    with pytest.raises(ProfileError, match="must not decrease"):
        PiecewiseProfile.load(bad)


def test_ruckig_conversion_is_exact():
    # Independent computation: ruckig's own at_time against the converted pieces.
    inp = ruckig.InputParameter(1)
    inp.current_position, inp.target_position = [0.0], [150.0]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [5.0], [0.75], [1.5]
    trajectory = ruckig.Trajectory(1)
    ruckig.Ruckig(1).calculate(inp, trajectory)
    profile = plan_ruckig(150.0, 5.0, 0.75, 1.5)
    assert profile.duration_s == pytest.approx(trajectory.duration, rel=1e-14)
    for t in np.linspace(0.0, trajectory.duration, 333):
        p, v, a = trajectory.at_time(t)
        assert profile.position(t) == pytest.approx(p[0], abs=1e-10)
        assert profile.velocity(t) == pytest.approx(v[0], abs=1e-11)
        assert profile.acceleration(t) == pytest.approx(a[0], abs=1e-11)


@pytest.mark.parametrize("target", ["prototype", "model"])
@pytest.mark.parametrize("jerk", [None, "comfort"])
def test_ruckig_is_never_slower_at_equal_limits(case, target, jerk):
    quintic = named_profile(case, "quintic", target)
    j = None if jerk is None else 1.5 * quintic.peak_jerk_m_s3 / 0.84375
    fast = named_profile(case, "ruckig", target, max_jerk_m_s3=j)
    assert fast.duration_s <= quintic.duration_s
    assert fast.peak_velocity_m_s <= quintic.peak_velocity_m_s * (1 + 1e-9)
    assert fast.peak_acceleration_m_s2 <= quintic.peak_acceleration_m_s2 * (1 + 1e-9)
    # ruckig's jerk is piecewise constant, so it jumps by the full limit; the quintic's does not.
    assert fast.largest_jerk_jump_m_s3 == pytest.approx(fast.peak_jerk_m_s3, rel=1e-9)
    assert quintic.largest_jerk_jump_m_s3 < 1e-9 * quintic.peak_jerk_m_s3


def test_ruckig_errors_are_clear():
    with pytest.raises(ParameterError, match="max_jerk_m_s3"):
        plan_ruckig(150.0, 5.0, 0.75, float("inf"))
    with pytest.raises(ParameterError, match="max_velocity_m_s"):
        plan_ruckig(150.0, 0.0, 0.75, 1.0)

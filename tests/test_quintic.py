"""Properties of the seven-region quintic (Sec. 6) over seeded random inputs."""

import math

import numpy as np
import pytest

from hoistcable.planning.profile import ProfileError
from hoistcable.planning.quintic import plan_quintic, quintic_peak_jerk
from hoistcable.symbolic.errors import ParameterError


def float_resolution(profile):
    """What the absolute breakpoints cannot resolve: a region's local time carries an error
    of about eps t_end, so each quantity may step by its own rate of change times that.
    Matters only when a long cruise (t_end ~ 1e3 s) follows very short ramps."""
    eps_t = 4 * np.finfo(float).eps * profile.end_time_s
    rates = []
    for k in range(1, 5):
        c = (
            profile._derivatives[k]
            if k < 4
            else np.array([[24 * r[4], 120 * r[5]] for r in profile.coefficients])
        )
        ends = [
            abs(np.polyval(row[::-1], h))
            for row, h in zip(c, np.diff(profile.breakpoints_s), strict=True)
        ]
        rates.append(max(max(ends), float(np.max(np.abs(c[:, 0])))))
    return eps_t * np.array(rates)


def boundary_states(profile):
    """p, v, a, j just before and just after every breakpoint of nonzero-length regions."""
    c = [profile._derivatives[k] for k in range(4)]
    t = profile.breakpoints_s
    left, right = [], []
    for i in range(profile.region_count):
        h = t[i + 1] - t[i]
        right.append([c[k][i][0] for k in range(4)])
        left.append([np.polyval(c[k][i][::-1], h) for k in range(4)])
    return np.array(left[:-1]), np.array(right[1:])


def test_continuity_and_rest_over_1000_random_inputs():
    rng = np.random.default_rng(20030101)
    for _ in range(1000):
        travel = 10 ** rng.uniform(-2, 3)
        v, a = 10 ** rng.uniform(-1, 1), 10 ** rng.uniform(-1, 1.5)
        beta = rng.uniform(0.01, 0.5)
        profile = plan_quintic(travel, v, a, beta)
        left, right = boundary_states(profile)
        scale = np.array(
            [
                travel,
                profile.peak_velocity_m_s,
                profile.peak_acceleration_m_s2,
                profile.peak_jerk_m_s3,
            ]
        )
        # p, v, a and j continuous at every region boundary to 1e-9 relative to their peaks,
        # plus the float resolution of the absolute breakpoints
        tol = 1e-9 * scale + float_resolution(profile)
        assert np.all(np.abs(left - right) <= tol), (travel, v, a, beta)
        end = profile.end_time_s
        assert abs(profile.position(end) - travel) <= 1e-9 * travel
        assert abs(profile.velocity(end)) <= tol[1]
        assert abs(profile.acceleration(end)) <= tol[2]
        assert abs(profile.jerk(end)) <= tol[3]
        assert profile.jerk_jumps.max() <= tol[3]
        # the limits hold, and are reached unless the trip is short
        assert profile.peak_velocity_m_s <= v * (1 + 1e-12)
        assert profile.peak_acceleration_m_s2 == pytest.approx(a, rel=1e-9)
        assert profile.peak_jerk_m_s3 == pytest.approx(
            quintic_peak_jerk(profile.info["max_velocity_m_s"], a, beta), rel=1e-9
        )
        assert profile.info["velocity_reduced"] == (v * v / (a * (1 - beta)) > travel)


def test_short_trip_lowers_velocity_and_removes_cruise():
    profile = plan_quintic(2.0, 5.0, 0.75, 1 / 6)
    info = profile.info
    assert info["velocity_reduced"] and not info["acceleration_reduced"]
    # v² = D a (1 − β) when region 4 vanishes
    assert profile.peak_velocity_m_s == pytest.approx(math.sqrt(2.0 * 0.75 * 5 / 6), rel=1e-12)
    t = profile.breakpoints_s
    assert t[4] - t[3] == pytest.approx(0.0, abs=1e-12)
    assert profile.end_position_m == pytest.approx(2.0, rel=1e-12)
    assert any("too short" in note for note in info["notes"])


def test_jerk_limit_lowers_acceleration():
    # Long trip: the jerk 1.5 a²(1−β)/(β v) of a = 2 would be 2.5; the limit 1.5 lowers a.
    profile = plan_quintic(150.0, 5.0, 2.0, 1 / 6, max_jerk_m_s3=1.5)
    assert profile.info["acceleration_reduced"] and not profile.info["velocity_reduced"]
    assert profile.peak_jerk_m_s3 == pytest.approx(1.5, rel=1e-12)
    # Short trip: the lowered velocity raises the jerk, so a is lowered again.
    short = plan_quintic(2.0, 5.0, 0.75, 1 / 6, max_jerk_m_s3=1.5)
    assert short.info["acceleration_reduced"] and short.info["velocity_reduced"]
    assert short.peak_jerk_m_s3 == pytest.approx(1.5, rel=1e-9)
    assert short.end_position_m == pytest.approx(2.0, rel=1e-12)


def test_beta_zero_is_flagged_as_infinite_jerk():
    profile = plan_quintic(150.0, 5.0, 0.75, 0.0)
    assert profile.info["infinite_jerk"] and profile.infinite_jerk
    assert math.isinf(profile.peak_jerk_m_s3)
    assert profile.acceleration_jumps.max() == pytest.approx(0.75)
    # the shortest flight time: t3 = v/a, 150/5 + 5/0.75
    assert profile.duration_s == pytest.approx(30 + 5 / 0.75, rel=1e-12)
    with pytest.raises(ProfileError, match="infinite jerk"):
        plan_quintic(150.0, 5.0, 0.75, 0.0, max_jerk_m_s3=1.5)


def test_beta_half_has_no_constant_acceleration():
    profile = plan_quintic(150.0, 5.0, 0.75, 0.5)
    t = profile.breakpoints_s
    assert t[2] - t[1] == 0.0 and t[6] - t[5] == 0.0
    assert profile.end_position_m == pytest.approx(150.0, rel=1e-12)


@pytest.mark.parametrize(
    ("args", "key"),
    [
        ((0.0, 5.0, 0.75, 0.2), "travel_m"),
        ((150.0, -5.0, 0.75, 0.2), "max_velocity_m_s"),
        ((150.0, 5.0, math.nan, 0.2), "max_acceleration_m_s2"),
        ((150.0, 5.0, 0.75, 0.6), "beta"),
        ((150.0, 5.0, 0.75, "1/6"), "beta"),
    ],
)
def test_bad_inputs(args, key):
    with pytest.raises(ParameterError) as info:
        plan_quintic(*args)
    assert info.value.key == key

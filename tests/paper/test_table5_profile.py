"""Table 5 and Sec. 6: the prototype's seven-region quintic."""

import pytest

from hoistcable.planning.quintic import quintic_for

# Exact values of Eqs. (37)-(50) at β = 1/6 for Table 1: t3 = v/(a (1 − β)) = 8 s,
# t1 = β t3 = 4/3 s, t4 = t3 + (150 − 2 p3)/v = 30 s with p3 = v t3 / 2 = 20 m.
EXACT_TIMES = [4 / 3, 20 / 3, 8.0, 30.0, 94 / 3, 110 / 3, 38.0]
PRINTED_TIMES = [1.33, 6.67, 8, 30, 31.33, 36.67, 38]  # Table 5


def test_table5_times(case):
    profile = quintic_for(case.prototype.elevator)
    assert profile.breakpoints_s[1:] == pytest.approx(EXACT_TIMES, rel=1e-14)
    # Table 5 prints 2 decimals: the exact values round to the printed ones.
    assert [round(t, 2) for t in profile.breakpoints_s[1:]] == PRINTED_TIMES


def test_table5_coefficients(case):
    c = quintic_for(case.prototype.elevator).coefficients
    a, tb = 0.75, 4 / 3
    assert c[0, 4] == pytest.approx(a / (4 * tb**2), rel=1e-14)  # Eq. (48)
    assert c[0, 5] == pytest.approx(-a / (10 * tb**3), rel=1e-14)
    assert c[1, :3] == pytest.approx([0.2, 0.5, 0.375], rel=1e-13)  # p1 = 3 a tb²/20, v1 = a tb/2
    assert c[3, :2] == pytest.approx([20.0, 5.0], rel=1e-13)
    assert c[6, :3] == pytest.approx([149.8, 0.5, -0.375], rel=1e-13)
    assert (c[:, 3] == 0).all()  # C3 = 0 in every region (Eqs. 38, 41, 45)


def test_prototype_peak_jerk_under_industry_limit(case):
    profile = quintic_for(case.prototype.elevator)
    # 1.5 a_max / (β t3) = 1.5 x 0.75 / (8/6) = 0.84375 m/s³ < 1.5 m/s³ (Sec. 1).
    assert profile.peak_jerk_m_s3 == pytest.approx(0.84375, rel=1e-12)
    assert profile.peak_jerk_m_s3 < 1.5


def test_sec51_times(case):
    # Sec. 5.1: maximum acceleration at 1.33 s, maximum deceleration at 36.67 s.
    profile = quintic_for(case.prototype.elevator)
    assert profile.acceleration(4 / 3) == pytest.approx(0.75, rel=1e-12)
    assert profile.acceleration(110 / 3) == pytest.approx(-0.75, rel=1e-12)

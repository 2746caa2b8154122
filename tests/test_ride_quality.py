"""Ride metrics in the manner of ISO 18738-1 against closed forms and constructed signals."""

import math

import numpy as np
import pytest

from hoistcable.planning.metrics import (
    SAMPLE_RATE_HZ,
    isolating_filter,
    ride_quality,
    ride_quality_of_samples,
)
from hoistcable.planning.quintic import plan_quintic


def test_quintic_against_its_closed_form():
    # Eq. (48) with beta = 1/6: a rises as a_max (3 s² − 2 s³) over t1, so the peak jerk is
    # 1.5 a_max / t1 at s = 1/2; a_max is held over [t1, t2]; the cruise (a = 0) is [t3, t6 − t3]
    q = plan_quintic(150.0, 5.0, 0.75, 1 / 6)
    t = q.breakpoints_s
    r = ride_quality(q)
    # the 10 Hz filter changes a signal whose snap jumps by 6 a_max / t1² = 2.5 m/s⁴ by about
    # that jump over (2π 10 Hz)³ = 2.5e5 rad³/s³, i.e. 1e-5 m/s²: 1e-3 relative is ample
    assert r.max_acceleration_m_s2 == pytest.approx(0.75, rel=1e-3)
    assert r.max_deceleration_m_s2 == pytest.approx(0.75, rel=1e-3)
    # the plateau is [t1, t2] = 5.3 s of the 8 s phase, more than 5 %: A95 is a_max; the
    # percentile interpolates between samples of the plateau, all a_max within the filter's
    # error above
    assert r.a95_acceleration_m_s2 == pytest.approx(0.75, rel=1e-6)
    assert r.a95_deceleration_m_s2 == pytest.approx(0.75, rel=1e-6)
    assert r.max_jerk_m_s3 == pytest.approx(1.5 * 0.75 / t[1], rel=1e-3)
    # phase boundaries at the quintic's t3 and t4, to one sample
    assert r.acceleration_end_s == pytest.approx(t[3], abs=1.5 / SAMPLE_RATE_HZ)
    assert r.deceleration_start_s == pytest.approx(t[4], abs=1.5 / SAMPLE_RATE_HZ)
    # a = 0 on the cruise; what the filter carries over the boundary from a ≈ 3 a_max σ²
    # (σ = the fraction of t1 left) is below 1e-3 m/s²
    assert r.cruise_peak_to_peak_m_s2 < 1e-3


def _trip(amplitude: float, frequency_Hz: float, a_max: float = 0.75, v_c: float = 5.0):
    """Constant acceleration a_max to v_c, a cruise with a(t) = A sin(2π f t) over whole
    periods, constant deceleration to rest; one second at rest around it; sampled at 1 kHz."""
    t_a, periods = v_c / a_max, 20
    t_c = periods / frequency_Hz
    dt = 1 / SAMPLE_RATE_HZ
    t = np.arange(-1.0, 2 * t_a + t_c + 1.0 + dt / 2, dt)
    a = np.zeros_like(t)
    a[(t >= 0) & (t < t_a)] = a_max
    cruise = (t >= t_a) & (t < t_a + t_c)
    a[cruise] = amplitude * np.sin(2 * math.pi * frequency_Hz * (t[cruise] - t_a))
    a[(t >= t_a + t_c) & (t < 2 * t_a + t_c)] = -a_max
    v = np.cumsum(a) * dt
    return t, v, a


def test_constant_acceleration_phase_gives_a95_a_max():
    t, v, a = _trip(0.0, 1.0)
    r = ride_quality_of_samples(t, v, a)
    # A95 drops the top 5 % of the phase, the filter's overshoot at the steps; what is left
    # of its ringing 5 % (0.33 s) into the 6.7 s phase is exp(−2π 10 Hz 0.33 s/√2) ≈ 4e-7
    assert r.a95_acceleration_m_s2 == pytest.approx(0.75, rel=1e-6)
    assert r.a95_deceleration_m_s2 == pytest.approx(0.75, rel=1e-6)


def test_sinusoid_in_the_cruise_gives_its_peak_to_peak():
    # a 1 Hz sinusoid of amplitude 0.05 m/s² in the cruise: peak-to-peak 0.1 m/s², damped by
    # the zero-phase filter by |H|² = 1/(1 + (1/10)⁴) = 1 − 1e-4; the velocity swings by
    # A/(2π f) = 8 mm/s, far inside the 1 % band, so the whole cruise counts
    amplitude, f = 0.05, 1.0
    t, v, a = _trip(amplitude, f)
    r = ride_quality_of_samples(t, v, a)
    # the cruise also holds what the filter carries over from the steps of a_max at its
    # ends, decaying as exp(−2π 10 Hz t/√2) within a few 10 ms; the phases end where v stops
    # rising, i.e. at the steps themselves, so that part is what a passenger feels too: the
    # pure sinusoid is checked away from it, and the whole cruise bounded from below
    expected = 2 * amplitude / (1 + (f / 10) ** 4)
    filtered = isolating_filter(a)
    inner = (t > r.acceleration_end_s + 1.0) & (t < r.deceleration_start_s - 1.0)
    assert np.ptp(filtered[inner]) == pytest.approx(expected, rel=1e-4)
    assert r.cruise_peak_to_peak_m_s2 >= expected * (1 - 1e-4)


def test_filter_passes_steady_and_halves_power_at_the_corner():
    # zero-phase Butterworth run twice: gain 1 at DC, 1/2 at 10 Hz (|H| = 1/√2 once)
    t = np.arange(0, 20, 1 / SAMPLE_RATE_HZ)
    for f, gain in ((0.0, 1.0), (10.0, 0.5)):
        x = np.cos(2 * math.pi * f * t) * np.minimum(1.0, t / 2) * np.minimum(1.0, (20 - t) / 2)
        y = isolating_filter(x)
        middle = (t > 8) & (t < 12)
        assert np.max(np.abs(y[middle])) == pytest.approx(gain, rel=2e-3)


def test_profile_json_carries_the_ride_quality(capsys):
    import json

    from hoistcable.analysis.cli.commands import main

    assert main(["profile", "--json"]) == 0
    rq = json.loads(capsys.readouterr().out)["metrics"]["ride_quality"]
    # the paper's quintic: A95 = a_max = 0.75 m/s² (see the closed-form test above)
    assert rq["a95_acceleration_m_s2"] == pytest.approx(0.75, rel=1e-6)

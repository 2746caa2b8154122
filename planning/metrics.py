"""Ride metrics of any movement profile: peaks, RMS jerk and time near v_max exactly from its
polynomial pieces, and the ride-quality figures in the manner of ISO 18738-1 (lifts).

ISO 18738-1:2012 (and its predecessor ISO 18738:2003) specifies how lift ride quality is
measured, processed and reported: acceleration, jerk, vibration and sound during the
motion; it sets no limits. Its text is not public. Confirmed from public pages (ISO's
announcement of the 2012 edition, national catalogue entries, an instrument maker's
presentation of the draft): that scope, and that its vibration processing draws on the
frequency weightings of ISO 2631-1 and ISO 8041. Followed here as the standard's method is
commonly summarised, without a public text to confirm the details: the motion figures
(acceleration, deceleration, jerk) are taken of the vertical acceleration after a 10 Hz
low-pass "isolating" filter; acceleration and deceleration are reported as their maximum
and as A95, the level |a| does not exceed for 95 % of the acceleration (deceleration)
phase; the vibration of the cruise is reported peak-to-peak; the phases are delimited
from the movement itself.

Choices of this project that could not be confirmed against the standard's text:

- the filter: a second-order Butterworth at 10 Hz run forward and backward (zero phase,
  |H|² = 1/(1 + (f/10 Hz)⁴)) on samples at 1 kHz, starting and ending at rest; like any
  such filter it overshoots a step, so a jerk that jumps (ruckig, the jerk-controlled
  optima) shows a filtered maximum some 3-7 % above its plateau;
- jerk: the time derivative (central differences) of the filtered acceleration;
- the phases from the velocity: the acceleration phase runs from departure to the first
  point where the speed, having reached 99 % of its maximum, stops rising (for the
  quintic: t3); the deceleration phase from the last point where it has not yet begun to
  fall, before it finally drops below 99 %, to arrival; the cruise lies between;
- A95 is the 95th percentile of |a| over the whole phase (so a constant-acceleration
  plateau longer than 5 % of the phase gives A95 = a_max);
- cruise peak-to-peak is max − min of the filtered acceleration over the cruise, without
  the ISO 2631 frequency weighting (Wk) that the standard applies to vibration: the car's
  planned motion, not its structural vibration, is what this measures.

For a downward trip the signs follow the sense of travel.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
from numpy.polynomial import polynomial as P

from hoistcable.planning.profile import PiecewiseProfile, _derivative

__all__ = [
    "RideMetrics",
    "RideQuality",
    "isolating_filter",
    "ride_metrics",
    "ride_quality",
    "ride_quality_of_samples",
]


# -- ride quality after ISO 18738-1 ------------------------------------------------------
ISOLATING_FILTER_HZ = 10.0  # low-pass applied to the vertical acceleration before any metric
SAMPLE_RATE_HZ = 1000.0  # 100 samples a period of the filter's corner: its response is exact
CRUISE_FRACTION = 0.99  # the cruise begins where |v| stops rising after 0.99 max |v| (below)
PERCENTILE = 95.0  # A95: the level |a| stays at or below for 95 % of a phase


@dataclass(frozen=True)
class RideQuality:
    """Ride metrics of the vertical motion in the manner of ISO 18738-1 (see the module's
    docstring for what is the standard's and what is this project's choice): on the 10 Hz
    low-passed acceleration, the largest acceleration and deceleration [m/s²] and their A95
    over the acceleration and deceleration phases, the largest |jerk| [m/s³] (derivative of
    the filtered acceleration), and the peak-to-peak acceleration of the cruise [m/s²];
    the phase boundaries [s] from the velocity."""

    max_acceleration_m_s2: float
    max_deceleration_m_s2: float
    a95_acceleration_m_s2: float
    a95_deceleration_m_s2: float
    max_jerk_m_s3: float
    cruise_peak_to_peak_m_s2: float
    acceleration_end_s: float
    deceleration_start_s: float


def _butterworth_biquad(corner_Hz: float, rate_Hz: float) -> tuple[np.ndarray, np.ndarray]:
    """b, a of the second-order Butterworth low-pass by the bilinear transform with the
    corner pre-warped (|H| = 1/√2 at ``corner_Hz`` exactly)."""
    K = math.tan(math.pi * corner_Hz / rate_Hz)
    norm = 1.0 / (1.0 + math.sqrt(2.0) * K + K * K)
    b0 = K * K * norm
    return (
        np.array([b0, 2 * b0, b0]),
        np.array([1.0, 2.0 * (K * K - 1.0) * norm, (1.0 - math.sqrt(2.0) * K + K * K) * norm]),
    )


def _filter_once(b: np.ndarray, a: np.ndarray, x: np.ndarray) -> np.ndarray:
    y = np.empty_like(x)
    x1 = x2 = y1 = y2 = 0.0
    b0, b1, b2 = (float(c) for c in b)
    a1, a2 = float(a[1]), float(a[2])
    for i, xi in enumerate(x.tolist()):
        yi = b0 * xi + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2
        x2, x1, y2, y1 = x1, xi, y1, yi
        y[i] = yi
    return y


def isolating_filter(acceleration_m_s2: np.ndarray, rate_Hz: float = SAMPLE_RATE_HZ) -> np.ndarray:
    """The acceleration low-passed at 10 Hz: a second-order Butterworth run forward and
    backward (zero phase, |H|² = 1/(1 + (f/10 Hz)⁴)). The samples must start and end with
    the car at rest for long enough that the filter starts and ends at rest (a second)."""
    b, a = _butterworth_biquad(ISOLATING_FILTER_HZ, rate_Hz)
    forward = _filter_once(b, a, np.asarray(acceleration_m_s2, dtype=float))
    return _filter_once(b, a, forward[::-1])[::-1]


def ride_quality_of_samples(
    time_s: np.ndarray, velocity_m_s: np.ndarray, acceleration_m_s2: np.ndarray
) -> RideQuality:
    """:class:`RideQuality` of a movement sampled evenly (time, velocity, acceleration),
    with at least a second at rest before and after it. Acceleration means the sense of
    the movement's velocity: for a downward trip both signs flip."""
    t = np.asarray(time_s, dtype=float)
    v = np.asarray(velocity_m_s, dtype=float)
    rate = (t.size - 1) / (t[-1] - t[0])
    sense = 1.0 if v[np.argmax(np.abs(v))] >= 0 else -1.0
    a = sense * isolating_filter(acceleration_m_s2, rate)
    speed = np.abs(v)
    rising = sense * np.asarray(acceleration_m_s2, dtype=float)
    tolerance = 1e-9 * max(float(np.abs(rising).max()), 1e-300)
    near = np.flatnonzero(speed >= CRUISE_FRACTION * speed.max())
    # the first point at or after the first crossing where the speed stops rising, the last
    # point at or before the last crossing where it has not yet begun to fall
    first = int(near[0]) + int(np.argmax(rising[near[0] :] <= tolerance))
    last = int(np.flatnonzero(rising[: near[-1] + 1] >= -tolerance)[-1])
    last = max(last, first)
    moving = np.flatnonzero(speed > 0)
    start, end = int(moving[0]), int(moving[-1])
    accelerating, decelerating, cruise = (
        a[start : first + 1],
        a[last : end + 1],
        a[first : last + 1],
    )
    jerk = np.gradient(a, t)
    return RideQuality(
        max_acceleration_m_s2=float(accelerating.max()),
        max_deceleration_m_s2=float(-decelerating.min()),
        a95_acceleration_m_s2=float(np.percentile(np.abs(accelerating), PERCENTILE)),
        a95_deceleration_m_s2=float(np.percentile(np.abs(decelerating), PERCENTILE)),
        max_jerk_m_s3=float(np.abs(jerk).max()),
        cruise_peak_to_peak_m_s2=float(cruise.max() - cruise.min()),
        acceleration_end_s=float(t[first]),
        deceleration_start_s=float(t[last]),
    )


def ride_quality(profile: PiecewiseProfile, *, rest_s: float = 1.0) -> RideQuality:
    """:class:`RideQuality` of a profile, sampled at 1 kHz with ``rest_s`` at rest around it."""
    count = math.ceil((profile.duration_s + 2 * rest_s) * SAMPLE_RATE_HZ) + 1
    t = profile.start_time_s - rest_s + np.arange(count) / SAMPLE_RATE_HZ
    return ride_quality_of_samples(t, profile.velocity(t), profile.acceleration(t))


@dataclass(frozen=True)
class RideMetrics:
    """Flight time [s], peaks of |v| [m/s], |a| [m/s²], |j| [m/s³], RMS jerk [m/s³], the
    largest jump of the jerk [m/s³], the time at or above 95 % of v_max [s] and the
    :class:`RideQuality` of ISO 18738-1."""

    flight_time_s: float
    peak_velocity_m_s: float
    peak_acceleration_m_s2: float
    peak_jerk_m_s3: float
    rms_jerk_m_s3: float
    largest_jerk_jump_m_s3: float
    time_near_max_velocity_s: float
    reference_velocity_m_s: float
    ride_quality: RideQuality

    def as_dict(self) -> dict[str, float]:
        return asdict(self)


def _time_at_or_above(profile: PiecewiseProfile, level: float) -> float:
    """Total time with v(t) ≥ level, from the roots of v − level in every region."""
    c = _derivative(profile.coefficients, 1)
    total = 0.0
    for i in range(profile.region_count):
        h = profile.breakpoints_s[i + 1] - profile.breakpoints_s[i]
        if h <= 0:
            continue
        shifted = c[i].copy()
        shifted[0] -= level
        roots = (
            [r.real for r in np.roots(shifted[::-1]) if abs(r.imag) < 1e-12 and 0 < r.real < h]
            if np.any(shifted[1:])
            else []
        )
        edges = np.array([0.0, *sorted(roots), h])
        mids = 0.5 * (edges[:-1] + edges[1:])
        above = P.polyval(mids, shifted) >= -1e-12 * max(abs(level), 1.0)
        total += float(np.sum(np.diff(edges)[above]))
    return total


def _rms_jerk(profile: PiecewiseProfile) -> float:
    if profile.infinite_jerk:
        return math.inf
    c = _derivative(profile.coefficients, 3)
    integral = 0.0
    for i in range(profile.region_count):
        h = profile.breakpoints_s[i + 1] - profile.breakpoints_s[i]
        if h > 0:
            integral += float(P.polyval(h, P.polyint(P.polymul(c[i], c[i]))))
    return math.sqrt(integral / profile.duration_s)


def ride_metrics(
    profile: PiecewiseProfile, *, max_velocity_m_s: float | None = None
) -> RideMetrics:
    """The ride metrics of a profile; 95 % is taken of ``max_velocity_m_s`` (default: the
    profile's own peak velocity)."""
    reference = profile.peak_velocity_m_s if max_velocity_m_s is None else max_velocity_m_s
    return RideMetrics(
        flight_time_s=profile.duration_s,
        peak_velocity_m_s=profile.peak_velocity_m_s,
        peak_acceleration_m_s2=profile.peak_acceleration_m_s2,
        peak_jerk_m_s3=profile.peak_jerk_m_s3,
        rms_jerk_m_s3=_rms_jerk(profile),
        largest_jerk_jump_m_s3=profile.largest_jerk_jump_m_s3,
        time_near_max_velocity_s=_time_at_or_above(profile, 0.95 * reference),
        reference_velocity_m_s=reference,
        ride_quality=ride_quality(profile),
    )

"""Ride metrics of any movement profile, computed exactly from its polynomial pieces."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
from numpy.polynomial import polynomial as P

from planning.profile import PiecewiseProfile, _derivative

__all__ = ["RideMetrics", "ride_metrics"]


@dataclass(frozen=True)
class RideMetrics:
    """Flight time [s], peaks of |v| [m/s], |a| [m/s²], |j| [m/s³], RMS jerk [m/s³], the
    largest jump of the jerk [m/s³] and the time at or above 95 % of v_max [s]."""

    flight_time_s: float
    peak_velocity_m_s: float
    peak_acceleration_m_s2: float
    peak_jerk_m_s3: float
    rms_jerk_m_s3: float
    largest_jerk_jump_m_s3: float
    time_near_max_velocity_s: float
    reference_velocity_m_s: float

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
    )

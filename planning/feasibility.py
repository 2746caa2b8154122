"""Checks that a profile makes physical sense for a system: the cable stays in tension over
the whole trip, and a profile read from a file is a rest-to-rest movement of the case's car
(at rest at both ends, continuous in p, v and a, within the travel and the limits).

A profile that fails raises a :class:`ParameterError` that names the breakpoint, the key
of the case or the field of the file, so that nothing downstream (servo tables, the
simulator) gets a movement the car cannot make.
"""

from __future__ import annotations

import numpy as np

from hoistcable.planning.profile import PiecewiseProfile
from hoistcable.symbolic.checks import check_instance
from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.parameters import System
from hoistcable.symbolic.tension import check_cable_in_tension

__all__ = ["CONTINUITY_RTOL", "check_profile_fits", "check_trip_tension"]

CONTINUITY_RTOL = 1e-9  # jumps of p, v, a relative to the profile's peak |p|, |v|, |a|
# |v|, |a| and the travel may exceed the case's by this fraction: the paper's inputs have
# three digits (half a unit is up to 0.5 %), and its own profiles use that room: Table 6
# peaks at 25.45 m/s² against Table 2's 25.4 (0.18 %), Eq. (51) with Tables 1-2 travels
# 1.8 mm past the model's 2.2 m (0.08 %). Saved profiles of every variant must load.
LIMIT_RTOL = 5e-3
SAMPLES = 4001


def check_trip_tension(system: System, profile: PiecewiseProfile) -> float:
    """The lowest cable tension during ``profile`` [N]; an error naming the key that makes
    it zero or negative (see :func:`symbolic.tension.check_cable_in_tension`)."""
    check_instance("system", system, System)
    check_instance("profile", profile, PiecewiseProfile)
    # with the breakpoints, where a piecewise-linear acceleration (ruckig) has its extremes
    t = np.union1d(
        np.linspace(profile.start_time_s, profile.end_time_s, SAMPLES), profile.breakpoints_s
    )
    length = system.elevator.initial_length_m - profile.position(t)
    return check_cable_in_tension(system, t, length, profile.acceleration(t))


def check_profile_fits(system: System, profile: PiecewiseProfile, source: str = "profile") -> None:
    """A ParameterError unless ``profile`` (read from ``source``) starts and ends at rest,
    is continuous in position, velocity and acceleration at every breakpoint (relative
    :data:`CONTINUITY_RTOL`), starts at p = 0, stays within [0, travel] of ``system`` and
    within its |v| and |a| limits."""
    check_instance("system", system, System)
    check_instance("profile", profile, PiecewiseProfile)
    e = system.elevator
    names = ("position", "velocity", "acceleration")
    units = ("m", "m/s", "m/s^2")
    scales = (e.travel_m, e.max_velocity_m_s, e.max_acceleration_m_s2)
    breaks = profile.breakpoints_s
    for order, (name, unit, scale) in enumerate(zip(names, units, scales, strict=True)):
        jumps = profile.jumps(order)
        tol = CONTINUITY_RTOL * max(profile.peak_abs(order), scale)
        bad = np.flatnonzero(jumps > tol)
        if bad.size == 0:
            continue
        i = int(bad[0])
        at = f"breakpoints_s[{i}] = {breaks[i]:g} s"
        if order > 0 and i in (0, breaks.size - 1):
            edge = "start" if i == 0 else "end"
            raise ParameterError(
                f"{source}: {name} at the {edge}",
                float(jumps[i]),
                f"must be 0 {unit} (a rest-to-rest movement; at {at})",
            )
        raise ParameterError(
            f"{source}: {name} jump at {at}",
            float(jumps[i]),
            f"must be continuous: |jump| <= {tol:.3g} {unit} (relative {CONTINUITY_RTOL:g})",
        )
    start = profile.start_position_m
    if abs(start) > CONTINUITY_RTOL * e.travel_m:
        raise ParameterError(
            f"{source}: position at the start", start, "must be 0 m (p is measured from the start)"
        )
    t = np.union1d(np.linspace(profile.start_time_s, profile.end_time_s, SAMPLES), breaks)
    p = profile.position(t)
    slack = LIMIT_RTOL * e.travel_m
    k = int(np.argmax(np.maximum(p - e.travel_m, -p)))
    if p[k] > e.travel_m + slack or p[k] < -slack:
        raise ParameterError(
            f"{source}: position at t = {t[k]:g} s",
            float(p[k]),
            f"must stay in [0, {e.travel_m:g}] m, the travel of {system.name}.elevator "
            f"(to {LIMIT_RTOL:.1%})",
        )
    for value, limit, key, unit in (
        (profile.peak_velocity_m_s, e.max_velocity_m_s, "max_velocity_m_s", "m/s"),
        (profile.peak_acceleration_m_s2, e.max_acceleration_m_s2, "max_acceleration_m_s2", "m/s^2"),
    ):
        if value > limit * (1 + LIMIT_RTOL):
            raise ParameterError(
                f"{source}: peak |{key.split('_')[1]}|",
                value,
                f"must be <= {system.name}.elevator.{key} = {limit:g} {unit} (to {LIMIT_RTOL:.1%})",
            )

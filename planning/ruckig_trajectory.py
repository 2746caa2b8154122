"""Time-optimal jerk-limited rest-to-rest trajectories from ruckig, converted exactly into
the profile interface from ruckig's own phase data (constant jerk in each of seven phases,
so a piecewise-cubic position), not by sampling."""

from __future__ import annotations

import numpy as np
import ruckig

from hoistcable.planning.limits import check_positive
from hoistcable.planning.profile import PiecewiseProfile, ProfileError
from hoistcable.planning.servo import MIN_CYCLE_S
from hoistcable.symbolic.parameters import Elevator

__all__ = ["MIN_JERK_PHASE_S", "plan_ruckig", "ruckig_for"]

MIN_JERK_PHASE_S = MIN_CYCLE_S  # a_max / j_max at least the fastest servo cycle


def plan_ruckig(
    travel_m: float,
    max_velocity_m_s: float,
    max_acceleration_m_s2: float,
    max_jerk_m_s3: float,
) -> PiecewiseProfile:
    """The time-optimal rest-to-rest trajectory over ``travel_m`` under |v|, |a|, |j| limits."""
    D = check_positive("travel_m", travel_m, "m")
    v = check_positive("max_velocity_m_s", max_velocity_m_s, "m/s")
    a = check_positive("max_acceleration_m_s2", max_acceleration_m_s2, "m/s^2")
    # a jerk phase shorter than the fastest servo cycle is an acceleration step to any drive
    # (and below about 1e-6 s its breakpoints no longer resolve in float64)
    j = check_positive("max_jerk_m_s3", max_jerk_m_s3, "m/s^3", upper=a / MIN_JERK_PHASE_S)
    inp = ruckig.InputParameter(1)
    inp.current_position, inp.target_position = [0.0], [D]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [v], [a], [j]
    trajectory = ruckig.Trajectory(1)
    try:
        result = ruckig.Ruckig(1).calculate(inp, trajectory)
    except (RuntimeError, ruckig.RuckigError) as error:
        first = str(error).strip().splitlines()[0] if str(error).strip() else type(error).__name__
        raise ProfileError(f"ruckig could not plan the trajectory: {first}") from None
    if result not in (ruckig.Result.Working, ruckig.Result.Finished):
        raise ProfileError(f"ruckig could not plan the trajectory: {result}")
    phases = trajectory.profiles[0][0]
    durations, rows = [], []
    for part in (phases.brake, phases):
        for k, h in enumerate(part.t):
            if part is phases.brake and h <= 0:
                continue
            durations.append(h)
            rows.append([part.p[k], part.v[k], part.a[k] / 2.0, part.j[k] / 6.0])
    breakpoints = np.concatenate(([0.0], np.cumsum(durations)))
    info = {
        "planner": f"ruckig {getattr(ruckig, '__version__', '')}".strip(),
        "travel_m": D,
        "max_velocity_m_s": v,
        "max_acceleration_m_s2": a,
        "max_jerk_m_s3": j,
        "ruckig_duration_s": trajectory.duration,
    }
    return PiecewiseProfile(breakpoints, np.array(rows), kind="ruckig", info=info)


def ruckig_for(elevator: Elevator, max_jerk_m_s3: float) -> PiecewiseProfile:
    """ruckig over an elevator's travel at its v_max and a_max."""
    return plan_ruckig(
        elevator.travel_m, elevator.max_velocity_m_s, elevator.max_acceleration_m_s2, max_jerk_m_s3
    )

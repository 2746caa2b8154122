"""The seven-region movement profile of Sec. 6 (Eqs. 36-50): a quintic position in every
region, continuous jerk, symmetric acceleration and deceleration.

Regions (Table 4): 1 jerk up to a_max, 2 constant a_max, 3 jerk down to a = 0 at v_max,
4 cruise, 5-7 the mirror image. Regions 1, 3, 5, 7 last β of the acceleration time
t3 − t0 = v_max / (a_max (1 − β)) (Eqs. 37, 48).
"""

from __future__ import annotations

import math

import numpy as np

from hoistcable.planning.limits import check_instance, check_positive, check_range
from hoistcable.planning.profile import PiecewiseProfile, ProfileError
from hoistcable.symbolic.parameters import Elevator

__all__ = ["PAPER_BETA", "plan_quintic", "quintic_for", "quintic_peak_jerk"]

PAPER_BETA = 1.0 / 6.0  # t2 = 4 t1 (Sec. 6)


def quintic_peak_jerk(max_velocity_m_s: float, max_acceleration_m_s2: float, beta: float) -> float:
    """Peak |jerk| of the quintic: 1.5 a_max / (β (t3 − t0)) = 1.5 a² (1 − β) / (β v).

    From Eq. (39) with Eq. (48): j = 24 C4 τ + 60 C5 τ² peaks at the middle of region 1.
    """
    if beta == 0:
        return math.inf
    a, v = max_acceleration_m_s2, max_velocity_m_s
    return 1.5 * a * a * (1.0 - beta) / (beta * v)


def plan_quintic(
    travel_m: float,
    max_velocity_m_s: float,
    max_acceleration_m_s2: float,
    beta: float = PAPER_BETA,
    *,
    max_jerk_m_s3: float | None = None,
) -> PiecewiseProfile:
    """The rest-to-rest quintic profile over ``travel_m`` (Sec. 6).

    When the travel is too short to reach v_max (twice the acceleration distance
    v_max (t3 − t0)/2 exceeds it), the peak velocity is lowered until region 4 vanishes,
    keeping a_max and β. With ``max_jerk_m_s3`` the peak jerk of Eq. (39) is held too,
    by lowering a_max where needed (for a short trip the lowered velocity raises the jerk).
    β = 0 is allowed and flagged: the acceleration then jumps (infinite jerk).
    ``info`` records what was asked for, what was used and why.
    """
    D = check_positive("travel_m", travel_m, "m")
    v = v_req = check_positive("max_velocity_m_s", max_velocity_m_s, "m/s")
    a = a_req = check_positive("max_acceleration_m_s2", max_acceleration_m_s2, "m/s^2")
    beta = check_range("beta", beta, 0.0, 0.5)
    notes = []
    j_max = None
    if max_jerk_m_s3 is not None:
        j_max = check_positive("max_jerk_m_s3", max_jerk_m_s3, "m/s^3")
        if beta == 0:
            raise ProfileError("beta = 0 gives infinite jerk; it cannot meet max_jerk_m_s3")
        if quintic_peak_jerk(v, a, beta) > j_max:
            a = math.sqrt(j_max * beta * v / (1.5 * (1.0 - beta)))
            notes.append(f"a_max lowered to {a:.6g} m/s^2 to keep the jerk at {j_max:g} m/s^3")
    if v * v / (a * (1.0 - beta)) > D:  # 2 p3 > travel, with p3 = v (t3 − t0) / 2
        v = math.sqrt(D * a * (1.0 - beta))
        notes.append(f"travel too short for v_max: peak velocity lowered to {v:.6g} m/s")
        if j_max is not None and quintic_peak_jerk(v, a, beta) > j_max * (1 + 1e-12):
            a = (j_max**2 * beta**2 * D / (2.25 * (1.0 - beta))) ** (1.0 / 3.0)
            v = math.sqrt(D * a * (1.0 - beta))
            notes.append(
                f"and a_max lowered to {a:.6g} m/s^2, v to {v:.6g} m/s, to keep the jerk limit"
            )
    if beta == 0:
        notes.append("beta = 0: the acceleration jumps at t0, t2, t4 and t6 (infinite jerk)")

    T = v / (a * (1.0 - beta))  # t3 − t0, Eq. (48)
    tb, tc = beta * T, (1.0 - 2.0 * beta) * T
    cruise = max(D / v - T, 0.0)  # Eq. (50): t4 − t3 = (p7 − 2 p3) / v, with p3 = v T / 2
    k4 = a / (4.0 * tb**2) if tb > 0 else 0.0  # C4^(1), Eq. (48)
    k5 = -a / (10.0 * tb**3) if tb > 0 else 0.0  # C5^(1), Eq. (48)
    shapes = [  # C2..C5 of each region; C0, C1 follow from continuity (Eqs. 42, 45)
        (0.0, 0.0, k4, k5),
        (a / 2, 0.0, 0.0, 0.0),
        (a / 2, 0.0, -k4, -k5),  # Eq. (46) with C3 = 0 (docs/errata.md)
        (0.0, 0.0, 0.0, 0.0),
        (0.0, 0.0, -k4, -k5),  # Eq. (49)
        (-a / 2, 0.0, 0.0, 0.0),
        (-a / 2, 0.0, k4, k5),
    ]
    durations = [tb, tc, tb, cruise, tb, tc, tb]
    coefficients = np.zeros((7, 6))
    p0 = v0 = 0.0
    for i, (shape, h) in enumerate(zip(shapes, durations, strict=True)):
        c = np.array([p0, v0, *shape])
        coefficients[i] = c
        p0 = float(np.polyval(c[::-1], h))
        v0 = float(np.polyval((c[1:] * np.arange(1, 6))[::-1], h))
    breakpoints = np.concatenate(([0.0], np.cumsum(durations)))
    info = {
        "planner": "seven-region quintic, Sec. 6",
        "beta": beta,
        "travel_m": D,
        "requested_max_velocity_m_s": v_req,
        "requested_max_acceleration_m_s2": a_req,
        "max_velocity_m_s": v,
        "max_acceleration_m_s2": a,
        "max_jerk_m_s3": j_max,
        "velocity_reduced": v < v_req,
        "acceleration_reduced": a < a_req,
        "infinite_jerk": beta == 0,
        "notes": notes,
    }
    return PiecewiseProfile(breakpoints, coefficients, kind="quintic", info=info)


def quintic_for(
    elevator: Elevator, beta: float = PAPER_BETA, *, max_jerk_m_s3: float | None = None
) -> PiecewiseProfile:
    """The quintic over an elevator's travel at its v_max and a_max (Table 5 for Table 1)."""
    check_instance("elevator", elevator, Elevator)
    return plan_quintic(
        elevator.travel_m,
        elevator.max_velocity_m_s,
        elevator.max_acceleration_m_s2,
        beta,
        max_jerk_m_s3=max_jerk_m_s3,
    )

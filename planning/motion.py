"""The car motion a profile prescribes, as the CasADi Function the cable simulator takes:
l(t) = l0 − p(t), l̇ = −v, l̈ = −a (Sec. 6, ERRATA)."""

from __future__ import annotations

import casadi as ca

from planning.profile import PiecewiseProfile

__all__ = ["car_motion"]


def car_motion(profile: PiecewiseProfile, initial_length_m: float) -> ca.Function:
    """``motion(t) -> (l, l_dot, l_ddot)`` for a cable of length l0 at the start."""
    t = ca.SX.sym("t")
    p, v, a, _ = profile.casadi_expressions(t)
    return ca.Function(
        "motion", [t], [initial_length_m - p, -v, -a], ["t"], ["l", "l_dot", "l_ddot"]
    )

"""The car motion a profile prescribes, as the CasADi Function the cable simulator takes:
l(t) = l0 − p(t), l̇ = −v, l̈ = −a (Sec. 6, docs/errata.md)."""

from __future__ import annotations

import casadi as ca

from hoistcable.planning.limits import check_instance, check_positive
from hoistcable.planning.profile import PiecewiseProfile
from hoistcable.symbolic.errors import ParameterError

__all__ = ["car_motion"]


def car_motion(profile: PiecewiseProfile, initial_length_m: float) -> ca.Function:
    """``motion(t) -> (l, l_dot, l_ddot)`` for a cable of length l0 at the start."""
    check_instance("profile", profile, PiecewiseProfile)
    check_positive("initial_length_m", initial_length_m, "m")
    if profile.travel_m >= initial_length_m:
        raise ParameterError(
            "initial_length_m",
            initial_length_m,
            f"must be > the profile's travel {profile.travel_m:g} m, so that the cable keeps "
            "a length",
        )
    t = ca.SX.sym("t")
    p, v, a, _ = profile.casadi_expressions(t)
    return ca.Function(
        "motion", [t], [initial_length_m - p, -v, -a], ["t"], ["l", "l_dot", "l_ddot"]
    )

"""Checks of planner inputs: each bad value raises a ParameterError naming it (the checks
themselves live in :mod:`symbolic.checks`, shared with the physics layer)."""

from __future__ import annotations

from hoistcable.symbolic.checks import check_count, check_instance, check_positive, check_range

__all__ = [
    "PASSENGER_JERK_M_S3",
    "check_count",
    "check_instance",
    "check_positive",
    "check_range",
]

PASSENGER_JERK_M_S3 = 1.5  # the jerk passengers tolerate (Sec. 1)

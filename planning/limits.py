"""Checks of planner inputs: each bad value raises a ParameterError naming it."""

from __future__ import annotations

import math

from symbolic.errors import ParameterError

__all__ = ["check_positive", "check_range"]


def _number(name: str, value: object, allowed: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ParameterError(name, value, f"{allowed}, got a {type(value).__name__}")
    if not math.isfinite(value):
        raise ParameterError(name, value, allowed)
    return float(value)


def check_positive(name: str, value: object, unit: str) -> float:
    """``value`` as a float, or a ParameterError unless it is finite and > 0."""
    allowed = f"must be a finite number > 0 [{unit}]"
    x = _number(name, value, allowed)
    if x <= 0:
        raise ParameterError(name, value, allowed)
    return x


def check_range(name: str, value: object, lo: float, hi: float, unit: str = "") -> float:
    """``value`` as a float, or a ParameterError unless lo <= value <= hi."""
    allowed = f"must be in [{lo:g}, {hi:g}]" + (f" [{unit}]" if unit else "")
    x = _number(name, value, allowed)
    if not lo <= x <= hi:
        raise ParameterError(name, value, allowed)
    return x

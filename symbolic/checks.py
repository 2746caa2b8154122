"""Checks of function arguments: each bad value raises a ParameterError naming the argument,
its value and what is allowed, so that the Python API answers like the command line."""

from __future__ import annotations

import math
import typing
from typing import Any

from hoistcable.symbolic.errors import ParameterError

__all__ = ["check_count", "check_instance", "check_positive", "check_range"]


def _number(name: str, value: object, allowed: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ParameterError(name, value, f"{allowed}, got a {type(value).__name__}")
    try:
        x = float(value)
    except OverflowError:  # an int beyond float range
        raise ParameterError(name, value, allowed) from None
    if not math.isfinite(x):
        raise ParameterError(name, value, allowed)
    return x


def check_positive(name: str, value: object, unit: str, *, upper: float = math.inf) -> float:
    """``value`` as a float, or a ParameterError unless it is finite, > 0 and <= ``upper``."""
    bound = "" if math.isinf(upper) else f" and <= {upper:g}"
    allowed = f"must be a finite number > 0{bound} [{unit}]"
    x = _number(name, value, allowed)
    if not 0 < x <= upper:
        raise ParameterError(name, value, allowed)
    return x


def check_range(name: str, value: object, lo: float, hi: float, unit: str = "") -> float:
    """``value`` as a float, or a ParameterError unless lo <= value <= hi."""
    allowed = f"must be in [{lo:g}, {hi:g}]" + (f" [{unit}]" if unit else "")
    x = _number(name, value, allowed)
    if not lo <= x <= hi:
        raise ParameterError(name, value, allowed)
    return x


def check_count(name: str, value: object, lo: int = 1, hi: int | None = None, why: str = "") -> int:
    """``value`` as an int, or a ParameterError unless it is a whole number in [lo, hi]."""
    allowed = f"must be a whole number >= {lo}" if hi is None else f"must be in [{lo}, {hi}]"
    allowed += f" ({why})" if why else ""
    if isinstance(value, bool) or not isinstance(value, int):
        raise ParameterError(name, value, f"{allowed}, got a {type(value).__name__}")
    if value < lo or (hi is not None and value > hi):
        raise ParameterError(name, value, allowed)
    return value


def check_instance(name: str, value: Any, cls: Any) -> Any:
    """``value`` itself, or a ParameterError unless it is an instance of ``cls`` (a class,
    a tuple or a union of classes)."""
    if not isinstance(value, cls):
        classes = cls if isinstance(cls, tuple) else typing.get_args(cls) or (cls,)
        wanted = " or ".join(c.__name__ for c in classes)
        raise ParameterError(
            name, f"<{type(value).__name__}>", f"must be a {wanted}, got a {type(value).__name__}"
        )
    return value

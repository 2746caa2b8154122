"""Profiles by name, as the CLI asks for them: ``quintic``, ``ruckig`` or a saved JSON file,
for the prototype or the model."""

from __future__ import annotations

from pathlib import Path

from planning.profile import PiecewiseProfile
from planning.quintic import PAPER_BETA, quintic_for
from planning.ruckig_trajectory import plan_ruckig
from planning.scaled import MODEL_VARIANTS, model_profile
from symbolic.errors import ParameterError
from symbolic.parameters import Case

__all__ = ["KINDS", "TARGETS", "named_profile"]

KINDS = ("quintic", "ruckig")
TARGETS = ("prototype", "model")


def _quintic(case: Case, target: str, variant: str, beta: float) -> PiecewiseProfile:
    if target == "prototype":
        return quintic_for(case.prototype.elevator, beta)
    return model_profile(case, variant, beta)


def named_profile(
    case: Case,
    kind: str = "quintic",
    target: str = "prototype",
    *,
    variant: str = "table6",
    beta: float = PAPER_BETA,
    max_jerk_m_s3: float | None = None,
) -> PiecewiseProfile:
    """The profile of ``kind`` (``quintic``, ``ruckig`` or a path to a saved profile) for
    ``target``.

    The model's quintic is the prototype's scaled by Eq. (51) (``variant``, see
    :mod:`planning.scaled`). The default ``table6`` is what the paper ran, and it travels
    exactly the model's 2.2 m; ``eq51`` with Tables 1-2 travels 2.2018 m, 1.8 mm past the
    model's l_end, because l0m/l0p = 2.51/171 is not the travel ratio 2.2/150. ruckig gets the quintic's peak |v| and |a| and, unless
    ``max_jerk_m_s3`` is given, its peak jerk: the same limits, so the two compare fairly.
    """
    if target not in TARGETS:
        raise ParameterError("target", target, "must be 'prototype' or 'model'")
    if variant not in MODEL_VARIANTS:
        raise ParameterError("variant", variant, f"must be one of {', '.join(MODEL_VARIANTS)}")
    if kind == "quintic":
        return _quintic(case, target, variant, beta)
    if kind == "ruckig":
        quintic = _quintic(case, target, variant, beta)
        jerk = quintic.peak_jerk_m_s3 if max_jerk_m_s3 is None else max_jerk_m_s3
        return plan_ruckig(
            quintic.travel_m, quintic.peak_velocity_m_s, quintic.peak_acceleration_m_s2, jerk
        )
    path = Path(kind)
    if path.suffix == ".json":
        return PiecewiseProfile.load(path)
    raise ParameterError("kind", kind, "must be 'quintic', 'ruckig' or a saved profile FILE.json")

"""The operating mode from the rope's estimated and predicted sway: normal, reduced-speed or
park, with hysteresis, and the cautious mode when the estimate is void.

Thresholds (:class:`~symbolic.operation.Operation`): reduced-speed from
``reduced_speed_fraction`` of the clearance, park from ``park_fraction``. The level a sample
asks for is the highest whose threshold the larger of the estimated and the predicted sway
reaches; a higher level is taken at once, a lower one only when every sample has asked for
it (or lower) for ``hysteresis_s``. A void estimate asks for reduced-speed at least: the
rope's state is not known, so the car must not run at full speed into a swaying rope, and
a park already decided stands.
"""

from __future__ import annotations

from dataclasses import dataclass

from hoistcable.symbolic.operation import Operation

__all__ = ["DECISIONS", "Decision", "DecisionRule"]

DECISIONS = ("normal", "reduced-speed", "park")


@dataclass(frozen=True)
class Decision:
    """The advised mode at one time and why."""

    time_s: float
    decision: str
    reason: str


class DecisionRule:
    """The state machine of the module docstring."""

    def __init__(self, operation: Operation) -> None:
        self.operation = operation
        self.level = 0
        self._below_since: float | None = None  # when the samples began to ask for less

    def _asked(self, sway_m: float, predicted_m: float) -> tuple[int, str]:
        op = self.operation
        largest = max(sway_m, predicted_m)
        words = f"rope sway {sway_m:.3g} m, predicted {predicted_m:.3g} m within {op.horizon_s:g} s"
        if largest >= op.park_m:
            return 2, f"{words}: >= {op.park_m:.3g} m, {op.park_fraction:g} of the clearance"
        if largest >= op.reduced_speed_m:
            return 1, (
                f"{words}: >= {op.reduced_speed_m:.3g} m, {op.reduced_speed_fraction:g} of the "
                "clearance"
            )
        return 0, f"{words}: below {op.reduced_speed_m:.3g} m"

    def decide(self, time_s: float, sway_m: float, predicted_m: float, void: str = "") -> Decision:
        """The mode at ``time_s`` from the estimated and predicted sway [m]; ``void`` the
        reason the estimate cannot be trusted, if it cannot."""
        if void:
            asked, reason = max(1, self.level), f"estimate void: {void}"
        else:
            asked, reason = self._asked(sway_m, predicted_m)
        if asked >= self.level:
            self.level, self._below_since = asked, None
            return Decision(time_s, DECISIONS[self.level], reason)
        if self._below_since is None:
            self._below_since = time_s
        waited = time_s - self._below_since
        if waited >= self.operation.hysteresis_s:
            self.level, self._below_since = asked, None
            return Decision(time_s, DECISIONS[self.level], reason)
        return Decision(
            time_s,
            DECISIONS[self.level],
            f"holding {DECISIONS[self.level]} ({waited:.0f} s of {self.operation.hysteresis_s:g} s "
            f"below its threshold): {reason}",
        )

"""How a lift is run under rope sway: the ``[operation]`` table of a case file.

The rope-sway monitor (:mod:`analysis.monitor`) turns its estimate of the rope's sway into
an operating mode with these thresholds and its Kalman filter (:mod:`symbolic.estimator`)
takes its noise levels from here. Every default is an assumption, stated with its field:
give the shaft's, the sensors' and the operator's own values where there are any.

    clearance_m            rope to shaft wall (or to the nearest obstacle) at rest
    reduced_speed_fraction the decision is reduced-speed from this fraction of the clearance
    park_fraction          and park from this fraction
    horizon_s              the prediction's horizon (the car stays or completes its trip)
    hysteresis_s           a decision steps down only after this long below its threshold
    max_gap_s              a stream silent for longer than this voids the estimate
    acceleration_noise_m_s2  a building accelerometer's noise and unmodelled motion (RMS)
    displacement_noise_m   a building displacement sensor's (RMS)
    rope_sensor_noise_m    a rope displacement sensor's (RMS)
    building_sway_rms_m    the building's first mode at the machine room, stationary RMS:
                           sets the filter's process noise, q = 4 ζ_b ω_b³ σ²
    building_damping_ratio ζ_b of the building's first mode
    rope_process_rms_m     the rope's sway that unmodelled forcing alone would keep up (RMS
                           per mode): the filter's trust in its own model of the rope
    initial_rope_sway_m    the rope's sway at the monitor's start (RMS per mode)
    monitor_modes          m, the rope modes the monitor keeps
    max_jerk_m_s3          the jerk of the trip the monitor predicts to the destination (the
                           car's velocity and acceleration limits are the prototype's)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.parameters import _Checked, _param

__all__ = ["MONITOR_PARENT_MODES", "Operation", "operation_from_mapping"]

# the monitor's rope model: the layered basis's frozen frequencies to 1e-7 at this n (the
# sway study's), reduced to monitor_modes
MONITOR_PARENT_MODES = 22


@dataclass(frozen=True, kw_only=True)
class Operation(_Checked):
    """The monitor's thresholds and noise levels (module docstring), SI units."""

    clearance_m: float = _param("m", default=0.2, doc="rope to shaft wall; assumed")
    reduced_speed_fraction: float = _param("", default=0.5)
    park_fraction: float = _param("", default=0.8)
    horizon_s: float = _param("s", default=60.0)
    hysteresis_s: float = _param("s", default=300.0)
    max_gap_s: float = _param("s", default=1.0)
    acceleration_noise_m_s2: float = _param("m/s^2", default=0.005)
    displacement_noise_m: float = _param("m", default=0.005)
    rope_sensor_noise_m: float = _param("m", default=0.005)
    building_sway_rms_m: float = _param("m", default=0.1)
    building_damping_ratio: float = _param("", default=0.02)
    rope_process_rms_m: float = _param("m", "nonnegative", default=0.005)
    initial_rope_sway_m: float = _param("m", default=0.01)
    monitor_modes: int = _param("", "count", default=6)
    max_jerk_m_s3: float = _param("m/s^3", default=1.0)

    def _check_relations(self) -> None:
        if self.park_fraction > 1:
            raise ParameterError(
                "park_fraction",
                self.park_fraction,
                "must be in (0, 1]: a fraction of the clearance",
            )
        if self.building_damping_ratio >= 1:
            raise ParameterError(
                "building_damping_ratio", self.building_damping_ratio, "must be in (0, 1)"
            )
        if self.reduced_speed_fraction >= self.park_fraction:
            raise ParameterError(
                "reduced_speed_fraction",
                self.reduced_speed_fraction,
                f"must be < park_fraction = {self.park_fraction}",
            )
        if self.monitor_modes > MONITOR_PARENT_MODES:
            raise ParameterError(
                "monitor_modes",
                self.monitor_modes,
                f"must be a whole number in [1, {MONITOR_PARENT_MODES}], the modes of the "
                "monitor's rope model",
            )

    @property
    def reduced_speed_m(self) -> float:
        """The displacement from which the decision is reduced-speed [m]."""
        return self.reduced_speed_fraction * self.clearance_m

    @property
    def park_m(self) -> float:
        """The displacement from which the decision is park [m]."""
        return self.park_fraction * self.clearance_m


def operation_from_mapping(data: Any) -> Operation:
    """The ``[operation]`` table of a case file (one-line errors ``operation.NAME``)."""
    from hoistcable.symbolic.config import build

    return build(Operation, data, "operation.")

"""The rope-sway monitor: samples in, the rope's estimated sway and the advised mode out.

Each sample of a building or rope sensor moves the estimate to its time
(:class:`~symbolic.estimator.RopeEstimator`, predict in steps of at most ``max_step_s`` with
the car's latest position and rate, then update with the sample) and gives one row: the
largest rope displacement relative to the shaft wall and where, the largest that the mean
motion reaches over the horizon with the car standing where it is, and the decision
(:mod:`analysis.monitor.decisions`); with the car's destination, the largest if it
completes its trip too. A car or load sample moves the car or switches the model. The
estimate is void, and the decision cautious, for the reasons of ``docs/monitor.md``: a
silent stream, an unreadable line, a sample that goes back in time, no car position yet,
a car outside the served floors, no sensor that can measure.

The monitor is advisory: it never replaces the lift's safety chain.

The rope model: the layered basis of
:data:`~symbolic.operation.MONITOR_PARENT_MODES` functions (the sway study's),
reduced to ``operation.monitor_modes`` frozen modes, over the rope lengths of the building's
served floors, the car's mass and the tension with the constant ``load_kg``.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hoistcable.analysis.monitor.decisions import Decision, DecisionRule
from hoistcable.analysis.monitor.streams import Sample, Stream
from hoistcable.analysis.sway.study import DEFAULT_BAND
from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.estimator import Observability, RopeEstimator, Sensor
from hoistcable.symbolic.operation import MONITOR_PARENT_MODES
from hoistcable.symbolic.parameters import Case, System
from hoistcable.symbolic.reduced import reduced_model

__all__ = ["ADVISORY", "COLUMNS", "Monitor", "MonitorRow", "building_system"]

ADVISORY = (
    "advisory only: this monitor estimates the rope's sway and advises a mode; it never "
    "replaces the lift's safety chain"
)
COLUMNS = (
    "time_s",
    "rope_max_displacement_m",
    "rope_max_at_m",
    "predicted_peak_m",
    "decision",
    "reason",
)
PREDICTION_INTERVAL_S = 1.0  # the horizon's prediction is renewed at most this often


def building_system(case: Case, load_kg: float = 0.0) -> System:
    """The prototype over its building's served floors (the rope from the highest floor's
    length to the lowest's) with ``load_kg`` in the car: m_e and T0 grow in proportion
    (T0 = m_e g for the case's own ratio T0/m_e)."""
    b, e = case.building, case.prototype.elevator
    if not (math.isfinite(load_kg) and load_kg >= 0):
        raise ParameterError("--load", load_kg, "must be a finite mass >= 0 [kg]")
    shortest = float(b.rope_length_m(b.highest_served_floor))
    longest = float(b.rope_length_m(b.lowest_served_floor))
    factor = (e.car_mass_kg + load_kg) / e.car_mass_kg
    elevator = dataclasses.replace(
        e,
        initial_length_m=longest,
        final_length_m=shortest,
        car_mass_kg=e.car_mass_kg + load_kg,
        nominal_tension_N=e.nominal_tension_N * factor,
    )
    return dataclasses.replace(case.prototype, elevator=elevator)


@dataclass(frozen=True)
class MonitorRow:
    """One output row (:data:`COLUMNS`), with the standard deviation of the largest
    displacement there, the estimate's state and its variances (``--state``)."""

    time_s: float
    rope_max_displacement_m: float
    rope_max_at_m: float
    predicted_peak_m: float
    decision: str
    reason: str
    std_m: float
    state: np.ndarray = field(repr=False)
    variance: np.ndarray = field(repr=False)

    def fields(self, state: bool = False) -> list[str]:
        out = [
            f"{self.time_s:.6g}",
            f"{self.rope_max_displacement_m:.6g}",
            f"{self.rope_max_at_m:.6g}",
            f"{self.predicted_peak_m:.6g}",
            self.decision,
            '"' + self.reason.replace('"', "'") + '"',
        ]
        if state:
            numbers = [self.std_m, *self.state, *self.variance]
            out += [f"{v:.6g}" for v in numbers]
        return out


@dataclass
class _Car:
    time_s: float
    length_m: float
    rate_m_s: float
    acceleration_m_s2: float
    destination_floor: float | None = None

    @property
    def moving(self) -> bool:
        return self.rate_m_s != 0 or self.acceleration_m_s2 != 0


class Monitor:
    """The monitor of the module docstring for ``case`` (its building, operation and
    prototype) and ``sensors`` (in the order of the streams' sensor indices)."""

    def __init__(
        self,
        case: Case,
        sensors: Iterable[Sensor],
        *,
        load_kg: float = 0.0,
        modes: int | None = None,
        max_step_s: float = 0.1,
    ) -> None:
        self.case = case
        self.operation = op = case.operation
        self.building = case.building
        self.load_kg = float(load_kg)
        self._modes = op.monitor_modes if modes is None else modes
        self.sensors = tuple(sensors)
        self._max_step_s = max_step_s
        self._models: dict[float, tuple] = {}
        self.set_load(self.load_kg)
        self.rule = DecisionRule(op)
        self.x, self.P = self.estimator.initial()
        self.time_s: float | None = None
        self.car: _Car | None = None
        self.last: dict[int, float] = {}
        self.void: dict[str, str] = {}  # the reasons, by what caused them
        self.decisions: list[Decision] = []
        self.voids: list[dict] = []
        self.largest = {"displacement_m": 0.0, "time_s": None, "at_m": None}
        self._prediction = (-math.inf, 0.0)
        self.samples = 0

    def set_load(self, load_kg: float) -> None:
        """Run the filter on the rope with ``load_kg`` in the car (built once per load, to
        the kilogram); the estimate carries over, the modes of the two tensions being
        nearly the same."""
        key = round(float(load_kg))
        if key not in self._models:
            b = self.building
            system = building_system(self.case, key)
            parent = CableModel(
                system, MONITOR_PARENT_MODES, "layered", damping_ratio=b.damping_ratio
            )
            reduced = reduced_model(parent, self._modes)
            estimator = RopeEstimator(
                reduced, b, self.operation, self.sensors, max_step_s=self._max_step_s
            )
            self._models[key] = (reduced, estimator)
        self.reduced, self.estimator = self._models[key]
        # CasADi's virtual machine: compiled, a step was only 2.3x faster (0.29 ms against
        # 0.68 ms, the call's own overhead dominates) for a compilation of seconds per case
        self.step = self.estimator.step
        self.load_kg = float(key)

    # -- the car -----------------------------------------------------------------------
    @property
    def lengths_m(self) -> tuple[float, float]:
        """The rope's shortest and longest length over the served floors."""
        e = self.reduced.parent.system.elevator
        return e.final_length_m, e.initial_length_m

    def car_length_m(self, values: dict[str, float]) -> float:
        b = self.building
        if "floor" in values:
            return float(b.rope_length_m(values["floor"]))
        z = float(b.floor_level_m(b.lowest_served_floor)) + values["height_m"]
        return b.machine_room_height_m - z

    def _move_car(self, sample: Sample, name: str) -> None:
        values = sample.values
        if values is None:
            self.void["car"] = f"line {sample.line} of {name}: {sample.problem}"
            return
        t = sample.time_s
        if self.car is not None and t < self.car.time_s:
            self.void["car"] = f"{name} went back in time from {self.car.time_s:g} to {t:g} s"
            return
        l = self.car_length_m(values)
        lo, hi = self.lengths_m
        self.void.pop("car", None)
        if not lo * (1 - 1e-9) <= l <= hi * (1 + 1e-9):
            self.void["car"] = (
                f"the {name} stream puts the car at a rope length of {l:.4g} m, outside the served "
                f"floors' {lo:.4g}-{hi:.4g} m"
            )
            l = min(max(l, lo), hi)
        if "velocity_m_s" in values:  # commanded, upwards positive: l̇ = −v
            rate = -values["velocity_m_s"]
            acceleration = -values.get("acceleration_m_s2", 0.0)
        elif self.car is not None and t > self.car.time_s:
            rate, acceleration = (l - self.car.length_m) / (t - self.car.time_s), 0.0
        else:
            rate, acceleration = 0.0, 0.0
        self.car = _Car(t, l, rate, acceleration, values.get("destination_floor"))

    def car_at(self, time_s: float) -> np.ndarray:
        """(l, l̇, l̈) at ``time_s`` from the latest car sample, the acceleration held (the
        rate held without a commanded one), the car stopping at the served floors' ends."""
        c = self.car
        tau = max(time_s - c.time_s, 0.0)
        l = c.length_m + c.rate_m_s * tau + 0.5 * c.acceleration_m_s2 * tau**2
        rate = c.rate_m_s + c.acceleration_m_s2 * tau
        lo, hi = self.lengths_m
        if not lo <= l <= hi:
            return np.array([min(max(l, lo), hi), 0.0, 0.0])
        return np.array([l, rate, c.acceleration_m_s2])

    # -- the estimate ------------------------------------------------------------------
    def observability(self) -> Observability:
        """Which rope modes the sensors see with the car where it is (at the longest rope
        before the first car sample)."""
        l = self.car.length_m if self.car is not None else self.lengths_m[1]
        return self.estimator.observability(l)

    def _advance(self, time_s: float, measurement: np.ndarray, available: np.ndarray) -> None:
        """Predict to ``time_s`` in steps of at most ``max_step_s``, updating at the end."""
        k = len(self.sensors)
        t = self.time_s
        total = time_s - t
        count = max(1, math.ceil(total / self.estimator.max_step_s - 1e-9))
        dt = total / count
        for i in range(count):
            last = i == count - 1
            x, P, _ = self.step(
                self.x,
                self.P,
                measurement if last else np.zeros(k),
                available if last else np.zeros(k),
                self.car_at(t + i * dt),
                dt,
            )
            self.x, self.P = np.asarray(x).ravel(), np.asarray(P)
        self.time_s = time_s

    def _void_reason(self, time_s: float, names: list[str]) -> str:
        silent = [
            f"{names[k]} silent for {time_s - last:.3g} s"
            for k, last in self.last.items()
            if time_s - last > self.operation.max_gap_s
        ]
        if self.car is None:
            silent.append("no car position yet")
        elif self.car.moving and time_s - self.car.time_s > self.operation.max_gap_s:
            silent.append(f"the moving car's position is {time_s - self.car.time_s:.3g} s old")
        return "; ".join([*self.void.values(), *silent])

    def process(self, sample: Sample, streams: list[Stream]) -> MonitorRow | None:
        """One sample: a car sample moves the car (no row); a sensor sample gives a row."""
        self.samples += 1
        stream = streams[sample.stream]
        names = [s.name for s in streams]
        if stream.kind == "car":
            self._move_car(sample, stream.name)
            return None
        if stream.kind == "load":
            if sample.values is None or not 0 <= sample.values["load_kg"] < 1e6:
                self.void["load"] = (
                    f"line {sample.line} of the load: {sample.problem or 'not a mass'}"
                )
            else:
                self.void.pop("load", None)
                self.set_load(sample.values["load_kg"])
            return None
        k = self._sensor_index(sample.stream, streams)
        t = sample.time_s
        self.void.pop(stream.name, None)
        if self.time_s is None:
            self.time_s = t
            for j, s in enumerate(streams):
                if s.is_sensor:
                    self.last[j] = t
        if sample.values is None:
            self.void[stream.name] = f"line {sample.line} of {stream.name}: {sample.problem}"
        elif t < self.time_s:
            self.void[stream.name] = (
                f"{stream.name} went back in time from {self.time_s:g} to {t:g} s"
            )
        elif self.car is not None:
            measurement = np.zeros(len(self.sensors))
            available = np.zeros(len(self.sensors))
            measurement[k] = sample.values[stream.measured]
            available[k] = 1.0
            self._advance(t, measurement, available)
            self.last[sample.stream] = t
        else:
            self.last[sample.stream] = t
        now = self.time_s
        l = self.car_at(now)[0] if self.car is not None else self.lengths_m[1]
        sway, at, std = self.estimator.largest(self.x, self.P, l)
        if now - self._prediction[0] >= PREDICTION_INTERVAL_S:
            peak, _ = self.estimator.predicted_peak(self.x, l, self.operation.horizon_s)
            if self.car is not None and self.car.moving and self.car.destination_floor:
                peak = max(peak, self.trip_prediction(now))
            self._prediction = (now, peak)
        predicted = max(self._prediction[1], sway)
        void = self._void_reason(now, names)
        if all(l < reach for reach in self.estimator.reach_m):
            blind = "no sensor can measure with the car here: the rope sensors are out of the rope's reach"
            void = f"{void}; {blind}" if void else blind
        decision = self.rule.decide(now, sway, predicted, void)
        if decision.decision == "park" and not void:
            decision = dataclasses.replace(
                decision, reason=decision.reason + self._park_text(now, l)
            )
        self._record(decision, void, sway, at)
        variance = np.diag(self.P)
        return MonitorRow(
            now,
            sway,
            at,
            predicted,
            decision.decision,
            decision.reason,
            std,
            self.x.copy(),
            variance,
        )

    def _sensor_index(self, stream: int, streams: list[Stream]) -> int:
        return sum(1 for s in streams[:stream] if s.is_sensor)

    def _record(self, decision: Decision, void: str, sway: float, at: float) -> None:
        if not self.decisions or self.decisions[-1].decision != decision.decision:
            self.decisions.append(decision)
        if void and (not self.voids or self.voids[-1]["reason"] != void):
            self.voids.append({"time_s": decision.time_s, "reason": void})
        if sway > self.largest["displacement_m"]:
            self.largest = {"displacement_m": sway, "time_s": decision.time_s, "at_m": at}

    def _trip(self, time_s: float, target_m: float) -> Any:
        """ruckig's time-optimal trip from the car's state at ``time_s`` to the rope length
        ``target_m`` under the prototype's velocity and acceleration limits and
        ``operation.max_jerk_m_s3`` (positions as heights, up = −l), or None."""
        import ruckig

        e = self.reduced.parent.system.elevator
        here = self.car_at(time_s)
        inp = ruckig.InputParameter(1)
        inp.current_position, inp.target_position = [-here[0]], [-target_m]
        v_max, a_max = e.max_velocity_m_s, e.max_acceleration_m_s2
        inp.current_velocity = [float(np.clip(-here[1], -v_max, v_max))]
        inp.current_acceleration = [float(np.clip(-here[2], -a_max, a_max))]
        inp.max_velocity, inp.max_acceleration = [v_max], [a_max]
        inp.max_jerk = [self.operation.max_jerk_m_s3]
        trajectory = ruckig.Trajectory(1)
        try:
            result = ruckig.Ruckig(1).calculate(inp, trajectory)
        except (RuntimeError, ruckig.RuckigError):
            return None
        if result not in (ruckig.Result.Working, ruckig.Result.Finished):
            return None
        return trajectory

    def trip_prediction(self, time_s: float) -> float:
        """The largest |y − u_wall| the mean motion reaches if the car completes its trip:
        ruckig's time-optimal trip from the car's state to its destination floor (the
        prototype's velocity and acceleration limits, ``operation.max_jerk_m_s3``), the
        estimate carried along it by the filter's own step, then standing at the
        destination for the rest of the horizon."""
        target = min(
            max(float(self.building.rope_length_m(self.car.destination_floor)), self.lengths_m[0]),
            self.lengths_m[1],
        )
        trajectory = self._trip(time_s, target)
        if trajectory is None:
            return math.inf  # no trip to predict: the cautious reading
        duration = min(trajectory.duration, self.operation.horizon_s)
        count = max(1, math.ceil(duration / self.estimator.max_step_s))
        dt = duration / count
        x, P = self.x, self.P
        none = np.zeros(len(self.sensors))
        peak = 0.0
        for i in range(count):
            position, velocity, acceleration = trajectory.at_time(i * dt)
            motion = [-position[0], -velocity[0], -acceleration[0]]
            x, P, _ = self.step(x, P, none, none, motion, dt)
            x = np.asarray(x).ravel()
            position, _, _ = trajectory.at_time((i + 1) * dt)
            peak = max(peak, self.estimator.largest(x, np.asarray(P), -position[0])[0])
        rest = self.operation.horizon_s - duration
        if rest > 0:
            peak = max(peak, self.estimator.predicted_peak(x, target, rest)[0])
        return peak

    # -- parking -----------------------------------------------------------------------
    @functools.cached_property
    def _parking(self) -> tuple[np.ndarray, np.ndarray]:
        """The served floors outside the building's band and their rope lengths."""
        b = self.building
        lengths = b.rope_length_m(b.floors).astype(float)
        lam = self.reduced.tables(lengths)["lam"]
        ratio = np.sqrt(np.abs(lam)) / (2 * np.pi) / b.frequency_Hz
        ok = ~np.any(np.abs(ratio - 1) <= DEFAULT_BAND, axis=1)
        return b.floors[ok], lengths[ok]

    def park_floor(self, length_m: float) -> int | None:
        """The served floor nearest the car whose rope has none of its kept frozen
        frequencies within ±:data:`~analysis.sway.study.DEFAULT_BAND` of the building's
        (the project's parking rule), or None."""
        floors, lengths = self._parking
        if floors.size == 0:
            return None
        return int(floors[int(np.argmin(np.abs(lengths - length_m)))])

    def _park_text(self, time_s: float, length_m: float) -> str:
        floor = self.park_floor(length_m)
        if floor is None:
            return "; no served floor is outside the building's band: stop at the nearest"
        target = float(self.building.rope_length_m(floor))
        if abs(target - length_m) < 0.5 * self.building.floor_height_m:
            where = ", where the car is"
        else:
            trip = self._trip(time_s, target) if self.car is not None else None
            reach = "" if trip is None else f", {trip.duration:.3g} s away at the car's limits"
            where = (
                f" ({abs(target - length_m):.3g} m {'up' if target < length_m else 'down'}{reach})"
            )
        return (
            f"; park at floor {floor}{where}: its rope's modes are outside ±{DEFAULT_BAND:g} of "
            "the building's"
        )

    # -- whole runs --------------------------------------------------------------------
    def run(self, samples: Iterable[Sample], streams: list[Stream]) -> Iterator[MonitorRow]:
        for sample in samples:
            row = self.process(sample, streams)
            if row is not None:
                yield row

    def state_columns(self) -> list[str]:
        m = self.reduced.m
        names = [f"eta_{j}" for j in range(1, m + 1)] + [f"eta_dot_{j}" for j in range(1, m + 1)]
        names += ["building_m", "building_m_s"]
        return ["rope_max_std_m", *names, *(f"var_{n}" for n in names)]

    def summary(self, streams: list[Stream], start: Observability) -> dict:
        return {
            "advisory": ADVISORY,
            "sensors": [
                {
                    "stream": s.name,
                    "kind": sensor.kind,
                    "height_m": sensor.height_m,
                    "noise": sensor.noise,
                }
                for s, sensor in zip([s for s in streams if s.is_sensor], self.sensors, strict=True)
            ],
            "model": {
                "reduced_modes": self.reduced.m,
                "parent_modes": self.reduced.n,
                "basis": "layered",
                "load_kg": self.load_kg,
                "rope_lengths_m": list(self.lengths_m),
                "damping_ratio": self.building.damping_ratio,
                "building_period_s": self.building.period_s,
            },
            "observability": start.as_dict(),
            "samples": self.samples,
            "decisions": [dataclasses.asdict(d) for d in self.decisions],
            "voids": self.voids,
            "largest_displacement_m": self.largest["displacement_m"],
            "largest_at_time_s": self.largest["time_s"],
            "largest_at_m": self.largest["at_m"],
            "final_decision": self.decisions[-1].decision if self.decisions else None,
        }

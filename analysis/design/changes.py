"""When no design of the lab passes every check: the smallest change of one parameter, of
the lab or of a design, that makes a design feasible, per failing check.

Each parameter that can be changed is a lever (:data:`LEVERS`). Where the check is a
closed form in it the value needed is that form (μ of Eq. 35 is the friction the pulley
needs; the wrap angle φ that the same ln(T7/T8) needs at the lab's μ; the height, torque,
yield strength and setpoint cycle the design needs). Where it is not (the gear ratio at the
same motor speed, the car mass, l0: each moves T0, a and the band-loop tensions) it is
solved for: a scan away from the current value by steps of :data:`SCAN_FACTOR` in both
directions until the design passes, then bisection between the last value that fails and
the first that passes, to :data:`BISECTION_RTOL`; the smaller of the two changes is kept.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from hoistcable.analysis.design.checks import CHECKS, Check, ModelDesign, check_design
from hoistcable.analysis.design.search import DesignChoice, boundary, distance_to_feasible
from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.lab import Lab

__all__ = ["LEVERS", "Change", "Lever", "nearest_feasible"]

SCAN_FACTOR = 1.1  # the scan's step: value x or / this
SCAN_RANGE = 20.0  # the scan goes as far as value x or / this
BISECTION_RTOL = 1e-4  # relative width of the last bisection bracket
EXAMINED = 4  # the failing designs, closest first, on which the solved levers are tried


@dataclass(frozen=True)
class Change:
    """One parameter changed from ``current_value`` to ``value_needed`` for the design of
    ``choice``: the design and lab after the change and their checks."""

    check: str
    parameter: str
    label: str
    unit: str
    current_value: float
    value_needed: float
    choice: DesignChoice
    design: ModelDesign
    lab: Lab
    checks: list[Check]
    before: tuple[DesignChoice, ModelDesign]  # the design as the lab has it
    note: str = ""  # why the value is not a design, when it is out of the parameter's range

    @property
    def feasible(self) -> bool:
        return not self.note and all(c.ok for c in self.checks)

    @property
    def relative_change(self) -> float:
        return abs(math.log(self.value_needed / self.current_value))

    @property
    def text(self) -> str:
        bound = ">=" if self.value_needed > self.current_value else "<="
        unit = f" {self.unit}" if self.unit else ""
        text = f"{self.label} {bound} {self.value_needed:.4g}{unit} (now {self.current_value:.4g}{unit})"
        return text + (f", which {self.note}" if self.note else "")

    def as_dict(self) -> dict[str, Any]:
        return {
            "check": self.check,
            "parameter": self.parameter,
            "label": self.label,
            "unit": self.unit,
            "current_value": self.current_value,
            "value_needed": self.value_needed,
            "feasible": self.feasible,
            "note": self.note,
            "design": dataclasses.asdict(self.choice),
            "checks": [c.as_dict() for c in self.checks],
        }


@dataclass(frozen=True)
class Lever:
    """A parameter that can be changed: its key, what it acts on, its current value for a
    design and the design and lab with another value. ``closed`` is the value needed from
    the checks when the check it acts on is a closed form in it (``closed_form``), else
    the value is solved for."""

    parameter: str
    label: str
    unit: str
    checks: frozenset[str]
    closed_form: bool = True

    def current(self, lab: Lab, choice: DesignChoice, design: ModelDesign) -> float:
        raise NotImplementedError

    def apply(
        self, case: Any, lab: Lab, choice: DesignChoice, design: ModelDesign, value: float
    ) -> tuple[DesignChoice, ModelDesign, Lab]:
        raise NotImplementedError

    def closed(self, lab: Lab, design: ModelDesign, checks: dict[str, Check]) -> float | None:
        return None


@dataclass(frozen=True)
class LabLimit(Lever):
    """A limit of the lab that one check compares with (``field`` of :class:`Lab`): the
    value needed is the design's value of that check."""

    field: str = ""

    def current(self, lab, choice, design):
        return getattr(lab, self.field)

    def apply(self, case, lab, choice, design, value):
        return choice, design, dataclasses.replace(lab, **{self.field: value})

    def closed(self, lab, design, checks):
        (check,) = self.checks
        value = checks[check].value
        return value if math.isfinite(value) else None  # a slack band needs no μ: it fails


def _replace_named(items: tuple, name: str, **values: Any) -> tuple:
    return tuple(dataclasses.replace(i, **values) if i.name == name else i for i in items)


@dataclass(frozen=True)
class WrapAngle(Lever):
    """φ of Eq. (35): the same max |ln(T7/T8)| at the lab's μ."""

    def current(self, lab, choice, design):
        return design.system.band_loop.motor_wrap_angle_rad

    def apply(self, case, lab, choice, design, value):
        system = design.system
        loop = dataclasses.replace(system.band_loop, motor_wrap_angle_rad=value)
        system = dataclasses.replace(system, band_loop=loop)
        return choice, dataclasses.replace(design, system=system), lab

    def closed(self, lab, design, checks):
        mu = checks["no_slip"].value  # max |ln(T7/T8)| / φ
        if not math.isfinite(mu):
            return None
        return mu * design.system.band_loop.motor_wrap_angle_rad / lab.friction_coefficient


@dataclass(frozen=True)
class Torque(Lever):
    """The peak torque of the design's motor."""

    def current(self, lab, choice, design):
        return design.motor.peak_torque_N_m

    def apply(self, case, lab, choice, design, value):
        motors = _replace_named(lab.motors, design.motor.name, peak_torque_N_m=value)
        lab = dataclasses.replace(lab, motors=motors)
        return choice, dataclasses.replace(design, motor=lab.motor(design.motor.name)), lab

    def closed(self, lab, design, checks):
        return checks["motor_torque"].value


@dataclass(frozen=True)
class YieldStrength(Lever):
    """The yield strength of the design's band material, at the lab's stress margin."""

    def current(self, lab, choice, design):
        return design.material.yield_strength_Pa

    def apply(self, case, lab, choice, design, value):
        name = design.material.name
        materials = _replace_named(lab.materials, name, yield_strength_Pa=value)
        lab = dataclasses.replace(lab, materials=materials)
        return choice, dataclasses.replace(design, material=lab.material(name)), lab

    def closed(self, lab, design, checks):
        return checks["band_stress"].value * lab.stress_margin


@dataclass(frozen=True)
class Built(Lever):
    """A parameter of the design's choice (``field``), the design built again with it;
    for the gear ratio at the same motor speed, so that the car's speed follows it."""

    field: str = ""

    def current(self, lab, choice, design):
        return getattr(choice, self.field)

    def apply(self, case, lab, choice, design, value):
        values = {self.field: value}
        if self.field == "gear_ratio":  # the motor's working speed kept
            values["car_speed_m_s"] = choice.car_speed_m_s * choice.gear_ratio / value
        changed = dataclasses.replace(choice, **values)
        return changed, changed.build(case, lab), lab


_TENSIONS = frozenset({"band_in_tension", "no_slip", "motor_torque", "band_stress"})

LEVERS: list[Lever] = [
    LabLimit(
        "lab.friction_coefficient",
        "μ of the band on the motor pulley",
        "",
        frozenset({"no_slip"}),
        field="friction_coefficient",
    ),
    WrapAngle(
        "model.band_loop.motor_wrap_angle_rad",
        "wrap angle on the motor pulley",
        "rad",
        frozenset({"no_slip"}),
    ),
    LabLimit(
        "lab.height_available_m",
        "height of the frame",
        "m",
        frozenset({"model_height"}),
        field="height_available_m",
    ),
    Torque(
        "lab.motors.peak_torque_N_m", "peak torque of the motor", "N m", frozenset({"motor_torque"})
    ),
    YieldStrength(
        "lab.materials.yield_strength_Pa",
        "yield strength of the band",
        "Pa",
        frozenset({"band_stress"}),
    ),
    LabLimit(
        "lab.servo_min_cycle_s",
        "the drive's fastest setpoint cycle",
        "s",
        frozenset({"servo_cycle"}),
        field="servo_min_cycle_s",
    ),
    Built(
        "drive.gear_ratio",
        "gear ratio at the same motor speed",
        "",
        _TENSIONS | {"servo_cycle"},
        closed_form=False,
        field="gear_ratio",
    ),
    Built("car_mass_kg", "car mass", "kg", _TENSIONS, closed_form=False, field="car_mass_kg"),
    Built(
        "initial_length_m",
        "initial band length l0",
        "m",
        _TENSIONS | {"model_height", "servo_cycle"},
        closed_form=False,
        field="initial_length_m",
    ),
]


def solve(passes: Callable[[float], bool], current: float) -> float | None:
    """The value nearest ``current`` (in ratio) at which ``passes`` holds, by a scan in
    both directions and bisection (module docstring); None when none within the range."""
    found = []
    steps = math.ceil(math.log(SCAN_RANGE) / math.log(SCAN_FACTOR))
    for factor in (SCAN_FACTOR, 1.0 / SCAN_FACTOR):
        previous = current
        for k in range(1, steps + 1):
            value = current * factor**k
            if passes(value):
                found.append(boundary(passes, previous, value, BISECTION_RTOL))
                break
            previous = value
    return min(found, key=lambda v: abs(math.log(v / current)), default=None)


def _changed(
    case: Any, lab: Lab, lever: Lever, item: tuple, value: float
) -> tuple[tuple[DesignChoice, ModelDesign, Lab], list[Check]] | None:
    """The design and lab with ``lever`` at ``value`` and their checks; None when the value
    is out of the parameter's range (not a design)."""
    choice, design, _ = item
    try:
        after = lever.apply(case, lab, choice, design, value)
        return after, check_design(case, after[1], after[2])
    except ParameterError:
        return None


def _closed_attempt(case: Any, lab: Lab, lever: Lever, item: tuple, value: float, target):
    """The closed form at the limit, nudged past the round-off until ``target`` holds; the
    design unchanged and the reason when the value is out of the parameter's range."""
    current = lever.current(lab, item[0], item[1])
    for _ in range(4):
        try:
            after = lever.apply(case, lab, item[0], item[1], value)
        except ParameterError as error:
            return value, (item[0], item[1], lab), item[2], error.allowed
        checks = check_design(case, after[1], after[2])
        if target(checks):
            return value, after, checks, ""
        value *= 1 + 1e-12 if value > current else 1 - 1e-12
    return None


def _solved_attempt(case: Any, lab: Lab, lever: Lever, item: tuple, target):
    def passes(value: float) -> bool:
        result = _changed(case, lab, lever, item, value)
        return result is not None and target(result[1])

    found = solve(passes, lever.current(lab, item[0], item[1]))
    if found is None:
        return None
    return found, *_changed(case, lab, lever, item, found), ""


def _all_pass(checks: list[Check]) -> bool:
    return all(c.ok for c in checks)


def _these_pass(names: set[str]) -> Callable[[list[Check]], bool]:
    return lambda checks: all(c.ok for c in checks if c.name in names)


def nearest_feasible(
    case: Any, lab: Lab, failing: list[tuple[DesignChoice, ModelDesign, list[Check]]]
) -> list[Change]:
    """Per failing check, per lever that acts on it, the smallest change that makes a
    design feasible: closed-form levers over every design that fails only checks they act
    on, solved ones over the :data:`EXAMINED` closest designs. When no change makes any
    design feasible: per failing check of those closest designs, the smallest change that
    makes that check pass (the design's other checks as they are)."""
    ranked = sorted(failing, key=lambda item: distance_to_feasible(item[2]))
    closest = ranked[:EXAMINED]
    found: dict[tuple[str, str], Change] = {}

    def keep(check: str, lever: Lever, item: tuple, result: tuple) -> None:
        value, (choice, design, after_lab), checks, note = result
        current = lever.current(lab, item[0], item[1])
        change = Change(
            check,
            lever.parameter,
            lever.label,
            lever.unit,
            current,
            value,
            choice,
            design,
            after_lab,
            checks,
            (item[0], item[1]),
            note,
        )
        key = (check, lever.parameter)
        kept = found.get(key)
        if kept is None or (change.feasible, -change.relative_change) > (
            kept.feasible,
            -kept.relative_change,
        ):
            found[key] = change

    def attempt(lever: Lever, pool: list, whole: bool, wanted: set[str] | None = None) -> None:
        options = []
        for item in pool:
            failed = {c.name for c in item[2] if not c.ok}
            acted = failed & lever.checks & (wanted or failed)
            if not acted or (whole and not failed <= lever.checks):
                continue
            target = _all_pass if whole else _these_pass(acted)
            if not lever.closed_form:
                result = _solved_attempt(case, lab, lever, item, target)
                if result is not None:
                    for check in acted:
                        keep(check, lever, item, result)
                continue
            value = lever.closed(lab, item[1], {c.name: c for c in item[2]})
            if value is not None and value > 0:
                change = abs(math.log(value / lever.current(lab, item[0], item[1])))
                options.append((change, value, item, acted, target))
        for check in {a for option in options for a in option[3]}:  # verified nearest first
            for _, value, item, _, target in sorted(
                (o for o in options if check in o[3]), key=lambda o: o[0]
            ):
                result = _closed_attempt(case, lab, lever, item, value, target)
                if result is not None:
                    keep(check, lever, item, result)
                    break

    for lever in LEVERS:
        attempt(lever, ranked if lever.closed_form else closest, whole=True)
    unsolved = {c.name for item in closest for c in item[2] if not c.ok} - {
        check for (check, _), change in found.items() if change.feasible
    }
    if unsolved and not any(change.feasible for change in found.values()):
        for lever in LEVERS:
            if lever.checks & unsolved:
                attempt(lever, closest, whole=False, wanted=unsolved)
    order = list(CHECKS)
    return sorted(
        found.values(), key=lambda c: (order.index(c.check), not c.feasible, c.relative_change)
    )

"""Parameter sets of the prototype and the scaled model, as frozen dataclasses in SI units.

Table 1 (prototype), Table 2 (model), Table 3 (the model's band loop), the model's drive
(Sec. 4) and the initial disturbance (Eqs. 62-63). Every value is checked on construction;
a bad one raises :class:`~symbolic.errors.ParameterError` naming the field, the value and
the allowed range.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import Any

from hoistcable.symbolic.errors import ParameterError

__all__ = [
    "Band",
    "BandLoop",
    "Case",
    "Counterweight",
    "Disturbance",
    "Drive",
    "Elevator",
    "System",
]


def _param(unit: str, rule: str = "positive", *, default: Any = None, doc: str = "") -> Any:
    """A dataclass field with a unit and a validation rule in its metadata."""
    metadata = {"unit": unit, "rule": rule, "doc": doc}
    if default is None:
        return field(metadata=metadata)
    return field(default=default, metadata=metadata)


# Every nonzero magnitude lies in [TINY, HUGE]: no quantity of an elevator in SI units comes
# near either end, and products of a few such numbers (the pi groups, the frequencies) then
# stay far from float overflow and underflow.
TINY, HUGE = 1e-12, 1e15

_RULES = {
    "positive": (
        lambda x: TINY <= x <= HUGE,
        f"must be a finite number > 0 in [{TINY:g}, {HUGE:g}]",
    ),
    "nonnegative": (
        lambda x: x == 0 or TINY <= x <= HUGE,
        f"must be a finite number >= 0: 0 or in [{TINY:g}, {HUGE:g}]",
    ),
    "sign": (lambda x: x in (1, -1), "must be +1 or -1"),
    "angle": (lambda x: 0 < x <= 2 * math.pi, "must be in (0, 2π] rad"),
    "count": (
        lambda x: 1 <= x <= HUGE and float(x).is_integer(),
        f"must be a whole number in [1, {HUGE:g}]",
    ),
}


def _shown(value: int) -> object:
    """A huge integer as its digit count, not as hundreds of digits in a one-line error."""
    digits = int(value.bit_length() * math.log10(2)) + 1
    return value if digits <= 20 else f"<integer of about {digits} digits>"


def _is_symbolic(value: object) -> bool:
    return type(value).__module__.startswith("casadi")


class _Checked:
    """Checks and normalises the numeric fields of a frozen dataclass (``__post_init__``)."""

    def __post_init__(self) -> None:
        for f in fields(self):  # type: ignore[arg-type]
            rule = f.metadata.get("rule")
            if rule is None:
                continue
            value = getattr(self, f.name)
            if _is_symbolic(value):
                continue
            unit = f.metadata["unit"]
            check, allowed = _RULES[rule]
            allowed = f"{allowed} [{unit}]" if unit else allowed
            if isinstance(value, bool) or not isinstance(value, int | float):
                kind = type(value).__name__
                raise ParameterError(f.name, value, f"{allowed}, got a {kind}")
            if isinstance(value, int) and abs(value) > HUGE:  # before float() can overflow
                raise ParameterError(f.name, _shown(value), allowed)
            if not math.isfinite(value):
                raise ParameterError(f.name, value, allowed)
            if not check(value):
                raise ParameterError(f.name, value, allowed)
            normalised = int(value) if rule in ("sign", "count") else float(value)
            object.__setattr__(self, f.name, normalised)
        self._check_relations()

    def _check_relations(self) -> None:
        """Checks between fields; overridden where there are any."""

    def with_options(self, **changes: Any) -> Any:
        """A copy with the fields given (None values are ignored), checked again."""
        values = {f.name: getattr(self, f.name) for f in fields(self)}  # type: ignore[arg-type]
        values.update({k: v for k, v in changes.items() if v is not None})
        return type(self)(**values)


@dataclass(frozen=True, kw_only=True)
class Elevator(_Checked):
    """Key parameters of one hoist cable and its car (Table 1 prototype, Table 2 model).

    The position of the car is p = l0 − l(t); ``gravity_sign`` is the e of Eq. (53):
    +1 for the prototype, −1 for the inverted model.
    """

    initial_length_m: float = _param("m", doc="l0, cable length above the car at the start")
    final_length_m: float = _param("m", doc="l_end, cable length above the car at the end")
    car_mass_kg: float = _param("kg", doc="m_e, car mass carried by this cable")
    nominal_tension_N: float = _param("N", doc="T0, tension at the top of the car at rest")
    linear_density_kg_m: float = _param("kg/m", doc="ρ, mass per unit length")
    max_velocity_m_s: float = _param("m/s", doc="v_max")
    max_acceleration_m_s2: float = _param("m/s^2", doc="a_max")
    bending_stiffness_N_m2: float = _param("N m^2", doc="EI")
    gravity_m_s2: float = _param(
        "m/s^2", "nonnegative", default=9.81, doc="g (0 for a horizontal cable)"
    )
    gravity_sign: int = _param("", "sign", default=1, doc="e of Eq. (53)")

    def _check_relations(self) -> None:
        if self.final_length_m >= self.initial_length_m:
            raise ParameterError(
                "final_length_m",
                self.final_length_m,
                f"must be < initial_length_m = {self.initial_length_m} [m]",
            )

    @property
    def travel_m(self) -> float:
        """Distance the car travels, l0 − l_end."""
        return self.initial_length_m - self.final_length_m


@dataclass(frozen=True, kw_only=True)
class Disturbance(_Checked):
    """Initial lateral displacement y(x, 0) = 16 y_max ξ² (1 − ξ)², zero velocity (Eqs. 62-63),
    and the fixed cable particle observed in Fig. 6, ``particle_offset_m`` above the car."""

    amplitude_m: float = _param("m", doc="y_max, displacement at mid-span")
    particle_offset_m: float = _param("m", doc="distance of the observed particle from the car")


@dataclass(frozen=True, kw_only=True)
class Drive(_Checked):
    """Motor and drive pulley (sheave) that move the car: car speed = motor speed / gear ratio
    × π × pulley diameter; the encoder's counts and the velocity range [counts/s] of the
    controller that takes the servo tables."""

    pulley_diameter_m: float = _param("m")
    gear_ratio: float = _param("", default=1.0, doc="motor turns per pulley turn")
    motor_speed_limit_rpm: float = _param("rpm")
    motor_working_speed_rpm: float = _param("rpm")
    counts_per_revolution: int = _param("", "count", default=2**20, doc="encoder counts")
    max_counts_per_s: int = _param(
        "counts/s",
        "count",
        default=2**31 - 1,
        doc="the controller's velocity range, |v| up to this; default the INTEGER32 range of "
        "a CiA 402 velocity object (0x60FF, 0x60B1), an assumption where no drive is named",
    )

    def _check_relations(self) -> None:
        if self.motor_working_speed_rpm > self.motor_speed_limit_rpm:
            raise ParameterError(
                "motor_working_speed_rpm",
                self.motor_working_speed_rpm,
                f"must be <= motor_speed_limit_rpm = {self.motor_speed_limit_rpm} [rpm]",
            )

    def car_speed_m_s(self, motor_speed_rpm: float) -> float:
        """Car speed at a motor speed (rpm)."""
        return motor_speed_rpm / 60.0 / self.gear_ratio * math.pi * self.pulley_diameter_m

    def motor_speed_rpm(self, car_speed_m_s: float) -> float:
        """Motor speed (rpm) at a car speed; inverse of :meth:`car_speed_m_s`."""
        return car_speed_m_s * 60.0 * self.gear_ratio / (math.pi * self.pulley_diameter_m)


@dataclass(frozen=True, kw_only=True)
class BandLoop(_Checked):
    """The model's closed band loop (Sec. 5.2, Fig. 2, Table 3).

    Segment lengths l2-l6 are fixed; l7 = ``car_side_total_m`` − l changes with the car
    position. Friction forces are the kinetic frictions at the car (F_e), the band guide
    (F_g) and each idler or tensioning pulley (F_p, a tension difference across it).
    """

    segment_l2_m: float = _param("m")
    segment_l3_m: float = _param("m")
    segment_l4_m: float = _param("m")
    segment_l5_m: float = _param("m")
    segment_l6_m: float = _param("m")
    car_side_total_m: float = _param("m", doc="l + l7")
    axial_stiffness_N: float = _param("N", doc="(EA)_m")
    car_friction_N: float = _param("N", "nonnegative", doc="F_e")
    guide_friction_N: float = _param("N", "nonnegative", doc="F_g")
    pulley_friction_N: float = _param("N", "nonnegative", doc="F_p")
    pulley_radius_m: float = _param("m")
    pulley_width_m: float = _param("m")
    pulley_density_kg_m3: float = _param("kg/m^3")
    motor_wrap_angle_rad: float = _param("rad", "angle", doc="φ of Eq. (35)")

    @property
    def pulley_mass_kg(self) -> float:
        """Mass of one solid idler or tensioning pulley, π r² w ρ."""
        return math.pi * self.pulley_radius_m**2 * self.pulley_width_m * self.pulley_density_kg_m3

    @property
    def pulley_linear_inertia_kg(self) -> float:
        """m_l = m/2, the linear inertia equivalent to one pulley's rotation (Eq. 31)."""
        return 0.5 * self.pulley_mass_kg


@dataclass(frozen=True, kw_only=True)
class Counterweight(_Checked):
    """Counterweight side of the prototype (Fig. 1, Eq. 17); not given in the paper: one
    sixth of the counterweight mass, the cable span l_h between drive and idler sheaves,
    and the counterweight rope length l_cw when the car is at its start."""

    mass_kg: float = _param("kg")
    sheave_span_m: float = _param("m")
    rope_length_at_start_m: float = _param("m")


@dataclass(frozen=True, kw_only=True)
class Band(_Checked):
    """A flat band of rectangular section (Sec. 4): a band bends about its thin axis, so its
    I = w h³/12 is far smaller than a round cable's of the same mass (Eq. 10)."""

    width_m: float = _param("m")
    thickness_m: float = _param("m")
    youngs_modulus_Pa: float = _param("Pa")

    @property
    def second_moment_m4(self) -> float:
        """I = w h³ / 12."""
        return self.width_m * self.thickness_m**3 / 12.0

    @property
    def bending_stiffness_N_m2(self) -> float:
        """EI of the band."""
        return self.youngs_modulus_Pa * self.second_moment_m4

    def linear_density_kg_m(self, density_kg_m3: float) -> float:
        """ρ = density × w × h."""
        return density_kg_m3 * self.width_m * self.thickness_m


@dataclass(frozen=True, kw_only=True)
class System:
    """One elevator to simulate: prototype or model, with its disturbance, drive and, for the
    model, its band loop."""

    name: str
    elevator: Elevator
    disturbance: Disturbance
    drive: Drive | None = None
    band_loop: BandLoop | None = None
    band: Band | None = None
    counterweight: Counterweight | None = None

    def __post_init__(self) -> None:
        offset = self.disturbance.particle_offset_m
        if offset >= self.elevator.final_length_m:
            raise ParameterError(
                "disturbance.particle_offset_m",
                offset,
                f"must be < elevator.final_length_m = {self.elevator.final_length_m} [m]",
            )
        loop = self.band_loop
        if loop is not None and loop.car_side_total_m <= self.elevator.initial_length_m:
            raise ParameterError(
                "band_loop.car_side_total_m",
                loop.car_side_total_m,
                f"must be > elevator.initial_length_m = {self.elevator.initial_length_m} [m]"
                " so that segment l7 stays positive",
            )


@dataclass(frozen=True, kw_only=True)
class Case:
    """A prototype, the scaled model that represents it, the building the prototype runs
    in, the lab the model is built in and how the lift is run under rope sway
    (:class:`~symbolic.operation.Operation`): everything a command needs, passed whole.

    ``builtin_tables`` names the parts taken from the built-in paper case because the case
    file gave none (``building``, ``lab``, ``model``, ``operation``, ``prototype``), so that an output can
    say which of its numbers are not the user's. ``model_scaling`` is the one way the
    prototype's profiles are carried to the model (Eq. 51 or the Table 6 inputs; see
    :data:`~symbolic.scaling.MODEL_SCALINGS`), for the design checks, the servo tables and
    the report alike; None takes :attr:`default_model_scaling`.
    """

    name: str
    prototype: System
    model: System
    building: Any = None
    lab: Any = None
    operation: Any = None
    builtin_tables: frozenset[str] = frozenset()
    model_scaling_given: str | None = None

    def __post_init__(self) -> None:
        # imported here: both modules build on this one
        from hoistcable.symbolic.building import building_from_mapping, default_building_table
        from hoistcable.symbolic.config import paper_lab
        from hoistcable.symbolic.scaling import MODEL_SCALINGS

        builtin = set(self.builtin_tables)
        if self.building is None:
            table = default_building_table(self.prototype.elevator)
            object.__setattr__(self, "building", building_from_mapping(table))
            builtin.add("building")
        if self.lab is None:
            object.__setattr__(self, "lab", paper_lab())
            builtin.add("lab")
        if self.operation is None:
            from hoistcable.symbolic.operation import Operation

            object.__setattr__(self, "operation", Operation())
            builtin.add("operation")
        object.__setattr__(self, "builtin_tables", frozenset(builtin))
        given = self.model_scaling_given
        if given is not None and given not in MODEL_SCALINGS:
            raise ParameterError(
                "model_scaling", given, f"must be one of {', '.join(MODEL_SCALINGS)}"
            )
        self._check_trip_in_building()

    def _check_trip_in_building(self) -> None:
        """The prototype's trip runs between served floors of its building."""
        b, e = self.building, self.prototype.elevator
        tolerance = 1e-9 * b.machine_room_height_m
        for key, length, floor, sign, bound in (
            ("initial_length_m", e.initial_length_m, b.lowest_served_floor, 1, "<="),
            ("final_length_m", e.final_length_m, b.highest_served_floor, -1, ">="),
        ):
            rope = float(b.rope_length_m(floor))
            if sign * (length - rope) > tolerance:
                raise ParameterError(
                    f"prototype.elevator.{key}",
                    length,
                    f"must be {bound} {rope:g} [m], the rope's length at floor {floor} of "
                    "[building], so that the trip stays within the served floors",
                )

    @property
    def is_paper(self) -> bool:
        """Whether the prototype and model are the paper's (Tables 1-3), whatever the name."""
        from hoistcable.symbolic.config import paper_case

        paper = paper_case()
        return self.prototype == paper.prototype and self.model == paper.model

    @property
    def default_model_scaling(self) -> str:
        """``table6`` for the paper's case (what its Table 6 was computed with); for every
        other, ``eq51`` where Eq. (51)'s length scale l0m/l0p carries the prototype's trip
        within the model's travel, else ``table6``, whose length scale is the ratio of the
        travels (Eq. 51 would drive the model's car past its l_end)."""
        if self.is_paper:
            return "table6"
        p, m = self.prototype.elevator, self.model.elevator
        scaled_travel_m = p.travel_m * m.initial_length_m / p.initial_length_m
        return "eq51" if scaled_travel_m <= m.travel_m * (1 + 1e-9) else "table6"

    @property
    def model_scaling(self) -> str:
        """The scaling of the prototype's profiles to the model that this case uses."""
        return self.model_scaling_given or self.default_model_scaling

    def given(self, table: str) -> bool:
        """Whether the case file gave ``table`` (else it is the built-in paper case's)."""
        return table not in self.builtin_tables

    def target(self, name: str) -> System:
        """The system named ``prototype`` or ``model``."""
        if name not in ("prototype", "model"):
            raise ParameterError("target", name, "must be 'prototype' or 'model'")
        return self.prototype if name == "prototype" else self.model

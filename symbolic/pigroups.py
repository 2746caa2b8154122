"""The dimensionless groups Π1-Π9 of Eq. (5), with l0, ρ and T0 as repeating parameters,
and the comparison of two cable systems (Sec. 4)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hoistcable.symbolic.checks import check_instance, check_range
from hoistcable.symbolic.parameters import Elevator, System

__all__ = [
    "PI_GROUP_MEANINGS",
    "PiComparison",
    "characteristic_pi_groups",
    "compare_pi_groups",
    "pi1",
    "pi2",
    "pi3",
    "pi4",
    "pi5",
    "pi6",
    "pi7",
    "pi8",
    "pi9",
]


def pi1(elevator: Elevator, displacement_m: np.ndarray | float) -> np.ndarray | float:
    """Π1 = y / l0, Eq. (5)."""
    return np.divide(displacement_m, elevator.initial_length_m)


def pi2(elevator: Elevator, position_m: np.ndarray | float) -> np.ndarray | float:
    """Π2 = x / l0, Eq. (5)."""
    return np.divide(position_m, elevator.initial_length_m)


def pi3(elevator: Elevator, time_s: np.ndarray | float) -> np.ndarray | float:
    """Π3 = t / l0 √(T0/ρ), Eq. (5)."""
    e = elevator
    return np.multiply(time_s, math.sqrt(e.nominal_tension_N / e.linear_density_kg_m)) / (
        e.initial_length_m
    )


def pi4(elevator: Elevator, length_m: np.ndarray | float) -> np.ndarray | float:
    """Π4 = l(t) / l0, Eq. (5)."""
    return np.divide(length_m, elevator.initial_length_m)


def pi5(elevator: Elevator, velocity_m_s: np.ndarray | float) -> np.ndarray | float:
    """Π5 = v √(ρ/T0), Eq. (5)."""
    e = elevator
    return np.multiply(velocity_m_s, math.sqrt(e.linear_density_kg_m / e.nominal_tension_N))


def pi6(elevator: Elevator, acceleration_m_s2: np.ndarray | float) -> np.ndarray | float:
    """Π6 = a ρ l0 / T0, Eq. (5)."""
    e = elevator
    return np.multiply(acceleration_m_s2, e.linear_density_kg_m * e.initial_length_m) / (
        e.nominal_tension_N
    )


def pi7(elevator: Elevator) -> float:
    """Π7 = EI / (T0 l0²), the dimensionless bending stiffness, Eq. (5)."""
    e = elevator
    return e.bending_stiffness_N_m2 / (e.nominal_tension_N * e.initial_length_m**2)


def pi8(elevator: Elevator) -> float:
    """Π8 = e g l0 ρ / T0, the tension change due to cable weight, Eq. (5).

    The gravity sign e makes Π8 negative for the inverted model, as Sec. 4 states
    (Π8m = −0.007).
    """
    e = elevator
    weight = e.gravity_m_s2 * e.initial_length_m * e.linear_density_kg_m
    return e.gravity_sign * weight / e.nominal_tension_N


def pi9(elevator: Elevator) -> float:
    """Π9 = m_e / (l0 ρ), the car mass against the cable mass, Eq. (5)."""
    e = elevator
    return e.car_mass_kg / (e.initial_length_m * e.linear_density_kg_m)


PI_GROUP_MEANINGS = {
    "Pi1": "y_max / l0: initial disturbance amplitude",
    "Pi2": "d / l0: position of the observed particle above the car",
    "Pi4": "l_end / l0: cable length at the end of travel",
    "Pi5": "v_max √(ρ/T0): peak car speed against wave speed",
    "Pi6": "a_max ρ l0 / T0: peak acceleration",
    "Pi7": "EI / (T0 l0²): bending stiffness",
    "Pi8": "e g l0 ρ / T0: tension change due to cable weight",
    "Pi9": "m_e / (l0 ρ): tension change due to car acceleration",
}


def characteristic_pi_groups(system: System | Elevator) -> dict[str, float]:
    """The pi groups that a parameter set fixes: Π1 at the disturbance amplitude, Π2 at the
    observed particle, Π4 at the end of travel, Π5 at v_max, Π6 at a_max, and Π7-Π9.

    Π3 maps times and has no characteristic value; it is matched by the time scale of
    :class:`symbolic.scaling.Similarity`.
    """
    check_instance("system", system, (System, Elevator))
    elevator = system.elevator if isinstance(system, System) else system
    groups: dict[str, float] = {}
    if isinstance(system, System):
        groups["Pi1"] = float(pi1(elevator, system.disturbance.amplitude_m))
        groups["Pi2"] = float(pi2(elevator, system.disturbance.particle_offset_m))
    groups["Pi4"] = float(pi4(elevator, elevator.final_length_m))
    groups["Pi5"] = float(pi5(elevator, elevator.max_velocity_m_s))
    groups["Pi6"] = float(pi6(elevator, elevator.max_acceleration_m_s2))
    groups["Pi7"] = pi7(elevator)
    groups["Pi8"] = pi8(elevator)
    groups["Pi9"] = pi9(elevator)
    return groups


@dataclass(frozen=True)
class PiComparison:
    """One pi group of two systems: values, ratio (second / first) and whether they match."""

    name: str
    meaning: str
    prototype: float
    model: float
    ratio: float
    matched: bool


def compare_pi_groups(
    prototype: System | Elevator, model: System | Elevator, *, rtol: float = 0.01
) -> list[PiComparison]:
    """Compare the characteristic pi groups of two systems.

    A group is matched when the ratio model / prototype is within ``rtol`` of 1. The
    default of 1 % lies above the rounding of the paper's three-digit inputs (Π4 of the
    paper's model is 0.6 % off) and far below the mismatches of Π7-Π9.
    """
    check_range("rtol", rtol, 0.0, 1.0)
    a = characteristic_pi_groups(prototype)
    b = characteristic_pi_groups(model)
    rows = []
    for name in a:
        if name not in b:
            continue
        ratio = b[name] / a[name] if a[name] != 0 else math.inf
        matched = abs(ratio - 1.0) <= rtol
        rows.append(PiComparison(name, PI_GROUP_MEANINGS[name], a[name], b[name], ratio, matched))
    return rows

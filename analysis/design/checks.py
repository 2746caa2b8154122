"""The verdict on a model design: the checks a lab engineer makes before building it, each
with its value, its limit and pass or fail.

A design is a model :class:`~symbolic.parameters.System` (band, band loop, drive) with the
band's :class:`~symbolic.lab.Material` and the :class:`~symbolic.lab.Motor`. It runs the
prototype's quintic scaled by Eq. (51) with the similarity of prototype and design, so
Π2-Π6 match by construction; the checks are on that profile.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from hoistcable.planning.profile import PiecewiseProfile
from hoistcable.planning.quintic import quintic_for
from hoistcable.planning.scaled import scale_profile, to_model
from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.lab import Lab, Material, Motor
from hoistcable.symbolic.parameters import Band, Case, Disturbance, Drive, Elevator, System
from hoistcable.symbolic.scaling import Similarity
from hoistcable.symbolic.tension import BandLoopTensions, required_friction_coefficient

__all__ = [
    "CHECKS",
    "Check",
    "ModelDesign",
    "check_design",
    "design_from_case_model",
    "design_profile",
    "model_system",
]

# name -> what it checks; the order of the verdict
CHECKS = {
    "band_in_tension": "least band tension anywhere in the loop over the profile [N] > limit",
    "no_slip": "friction coefficient the motor pulley needs, max |ln(T7/T8)|/φ (Eq. 35) <= lab's μ",
    "motor_speed": "peak motor speed of the profile [rpm] <= the motor's speed limit",
    "motor_torque": "peak motor torque |T7 − T8| r [N m] <= the motor's peak torque",
    "band_stress": "peak band stress, T/(w h) + E h/D over the smallest pulley [Pa] <= yield / margin",
    "final_band_length": "shortest band length l over the profile [m] > observed particle's offset",
    "model_height": "height the band loop needs, max(l + l7 + l2, l5) [m] <= the lab's",
    "servo_cycle": "shortest profile region / setpoints per region [s] >= the drive's fastest cycle",
}


@dataclass(frozen=True)
class Check:
    """One check of a design: ``ok`` when ``value`` keeps ``limit`` (see :data:`CHECKS`)."""

    name: str
    value: float
    limit: float
    ok: bool
    unit: str
    meaning: str

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready; a value that is not finite (μ of a slack band) is None."""
        out = dataclasses.asdict(self)
        out["value"] = self.value if math.isfinite(self.value) else None
        return out


@dataclass(frozen=True)
class ModelDesign:
    """A model that could be built: its system and the hardware behind it."""

    label: str
    system: System
    material: Material
    motor: Motor

    @property
    def band(self) -> Band:
        if self.system.band is None:
            raise ParameterError(f"{self.label}.band", None, "is needed to check the design")
        return self.system.band


def model_system(
    case: Case,
    elevator: Elevator,
    *,
    drive: Drive | None = None,
    band: Band | None = None,
) -> System:
    """The case's model rebuilt around ``elevator``: the band loop keeps its pulleys, guide
    and frictions, its car-side run and return run l5 grow with l0, and its (EA) is the
    band's E w h; the disturbance scales with l0 (Π1, Π2 matched); drive and band default
    to the case model's."""
    template = case.model
    loop = template.band_loop
    if loop is None:
        raise ParameterError("model.band_loop", None, "is needed to design a band-loop model")
    band = band or template.band
    growth = elevator.initial_length_m - template.elevator.initial_length_m
    loop = dataclasses.replace(
        loop,
        car_side_total_m=loop.car_side_total_m + growth,
        segment_l5_m=loop.segment_l5_m + growth,
        axial_stiffness_N=loop.axial_stiffness_N
        if band is None
        else band.youngs_modulus_Pa * band.width_m * band.thickness_m,
    )
    ratio = elevator.initial_length_m / case.prototype.elevator.initial_length_m
    d = case.prototype.disturbance
    disturbance = Disturbance(
        amplitude_m=d.amplitude_m * ratio, particle_offset_m=d.particle_offset_m * ratio
    )
    return System(
        name="model",
        elevator=elevator,
        disturbance=disturbance,
        drive=drive or template.drive,
        band_loop=loop,
        band=band,
    )


def _nearest(items: tuple, key: Any, target: float) -> Any:
    return min(items, key=lambda item: abs(math.log(key(item) / target)))


def design_from_case_model(case: Case, lab: Lab, label: str, system: System) -> ModelDesign:
    """A design of ``system`` (the case's model or one built from it) with the lab's
    material nearest its band's E and the lab's motor nearest its drive's speed limit."""
    if system.band is None or system.drive is None:
        raise ParameterError(
            f"{label}", None, "needs [model.band] and [model.drive] tables to be checked"
        )
    material = _nearest(lab.materials, lambda m: m.youngs_modulus_Pa, system.band.youngs_modulus_Pa)
    motor = _nearest(lab.motors, lambda m: m.speed_limit_rpm, system.drive.motor_speed_limit_rpm)
    return ModelDesign(label, system, material, motor)


def design_profile(
    case: Case, system: System, profile: PiecewiseProfile | None = None
) -> PiecewiseProfile:
    """A prototype profile (default its quintic) carried to ``system`` by Eq. (51): by the
    case's own scaling for the case's model (:func:`~planning.scaled.to_model`, the profile
    its servo tables and report use), with the similarity of prototype and design for any
    other design (the same for a design of Π2-Π6 matched, whose travel is the prototype's
    scaled)."""
    profile = profile or quintic_for(case.prototype.elevator)
    if system == case.model:
        return to_model(case, profile)
    return scale_profile(profile, Similarity.between(case.prototype, system))


def check_design(
    case: Case,
    design: ModelDesign,
    lab: Lab,
    profile: PiecewiseProfile | None = None,
    *,
    samples: int = 1001,
    peak_velocity_m_s: float | None = None,
) -> list[Check]:
    """Every check of :data:`CHECKS` on ``design`` under ``profile`` (default: Eq. 51);
    ``peak_velocity_m_s``: the profile's peak |v| when it is known already (a profile
    scaled by Eq. 51 has its source's times the velocity ratio)."""
    system = design.system
    e, loop, drive, band = system.elevator, system.band_loop, system.drive, design.band
    if loop is None or drive is None:
        raise ParameterError(design.label, None, "needs a band loop and a drive to be checked")
    profile = profile or design_profile(case, system)
    t = np.union1d(
        np.linspace(profile.start_time_s, profile.end_time_s, samples), profile.breakpoints_s
    )
    l = e.initial_length_m - profile.position(t)
    acceleration = profile.acceleration(t)
    radius = 0.5 * drive.pulley_diameter_m
    smallest = min(drive.pulley_diameter_m, 2 * loop.pulley_radius_m)
    try:
        tensions = BandLoopTensions(system)
    except ParameterError:  # total elongation <= 0: the loop cannot hold T0 even at rest
        least, mu, torque, stress = -math.inf, math.inf, math.nan, math.nan
    else:
        T = np.array(tensions.tensions(l, acceleration, check=False))
        least = float(T.min())
        T7, T8 = T[7], T[8]
        if least > 0:
            mu = required_friction_coefficient(T7, T8, loop.motor_wrap_angle_rad)
        else:
            mu = math.inf  # a slack band cannot be driven by friction
        torque = float(np.max(np.abs(T7 - T8))) * radius / drive.gear_ratio
        stress = float(T.max()) / (band.width_m * band.thickness_m) + (
            band.youngs_modulus_Pa * band.thickness_m / smallest
        )
    height = max(loop.car_side_total_m + loop.segment_l2_m, loop.segment_l5_m)
    cycle = float(np.min(np.diff(profile.breakpoints_s))) / lab.setpoints_per_region
    peak = profile.peak_velocity_m_s if peak_velocity_m_s is None else peak_velocity_m_s
    speed = drive.motor_speed_rpm(peak)
    allowed_stress = design.material.yield_strength_Pa / lab.stress_margin
    shortest = float(l.min())
    offset = system.disturbance.particle_offset_m
    rows = [  # name, value, limit, ok, unit
        ("band_in_tension", least, 0.0, least > 0.0, "N"),
        ("no_slip", mu, lab.friction_coefficient, mu <= lab.friction_coefficient, ""),
        (
            "motor_speed",
            speed,
            drive.motor_speed_limit_rpm,
            speed <= drive.motor_speed_limit_rpm,
            "rpm",
        ),
        (
            "motor_torque",
            torque,
            design.motor.peak_torque_N_m,
            torque <= design.motor.peak_torque_N_m,
            "N m",
        ),
        ("band_stress", stress, allowed_stress, stress <= allowed_stress, "Pa"),
        ("final_band_length", shortest, offset, shortest > offset, "m"),
        ("model_height", height, lab.height_available_m, height <= lab.height_available_m, "m"),
        ("servo_cycle", cycle, lab.servo_min_cycle_s, cycle >= lab.servo_min_cycle_s, "s"),
    ]
    return [
        Check(name, float(value), float(limit), bool(ok), unit, CHECKS[name])
        for name, value, limit, ok, unit in rows
    ]

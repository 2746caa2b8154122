"""Trips under building sway: the car travelling through the rope's resonance band while
the building sways harmonically, for several profiles and a slower run.

The car departs from its floor with the rope in its damped steady state there (parked
under the sway, :mod:`symbolic.sway`) and travels under the same sway
(:func:`planning.yardstick.sway_trip`: the responses y_c and y_s to a cos ωt and a sin ωt,
every phase φ of the sway their combination y_φ = cos φ y_c − sin φ y_s); the worst phase
at each point and time is |y| = √(y_c² + y_s²), and the energy at arrival is the
yardstick's, the worst over φ (:meth:`planning.yardstick.SwayTrip.worst_energy_J`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hoistcable.planning.profile import PiecewiseProfile
from hoistcable.planning.ruckig_trajectory import plan_ruckig
from hoistcable.planning.yardstick import steady_start as _steady_start  # noqa: F401 (its old name)
from hoistcable.planning.yardstick import sway_ends, sway_trip
from hoistcable.symbolic.building import Building, Harmonics
from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.errors import ParameterError

__all__ = [
    "SLOWER_SPEEDS",
    "TripStudy",
    "TripUnderSway",
    "format_trips",
    "plot_trips",
    "sway_ends",
    "trip_profiles",
    "trip_study",
    "trip_under_sway",
]

SLOWER_SPEEDS = (0.75, 0.5)  # fractions of v_max of the slower ruckig runs


@dataclass(frozen=True)
class TripUnderSway:
    """One profile's trip under the sway, worst over the sway's phase."""

    name: str
    duration_s: float
    peak_velocity_m_s: float
    time_s: np.ndarray
    floor: np.ndarray  # the car's floor (fractional) at each time
    envelope_m: np.ndarray  # largest |y − u_building| along the rope, worst phase
    arrival_energy_J: float  # worst over the phase
    departure_energy_J: float  # the parked steady state's, worst over the phase

    @property
    def peak_m(self) -> float:
        return float(self.envelope_m.max())

    @property
    def peak_floor(self) -> float:
        return float(self.floor[int(np.argmax(self.envelope_m))])

    def as_dict(self, samples: int = 200) -> dict:
        step = max(1, self.time_s.size // samples)
        return {
            "name": self.name,
            "duration_s": self.duration_s,
            "peak_velocity_m_s": self.peak_velocity_m_s,
            "peak_relative_displacement_m": self.peak_m,
            "peak_floor": self.peak_floor,
            "arrival_energy_J": self.arrival_energy_J,
            "departure_energy_J": self.departure_energy_J,
            "time_s": self.time_s[::step].tolist(),
            "floor": self.floor[::step].tolist(),
            "envelope_m": self.envelope_m[::step].tolist(),
        }


def trip_under_sway(
    model: CableModel,
    building: Building,
    profile: PiecewiseProfile,
    sway: Harmonics,
    *,
    name: str,
    intervals: int = 600,
    points: int = 101,
) -> TripUnderSway:
    """The trip of ``profile`` from the elevator's l0 under the harmonic ``sway`` (model's
    ζ), started on the parked steady state; worst over the sway's phase."""
    trip = sway_trip(model, building, profile, sway, intervals=intervals)
    c, s = trip.cos, trip.sin
    z_top = building.machine_room_height_m
    xi = np.linspace(0.0, 1.0, points)
    heights = z_top - xi[None, :] * c.length_m[:, None]
    share = building.shape(heights) / building.shape(z_top)
    relative = [r.field(xi) - r.end_motion[0][:, None] * share for r in (c, s)]
    envelope = np.sqrt(relative[0] ** 2 + relative[1] ** 2).max(axis=1)
    floor = 1 + (z_top - c.length_m) / building.floor_height_m
    return TripUnderSway(
        name=name,
        duration_s=profile.duration_s,
        peak_velocity_m_s=profile.peak_velocity_m_s,
        time_s=c.time_s,
        floor=floor,
        envelope_m=envelope,
        arrival_energy_J=trip.worst_energy_J(-1),
        departure_energy_J=trip.worst_energy_J(0),
    )


def trip_profiles(
    reference: PiecewiseProfile,
    optimal: PiecewiseProfile | None = None,
    slower: tuple[float, ...] = SLOWER_SPEEDS,
) -> dict[str, PiecewiseProfile]:
    """The profiles of a trip study: the quintic ``reference``, ruckig at its peak |v|,
    |a|, |j|, the ``optimal`` one when given, and ruckig at the ``slower`` fractions of the
    peak speed (the same |a| and |j|): a slower run through the resonance band."""
    v, acc, jerk = (
        reference.peak_velocity_m_s,
        reference.peak_acceleration_m_s2,
        reference.peak_jerk_m_s3,
    )
    out = {"quintic": reference, "ruckig": plan_ruckig(reference.travel_m, v, acc, jerk)}
    if optimal is not None:
        out["optimal"] = optimal
    for fraction in slower:
        if not 0 < fraction < 1:
            raise ParameterError("slower", fraction, "must be fractions of v_max in (0, 1)")
        out[f"ruckig at {fraction:g} v_max"] = plan_ruckig(
            reference.travel_m, fraction * v, acc, jerk
        )
    return out


@dataclass(frozen=True)
class TripStudy:
    """Trips through the building's resonance band: one :class:`TripUnderSway` a profile
    and the floors where the rope's first frequency lies within the band."""

    target: str
    building_frequency_Hz: float
    band_Hz: tuple[float, float]
    resonant_floors: list[int]
    damping_ratio: float
    trips: list[TripUnderSway]

    def best(self, key: str) -> str:
        """The profile with the least ``peak`` displacement or ``arrival`` energy."""
        value = {"peak": lambda r: r.peak_m, "arrival": lambda r: r.arrival_energy_J}[key]
        return min(self.trips, key=value).name

    def summary(self, samples: int = 200) -> dict:
        return {
            "target": self.target,
            "building_frequency_Hz": self.building_frequency_Hz,
            "band_Hz": list(self.band_Hz),
            "resonant_floors": self.resonant_floors,
            "damping_ratio": self.damping_ratio,
            "least_peak": self.best("peak"),
            "least_arrival_energy": self.best("arrival"),
            "trips": [r.as_dict(samples) for r in self.trips],
        }


def trip_study(
    case,
    study,
    *,
    optimal: bool = True,
    slower: tuple[float, ...] = SLOWER_SPEEDS,
    intervals: int = 600,
    optimal_options: dict | None = None,
) -> TripStudy:
    """The trips of :func:`trip_profiles` under the harmonic sway of ``study`` (a
    :class:`analysis.sway.study.SwayStudy`: its target, building, sway, ζ, modes and
    basis); ``optimal`` adds :func:`planning.optimal.optimize_profile`'s final-energy
    optimum of the target's cable (``optimal_options`` passed on)."""
    from hoistcable.planning.catalog import named_profile

    if study.sway.frequency_Hz.size != 1:
        raise ParameterError(
            "--trip", study.sway.source, "needs a harmonic sway: not with --record or --random"
        )
    system = case.target(study.target)
    reference = named_profile(case, "quintic", study.target)
    best = None
    if optimal:
        from hoistcable.planning.optimal import optimize_profile

        best = optimize_profile(
            system, **{"require_success": True, **(optimal_options or {})}
        ).profile
    model = CableModel(system, study.modes, study.basis, damping_ratio=study.damping_ratio)
    trips = [
        trip_under_sway(model, study.building, p, study.sway, name=name, intervals=intervals)
        for name, p in trip_profiles(reference, best, slower).items()
    ]
    m = study.map
    first = m.frequencies_Hz[:, 0]
    lo, hi = m.band_Hz
    crossing = [int(f) for f, f1 in zip(m.floors, first, strict=True) if lo <= f1 <= hi]
    return TripStudy(
        study.target, m.building_frequency_Hz, (lo, hi), crossing, study.damping_ratio, trips
    )


def format_trips(trips: TripStudy) -> str:
    """One line a profile, then which is best by peak and by arrival energy."""
    floors = trips.resonant_floors
    where = f"floors {floors[0]}-{floors[-1]}" if floors else "no floor"
    lines = [
        f"trips under sway ({trips.target}, building {trips.building_frequency_Hz:.4g} Hz, "
        f"rope's first mode in the band at {where}, ζ = {trips.damping_ratio:g}; worst over "
        "the sway's phase; the car departs with the rope in its parked steady state):",
        f"{'profile':>24} {'T [s]':>7} {'v [m/s]':>8} {'peak rel. [m]':>13} {'at floor':>8} "
        f"{'E arrival [J]':>13}",
    ]
    for r in trips.trips:
        lines.append(
            f"{r.name:>24} {r.duration_s:>7.4g} {r.peak_velocity_m_s:>8.4g} {r.peak_m:>13.4g} "
            f"{r.peak_floor:>8.1f} {r.arrival_energy_J:>13.4g}"
        )
    lines.append(
        f"least peak displacement: {trips.best('peak')}; least energy at arrival: "
        f"{trips.best('arrival')} (energy parked at departure "
        f"{trips.trips[0].departure_energy_J:.4g} J)"
    )
    return "\n".join(lines)


def plot_trips(trips: TripStudy | dict):
    """The envelope of the rope's largest displacement relative to the shaft against the
    car's floor, one line a profile, the resonance band's floors shaded; from a study or
    its :meth:`TripStudy.summary`."""
    import matplotlib.pyplot as plt

    data = trips.summary() if isinstance(trips, TripStudy) else trips
    fig, axis = plt.subplots(figsize=(7.5, 4.5))
    for r in data["trips"]:
        label = f"{r['name']} ({r['duration_s']:.3g} s)"
        axis.plot(r["floor"], r["envelope_m"], lw=1.2, label=label)
    if data["resonant_floors"]:
        f = data["resonant_floors"]
        axis.axvspan(f[0] - 0.5, f[-1] + 0.5, color="tab:red", alpha=0.15, label="f1 in the band")
    axis.set_xlabel("floor of the car")
    axis.set_ylabel("largest rope displacement relative to the shaft [m]")
    axis.set_title(f"trips through resonance, worst sway phase, ζ = {data['damping_ratio']:g}")
    axis.grid(True, alpha=0.3)
    axis.legend(fontsize=8)
    return fig

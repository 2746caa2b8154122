"""The residual-energy yardstick: the rope's vibration energy at arrival under a profile,
simulated on a given cable model. The front, the sweep, the study and the verification of
an optimum all measure with it, so that their numbers compare.

It simulates the model itself, never a reduced form of it (the default method of a stiff
basis): an optimum planned on a reduced model is checked on the full one.

Without sway, the trip departs from the state given (default the system's disturbance,
Eq. 62/63; a :class:`planning.measured_state.MeasuredState` by its field) and the energy
is the model's at the profile's end.

Under a building's harmonic sway (a :class:`planning.sway_objective.SwayLoad`, what the
``sway-energy`` objective plans for), the rope departs from its floor in its damped
steady state parked there (:mod:`symbolic.sway`) and travels under the same sway. The
response is linear in the sway, so the responses y_c and y_s to a cos ωt and a sin ωt give
every phase φ of the sway, y_φ = cos φ y_c − sin φ y_s; the worst energy at arrival over φ
is the larger eigenvalue of the 2 x 2 form E(φ) = (cos φ, −sin φ) [[E_cc, E_cs], [E_cs,
E_ss]] (cos φ, −sin φ)ᵀ, its cross term by polarisation (one more energy evaluation, no
more simulation): the sway-energy objective's quantity, here by the simulator.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from hoistcable.planning.limits import check_instance
from hoistcable.planning.measured_state import MeasuredState
from hoistcable.planning.motion import car_motion
from hoistcable.planning.profile import PiecewiseProfile
from hoistcable.planning.sway_objective import SwayLoad
from hoistcable.symbolic.building import Building, Harmonics
from hoistcable.symbolic.cable import CableModel, shift_functions
from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.integrators import default_method
from hoistcable.symbolic.simulation import SimulationResult, simulate, whole_field_energy
from hoistcable.symbolic.sway import RopeSway

__all__ = [
    "YARDSTICK_INTERVALS",
    "Arrival",
    "SwayTrip",
    "arrival",
    "residual_energy",
    "steady_start",
    "sway_ends",
    "sway_trip",
    "with_damping",
]

YARDSTICK_INTERVALS = 200  # output intervals of the trip (the Gauss method's steps divide them)


@dataclass(frozen=True)
class Arrival:
    """The energy at arrival and the simulations it is read from: one response, or under
    sway the responses to the sway's cos and sin parts."""

    energy_J: float
    responses: tuple[SimulationResult, ...]
    sway: SwayLoad | None = None

    @property
    def method(self) -> str:
        """The simulator's method (a key of :data:`symbolic.simulation.INTEGRATORS`)."""
        return str(self.responses[0].stats["method"])


def arrival(
    model: CableModel,
    profile: PiecewiseProfile,
    sway: SwayLoad | None = None,
    initial_state: MeasuredState | None = None,
    *,
    end_time_s: float | None = None,
    intervals: int = YARDSTICK_INTERVALS,
) -> Arrival:
    """The trip of ``profile`` on ``model`` from the elevator's l0 to the profile's end (or
    ``end_time_s``, the car at rest after it) and its energy at arrival (module docstring);
    a simulation that fails raises :class:`symbolic.simulation.SimulationError`.
    ``initial_state``: the cable's state at departure, default Eq. (62); not with ``sway``,
    whose trip departs in the parked steady state. Under ``sway`` the rope is damped by the
    sway's ζ (as the sway-energy objective plans it), whatever the model's own."""
    check_instance("model", model, CableModel)
    check_instance("profile", profile, PiecewiseProfile)
    end = profile.end_time_s if end_time_s is None else end_time_s
    if sway is not None:
        check_instance("sway", sway, SwayLoad)
        if initial_state is not None:
            raise ParameterError(
                "initial_state",
                initial_state.source,
                "not with sway: the trip under sway departs in the parked steady state",
            )
        harmonic = Harmonics([sway.frequency_Hz], [sway.amplitude_m])
        damped = with_damping(model, sway.damping_ratio)
        trip = sway_trip(
            damped, sway.building, profile, harmonic, end_time_s=end, intervals=intervals
        )
        return Arrival(trip.worst_energy_J(-1), (trip.cos, trip.sin), sway)
    start = {}
    if initial_state is not None:
        check_instance("initial_state", initial_state, MeasuredState)
        # the state's field y(x, 0), y_t(x, 0), projected on this model
        start = {
            "initial_displacement": initial_state.displacement,
            "initial_velocity": initial_state.velocity,
        }
    response = simulate(
        model,
        car_motion(profile, model.system.elevator.initial_length_m),
        end,
        intervals=intervals,
        **start,
        method=default_method(model, full_model=True),
        check=True,
    )
    return Arrival(float(response.energy_J[-1]), (response,))


def residual_energy(
    model: CableModel,
    profile: PiecewiseProfile,
    sway: SwayLoad | None = None,
    initial_state: MeasuredState | None = None,
    **options: Any,
) -> float:
    """E(T) [J] of ``profile`` on ``model``: the energy at arrival of :func:`arrival` (its
    ``options``: ``end_time_s``, ``intervals``), under ``sway`` the worst over its phase."""
    return arrival(model, profile, sway, initial_state, **options).energy_J


def with_damping(model: CableModel, damping_ratio: float) -> CableModel:
    """``model`` with the modal damping ratio ζ (itself if it has that ζ)."""
    if damping_ratio == model.damping_ratio:
        return model
    return CableModel(
        model.system,
        model.n,
        model.basis,
        tension=model.tension_name,
        bending_stiffness_N_m2=model.bending_stiffness_N_m2,
        damping_ratio=damping_ratio,
        **dict(model.tension_options),
    )


def sway_ends(
    building: Building, motion: ca.Function, sway: Harmonics, phase: float
) -> ca.Function:
    """(u_top, u̇_top, ü_top, u_car, u̇_car, ü_car)(t) of a harmonic sway of phase φ,
    u_top = |a| cos(ωt + φ), u_car = u_top φ(z_car(t))/φ(z_top), z_car = z_top − l(t)."""
    t = ca.SX.sym("t")
    omega = 2 * np.pi * float(sway.frequency_Hz[0])
    top = float(np.abs(sway.amplitude_m[0])) * ca.cos(omega * t + phase)
    z_top = building.machine_room_height_m
    ratio = building.shape_expression(z_top - motion(t)[0]) / float(building.shape(z_top))
    rows = []
    for u in (top, top * ratio):
        u_dot = ca.jacobian(u, t)
        rows += [u, u_dot, ca.jacobian(u_dot, t)]
    return ca.Function("sway_ends", [t], [ca.vertcat(*rows)])


def steady_start(rope: RopeSway, length_m: float, omega: float, top, car, zeta: float):
    """y(ξ, 0) and y_t(ξ, 0) of the parked steady state (complex amplitudes top, car)."""
    Q = rope.remainder(length_m, omega, top, car, zeta)[0]
    basis = rope.model.basis

    def field(xi, coefficients, a_top, a_car):
        ends = shift_functions(xi) @ np.array([a_top, a_car])
        return ends + basis.evaluate(xi, 0) @ coefficients / np.sqrt(length_m)

    return (
        lambda xi: field(xi, Q, top, car).real,
        lambda xi: field(xi, 1j * omega * Q, 1j * omega * top, 1j * omega * car).real,
    )


@dataclass(frozen=True)
class SwayTrip:
    """A trip's responses to the cos and the sin part of a harmonic sway, each started on
    its parked steady state; every phase is their combination (module docstring)."""

    model: CableModel
    cos: SimulationResult
    sin: SimulationResult

    def worst_energy_J(self, index: int = -1) -> float:
        """max over φ of the whole-field energy at output ``index`` (module docstring)."""
        c, s = self.cos, self.sin
        k = slice(index, None if index == -1 else index + 1)
        motion = np.vstack([c.length_m[k], c.length_dot_m_s[k], c.length_ddot_m_s2[k]])
        tension = c.top_of_car_tension_N[k]

        def energy(weight_c: float, weight_s: float) -> float:
            q = weight_c * c.q[k] + weight_s * s.q[k]
            q_dot = weight_c * c.q_dot[k] + weight_s * s.q_dot[k]
            ends = weight_c * c.end_motion[:, k] + weight_s * s.end_motion[:, k]
            states = np.vstack([q.T, q_dot.T])
            return float(whole_field_energy(self.model, states, motion, ends, tension)[0])

        Ecc, Ess = energy(1.0, 0.0), energy(0.0, 1.0)
        Ecs = energy(np.sqrt(0.5), np.sqrt(0.5)) - 0.5 * (Ecc + Ess)
        return float(np.linalg.eigvalsh(np.array([[Ecc, Ecs], [Ecs, Ess]]))[-1])


def sway_trip(
    model: CableModel,
    building: Building,
    profile: PiecewiseProfile,
    sway: Harmonics,
    *,
    end_time_s: float | None = None,
    intervals: int = 600,
) -> SwayTrip:
    """The trip of ``profile`` from the elevator's l0 under the harmonic ``sway`` of
    ``building`` (the model's ζ), started on the parked steady state, until the profile's
    end (or ``end_time_s``)."""
    if sway.frequency_Hz.size != 1:
        raise ParameterError("sway", sway.source, "a trip needs a harmonic sway (one frequency)")
    e = model.system.elevator
    motion = car_motion(profile, e.initial_length_m)
    l0, omega = e.initial_length_m, 2 * np.pi * float(sway.frequency_Hz[0])
    a = float(np.abs(sway.amplitude_m[0]))
    z_top = building.machine_room_height_m
    ratio0 = float(building.shape(z_top - l0) / building.shape(z_top))
    rope = RopeSway(model)
    runs = []
    for phase, amplitude in ((0.0, a), (-np.pi / 2, -1j * a)):
        shape, velocity = steady_start(
            rope, l0, omega, amplitude, ratio0 * amplitude, model.damping_ratio
        )
        runs.append(
            simulate(
                model,
                motion,
                profile.end_time_s if end_time_s is None else end_time_s,
                intervals=intervals,
                initial_displacement=shape,
                initial_velocity=velocity,
                ends=sway_ends(building, motion, sway, phase),
                method=default_method(model, full_model=True),
                check=True,
            )
        )
    return SwayTrip(model, *runs)

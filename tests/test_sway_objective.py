"""The sway-energy objective of optimize: the NLP's energies at arrival under sway against
an independent simulation, and its checks."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from hoistcable.analysis.sway.trips import _steady_start, sway_ends
from hoistcable.planning.motion import car_motion
from hoistcable.planning.optimal import _substeps
from hoistcable.planning.profile import ProfileError
from hoistcable.planning.structured import optimize_structured
from hoistcable.planning.sway_objective import SwayLoad, sway_epigraph
from hoistcable.planning.transcriptions.shooting import profile_from_controls, taylor
from hoistcable.symbolic import ParameterError, paper_case
from hoistcable.symbolic.building import Harmonics, load_building
from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.simulation import simulate
from hoistcable.symbolic.sway import RopeSway

CASE = paper_case()
BUILDING = load_building().with_options(period_s=2.5)


def test_nlp_energies_under_sway_are_the_simulators():
    # a rest-to-rest jerk sequence on the NLP's grid (±J pulses, 150 m in 40 s); the NLP's
    # worst-phase energies at arrival (Gauss steps at its substeps, the phases combined by
    # superposition) against CVODES (rtol 1e-10) run at each phase from its own parked
    # steady state: measured within 4e-5; tolerance 2e-4
    system = CASE.prototype
    load = SwayLoad(BUILDING, damping_ratio=0.02)
    N, T = 40, 40.0
    u = np.zeros(N)
    u[[0, -1]], u[[1, -2]] = 1.0, -1.0
    u *= system.elevator.travel_m / profile_from_controls(u, T, 3, {}).end_position_m
    profile = profile_from_controls(u, T, 3, {})
    model = CableModel(system, 8, "clamped")
    U = ca.MX.sym("U", N)
    epigraph = sway_epigraph(model, load, U, T, _substeps(model, T / N), 3, taylor)
    at_u = ca.Function("E", [U], [ca.vertcat(*epigraph.energies, epigraph.worst)])
    energies = np.asarray(at_u(u)).ravel()
    damped = CableModel(system, 8, "clamped", damping_ratio=0.02)
    motion = car_motion(profile, system.elevator.initial_length_m)
    sway = Harmonics([BUILDING.frequency_Hz], [BUILDING.top_amplitude_m])
    omega = 2 * np.pi * BUILDING.frequency_Hz
    arrival = []
    for phase in (0.0, np.pi / 2, np.pi / 4):
        a = BUILDING.top_amplitude_m * np.exp(1j * phase)  # the car at floor 1 stands still
        shape, velocity = _steady_start(RopeSway(damped), 171.0, omega, a, 0 * a, 0.02)
        run = simulate(
            damped,
            motion,
            profile.end_time_s,
            intervals=200,
            initial_displacement=shape,
            initial_velocity=velocity,
            ends=sway_ends(BUILDING, motion, sway, phase),
            rtol=1e-10,
        )
        arrival.append(run.energy_J[-1])
    assert energies[:2] == pytest.approx(arrival[:2], rel=2e-4)
    # the worst over every phase bounds the run at φ = π/4 and is at least both ends
    assert max(arrival) <= energies[2] * (1 + 2e-4) and energies[2] >= max(energies[:2])


def test_sway_objective_inputs_are_checked():
    with pytest.raises(ParameterError, match="damping"):
        SwayLoad(BUILDING, damping_ratio=0.0)
    with pytest.raises(ProfileError, match="optimize_profile only"):
        optimize_structured(CASE.prototype, objective="sway-energy")


def test_the_problem_cache_tells_sway_loads_apart_by_value():
    # the built NLP is reused for an equal problem: equal loads (built apart) give one key,
    # a load at another frequency or damping another
    from hoistcable.planning.problem import TripProblem

    def key(load):
        problem = TripProblem.of(CASE.prototype, objective="sway-energy", modes=4, sway=load)
        return problem.key()

    same = key(SwayLoad(BUILDING, damping_ratio=0.02))
    assert key(SwayLoad(load_building().with_options(period_s=2.5), damping_ratio=0.02)) == same
    assert key(SwayLoad(BUILDING, damping_ratio=0.03)) != same
    assert key(SwayLoad(BUILDING, frequency_Hz=0.5, damping_ratio=0.02)) != same

"""The residual-energy yardstick: a profile's energy at arrival on a cable model, from the
state given or, under a building's harmonic sway, the worst over its phase from the parked
steady state; and the verification of an optimum with it."""

from __future__ import annotations

import numpy as np
import pytest

from hoistcable.planning.measured_state import modal_state
from hoistcable.planning.motion import car_motion
from hoistcable.planning.quintic import quintic_for
from hoistcable.planning.sway_objective import SwayLoad
from hoistcable.planning.yardstick import arrival, residual_energy, steady_start, sway_ends
from hoistcable.symbolic import ParameterError, paper_case
from hoistcable.symbolic.building import Harmonics, load_building
from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.simulation import quartic_disturbance, simulate
from hoistcable.symbolic.sway import RopeSway

CASE = paper_case()
SYSTEM = CASE.prototype
BUILDING = load_building().with_options(period_s=2.5)  # the rope's f1 crosses 0.4 Hz
MODEL = CableModel(SYSTEM, 6, "clamped")
QUINTIC = quintic_for(SYSTEM.elevator)


def test_the_energy_after_arrival_stays():
    # undamped, with the car at rest at l_end the cable's equations are time-invariant and
    # conservative: E(t) is constant after arrival (CVODES at rtol 1e-8 over 20 s more:
    # measured 1e-7; tolerance 1e-6)
    energy = residual_energy(MODEL, QUINTIC)
    later = residual_energy(MODEL, QUINTIC, end_time_s=QUINTIC.end_time_s + 20.0)
    assert later == pytest.approx(energy, rel=1e-6)
    assert energy > 0


def test_a_measured_state_departs_as_given():
    # the model's own state of Eq. (62) given as a measured state: its field projected on
    # the same basis is itself (measured within 3e-15), so the trip and its energy at
    # arrival are the default's to CVODES' rtol 1e-8 (measured 2.3e-8; tolerance 1e-6)
    l0, n = SYSTEM.elevator.initial_length_m, MODEL.n
    x0 = MODEL.initial_state(l0, 0.0, quartic_disturbance(SYSTEM.disturbance.amplitude_m))
    state = modal_state(MODEL, x0[:n], x0[n:])
    given = residual_energy(MODEL, QUINTIC, initial_state=state)
    assert given == pytest.approx(residual_energy(MODEL, QUINTIC), rel=1e-6)
    # twice the amplitude: four times the energy (the equations are linear in the state,
    # CVODES' atol scales with it)
    doubled = modal_state(MODEL, 2 * x0[:n], 2 * x0[n:])
    assert residual_energy(MODEL, QUINTIC, initial_state=doubled) == pytest.approx(
        4 * given, rel=1e-6
    )
    with pytest.raises(ParameterError, match="initial_state"):
        residual_energy(MODEL, QUINTIC, SwayLoad(BUILDING), state)
    with pytest.raises(ParameterError, match="sway"):
        residual_energy(MODEL, QUINTIC, BUILDING)


def test_under_sway_it_is_the_worst_of_every_phase():
    # three runs started each on its own parked steady state at the phases 0, π/2 and
    # −π/4 of the sway give E_cc, E_ss and the cross term (E(−π/4) = (E_cc + E_ss)/2 +
    # E_cs); the worst over φ is the larger eigenvalue of [[E_cc, E_cs], [E_cs, E_ss]]. The
    # yardstick combines two runs instead; the model's own ζ = 0 gives way to the sway's.
    # The runs differ by CVODES' rtol 1e-8, the cross term a difference of energies (measured
    # 1.8e-6 relative; tolerance 1e-5)
    load = SwayLoad(BUILDING, damping_ratio=0.02)
    measured = arrival(MODEL, QUINTIC, load)
    assert measured.sway is load and len(measured.responses) == 2
    damped = CableModel(SYSTEM, 6, "clamped", damping_ratio=0.02)
    motion = car_motion(QUINTIC, SYSTEM.elevator.initial_length_m)
    sway = Harmonics([BUILDING.frequency_Hz], [BUILDING.top_amplitude_m])
    omega = 2 * np.pi * BUILDING.frequency_Hz
    z_top = BUILDING.machine_room_height_m
    ratio = float(BUILDING.shape(z_top - 171.0) / BUILDING.shape(z_top))
    energies = []
    for phase in (0.0, np.pi / 2, -np.pi / 4):
        a = BUILDING.top_amplitude_m * np.exp(1j * phase)
        shape, velocity = steady_start(RopeSway(damped), 171.0, omega, a, ratio * a, 0.02)
        run = simulate(
            damped,
            motion,
            QUINTIC.end_time_s,
            intervals=200,
            initial_displacement=shape,
            initial_velocity=velocity,
            ends=sway_ends(BUILDING, motion, sway, phase),
        )
        energies.append(float(run.energy_J[-1]))
    Ecc, Ess, diagonal = energies
    Ecs = diagonal - 0.5 * (Ecc + Ess)
    worst = np.linalg.eigvalsh(np.array([[Ecc, Ecs], [Ecs, Ess]]))[-1]
    assert measured.energy_J == pytest.approx(worst, rel=1e-5)
    assert measured.energy_J >= max(energies) * (1 - 1e-5)


@pytest.mark.slow
def test_a_sway_energy_optimum_is_verified_under_its_sway():
    # the sway-energy optimum of clamped n = 3 (IPOPT in about a minute), verified at the
    # same n: its worst energy at arrival over the sway's phase against the NLP's own
    # (its Gauss steps set by the stability of the model's highest mode, not by the
    # sway: 19 an interval here, measured 2.3e-3 off CVODES; tolerance 1e-2), and against
    # the trip under sway of sway_trips for the same profile (another output grid: measured
    # 1.3e-7; tolerance 1e-5). Without the sway the yardstick measures another trip, from
    # the disturbance of Eq. (62) (3.6 J against 0.36 J here): a check without it is
    # refused.
    from hoistcable.analysis.sway.trips import trip_under_sway
    from hoistcable.planning.optimal import optimize_profile, verify_optimal
    from hoistcable.symbolic.building import harmonic_sway

    load = SwayLoad(BUILDING, damping_ratio=0.02)
    result = optimize_profile(
        SYSTEM,
        objective="sway-energy",
        sway=load,
        modes=3,
        basis="clamped",
        intervals=40,
        require_success=True,
    )
    check = verify_optimal(result, SYSTEM, modes=3, sway=load)
    assert check["check_sway"] == {
        "frequency_Hz": BUILDING.frequency_Hz,
        "amplitude_m": BUILDING.top_amplitude_m,
        "damping_ratio": 0.02,
    }
    assert check["residual_energy_J"] == pytest.approx(result.objective_value, rel=1e-2)
    trip = trip_under_sway(
        CableModel(SYSTEM, 3, "clamped", damping_ratio=0.02),
        BUILDING,
        result.profile,
        harmonic_sway(BUILDING),
        name="sway-energy optimum",
    )
    assert check["residual_energy_J"] == pytest.approx(trip.arrival_energy_J, rel=1e-5)
    # the quintic under the same sway, measured the same way (verified gain measured 59 %)
    assert check["gain_percent"] > 0
    model = CableModel(SYSTEM, 3, "clamped")
    assert residual_energy(model, result.profile) > 5 * check["residual_energy_J"]
    with pytest.raises(ParameterError, match="sway"):
        verify_optimal(result, SYSTEM, modes=3)


@pytest.mark.slow
def test_the_optimize_command_verifies_under_the_sway_it_planned_for(capsys):
    # the case's [building] carried to the prototype, as the command plans with it: the
    # check names that sway, and at the NLP's n the worst energy at arrival is the NLP's
    # (measured 4.9e-4 off; tolerance 1e-2, as above)
    import json

    from hoistcable.analysis.cli.commands import main
    from hoistcable.planning.sway_objective import sway_load_for

    argv = ["optimize", "--objective", "sway-energy", "--basis", "clamped", "--modes", "3"]
    assert main([*argv, "--check-modes", "3", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    load = sway_load_for(CASE, CASE.building, "prototype")
    assert summary["check"]["check_sway"] == {
        "frequency_Hz": load.frequency_Hz,
        "amplitude_m": load.amplitude_m,
        "damping_ratio": load.damping_ratio,
    }
    assert summary["check"]["residual_energy_J"] == pytest.approx(
        summary["objective_value"], rel=1e-2
    )

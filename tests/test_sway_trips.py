"""Trips under building sway: superposition over the sway's phase, the parked start."""

from __future__ import annotations

import numpy as np
import pytest

from hoistcable.analysis.sway.trips import sway_ends, trip_profiles, trip_under_sway
from hoistcable.planning.catalog import named_profile
from hoistcable.planning.motion import car_motion
from hoistcable.planning.yardstick import steady_start
from hoistcable.symbolic import ParameterError, paper_case
from hoistcable.symbolic.building import Harmonics, harmonic_sway, load_building
from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.simulation import simulate
from hoistcable.symbolic.sway import RopeSway, floor_response

CASE = paper_case()
BUILDING = load_building().with_options(period_s=2.5)  # the rope's f1 crosses 0.4 Hz at floor 20
MODEL = CableModel(CASE.prototype, 12, "layered", damping_ratio=0.02)


@pytest.fixture(scope="module")
def quintic_trip():
    profile = named_profile(CASE, "quintic", "prototype")
    return profile, trip_under_sway(
        MODEL, BUILDING, profile, harmonic_sway(BUILDING), name="quintic", intervals=300
    )


def test_trip_starts_on_the_parked_steady_state(quintic_trip):
    # the envelope at departure is the frequency domain's relative amplitude at floor 1
    # (an independent computation on 801 points against 101 here: the sampled peak is
    # within 1 − cos(π/100) ≈ 5e-4 of it; tolerance 2e-3)
    _, trip = quintic_trip
    parked = floor_response(RopeSway(MODEL), BUILDING, 1, harmonic_sway(BUILDING))
    assert trip.envelope_m[0] == pytest.approx(parked.relative_amplitude_m, rel=2e-3)
    assert trip.floor[0] == pytest.approx(1.0) and trip.floor[-1] == pytest.approx(51.0)


def test_worst_phase_bounds_a_direct_run_at_another_phase(quintic_trip):
    # linearity: a run at φ = 1 rad started on its own parked state stays below the
    # worst-phase envelope everywhere and touches it nowhere above it; its energy at arrival
    # is at most the worst (to the integrators' 1e-6 of the peak)
    profile, trip = quintic_trip
    phase = 1.0
    motion = car_motion(profile, CASE.prototype.elevator.initial_length_m)
    sway = harmonic_sway(BUILDING)
    turned = Harmonics(sway.frequency_Hz, sway.amplitude_m * np.exp(1j * phase))
    a = complex(turned.amplitude_m[0])
    ratio = float(BUILDING.car_ratio(1))
    shape, velocity = steady_start(RopeSway(MODEL), 171.0, 2 * np.pi / 2.5, a, ratio * a, 0.02)
    run = simulate(
        MODEL,
        motion,
        profile.end_time_s,
        intervals=300,
        initial_displacement=shape,
        initial_velocity=velocity,
        ends=sway_ends(BUILDING, motion, sway, phase),
        method="gauss",  # the model the trip study measured (the yardstick's)
    )
    xi = np.linspace(0, 1, 101)
    heights = BUILDING.machine_room_height_m - xi[None, :] * run.length_m[:, None]
    share = BUILDING.shape(heights) / BUILDING.shape(BUILDING.machine_room_height_m)
    direct = np.abs(run.field(xi) - run.end_motion[0][:, None] * share).max(axis=1)
    assert np.all(direct <= trip.envelope_m * (1 + 1e-6))
    assert run.energy_J[-1] <= trip.arrival_energy_J * (1 + 1e-6)
    assert direct.max() > 0.5 * trip.peak_m  # the same size, not a vanishing run


def test_trip_profiles_and_bad_sway():
    reference = named_profile(CASE, "quintic", "prototype")
    profiles = trip_profiles(reference, slower=(0.5,))
    assert list(profiles) == ["quintic", "ruckig", "ruckig at 0.5 v_max"]
    slow = profiles["ruckig at 0.5 v_max"]
    assert slow.peak_velocity_m_s == pytest.approx(0.5 * reference.peak_velocity_m_s)
    assert slow.travel_m == pytest.approx(reference.travel_m)
    with pytest.raises(ParameterError, match="slower"):
        trip_profiles(reference, slower=(1.5,))
    two = Harmonics([0.2, 0.4], [0.05, 0.01], period_s=5.0)
    with pytest.raises(ParameterError, match="harmonic sway"):
        trip_under_sway(MODEL, BUILDING, reference, two, name="x")


def test_cli_trip_refusals(tmp_path, capsys):
    from hoistcable.analysis.cli.commands import main

    t = np.arange(0, 400, 0.1)
    record = tmp_path / "r.csv"
    u = 0.05 * np.sin(0.5 * np.pi * t) + 0.02 * np.sin(np.pi * t)  # two harmonics
    rows = "\n".join(f"{float(a)!r},{float(b)!r}" for a, b in zip(t, u, strict=True))
    record.write_text("time_s,displacement_m\n" + rows)
    assert main(["sway", "--trip", "--no-optimal", "--modes", "8", "--record", str(record)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("hoistcable: error: --trip") and "harmonic sway" in err
    assert main(["sway", "--trip-plot", str(tmp_path / "t.png")]) == 2
    assert "give --trip too" in capsys.readouterr().err

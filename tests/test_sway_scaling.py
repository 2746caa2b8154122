"""A sway case carried to a scaled model by the scaling laws and mapped back (Eq. 7)."""

from __future__ import annotations

import dataclasses

import numpy as np

from hoistcable.analysis.studies.comparison import energy_error_percent
from hoistcable.analysis.sway.trips import sway_ends
from hoistcable.planning.motion import car_motion
from hoistcable.planning.quintic import quintic_for
from hoistcable.symbolic import paper_case
from hoistcable.symbolic.building import Harmonics, load_building
from hoistcable.symbolic.cable import CableModel, shift_functions
from hoistcable.symbolic.pigroups import characteristic_pi_groups
from hoistcable.symbolic.scaling import Similarity, fully_scaled_model
from hoistcable.symbolic.simulation import quartic_disturbance, simulate

CASE = paper_case()


def _swayed_trip(system, building):
    """The quintic trip from floor 1 under the building's harmonic sway, the system's
    quartic disturbance on the sway's shape at the start, ζ = 1 %."""
    profile = quintic_for(system.elevator)
    motion = car_motion(profile, system.elevator.initial_length_m)
    sway = Harmonics([building.frequency_Hz], [building.top_amplitude_m])
    a, ratio = building.top_amplitude_m, float(building.car_ratio(1))
    bump = quartic_disturbance(system.disturbance.amplitude_m)
    return simulate(
        CableModel(system, 14, "layered", damping_ratio=0.01),
        motion,
        profile.end_time_s,
        intervals=300,
        ends=sway_ends(building, motion, sway, 0.0),
        initial_displacement=lambda xi: bump(xi) + shift_functions(xi) @ [a, ratio * a],
    )


def test_fully_scaled_model_predicts_a_sway_case_within_its_mismatch():
    # the fully scaled design (Eqs. 11-13, the paper's band, the prototype's tension law)
    # matches Π1-Π9 to rounding (checked to 1e-12), so its ε for any case is the
    # integrators' error, not the design's. The building goes over with it: heights and
    # amplitude by l0m/l0p, the period by Eq. (7). Its response, mapped back (energy by
    # Similarity, displacement by l0m/l0p, time by Eq. 7), is the prototype's under the
    # sway through resonance (f1 meets 0.4 Hz at floor 20): measured ε = 8e-8 % and 1.2e-8
    # of the peak displacement; tolerances 1e-5 % and 1e-6, the steps of both Gauss runs
    # being the same in scaled time
    elevator = fully_scaled_model(CASE)
    similarity = Similarity.between(CASE.prototype.elevator, elevator)
    L = similarity.length_ratio
    d = CASE.prototype.disturbance
    scaled = dataclasses.replace(
        CASE.prototype,
        name="fully scaled",
        elevator=elevator,
        disturbance=dataclasses.replace(
            d, amplitude_m=d.amplitude_m * L, particle_offset_m=d.particle_offset_m * L
        ),
    )
    p, m = characteristic_pi_groups(CASE.prototype), characteristic_pi_groups(scaled)
    assert max(abs(m[k] / p[k] - 1) for k in p) < 1e-12
    building = load_building().with_options(period_s=2.5)
    prototype = _swayed_trip(CASE.prototype, building)
    model = _swayed_trip(scaled, building.scaled(L, similarity.time_ratio))
    np.testing.assert_allclose(model.time_s / similarity.time_ratio, prototype.time_s, rtol=1e-12)
    predicted = similarity.to_prototype("energy", model.energy_J)
    assert energy_error_percent(predicted, prototype.energy_J) < 1e-5
    peak = np.abs(prototype.particle_displacement_m).max()
    error = np.abs(model.particle_displacement_m / L - prototype.particle_displacement_m).max()
    assert error < 1e-6 * peak

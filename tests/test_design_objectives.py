"""Each objective of the design search against an independent computation of the same
quantity for one design."""

import dataclasses

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as sla

from hoistcable.analysis.design.checks import model_system
from hoistcable.analysis.design.objectives import (
    OBJECTIVES,
    Setting,
    first_frequency_ratios,
    prepare,
)
from hoistcable.analysis.design.search import DesignChoice
from hoistcable.analysis.studies.comparison import energy_error_percent
from hoistcable.planning.motion import car_motion
from hoistcable.planning.quintic import quintic_for
from hoistcable.planning.ruckig_trajectory import ruckig_for
from hoistcable.planning.scaled import scale_profile
from hoistcable.planning.yardstick import sway_ends
from hoistcable.symbolic.building import harmonic_sway
from hoistcable.symbolic.cable import CableModel, shift_functions
from hoistcable.symbolic.config import paper_lab
from hoistcable.symbolic.scaling import Similarity, fully_scaled_model
from hoistcable.symbolic.simulation import quartic_disturbance, simulate
from hoistcable.symbolic.tension import top_of_car_tension

MODES, BASIS = 6, "clamped"
# a design of the paper's lab, not the paper's model: a wider band, shorter, lighter car,
# slower than the paper's drive
CHOICE = DesignChoice("steel", 0.0254, 0.00038, 2.25, 0.8, 0.065, 1.0, "servomotor", 3.0)


@pytest.fixture(scope="module")
def design(case):
    return CHOICE.build(case, paper_lab()).system


def test_registry_names_the_objectives():
    assert list(OBJECTIVES) == ["epsilon", "gain", "sway", "frequency"]
    assert all(o.name == name and o.title for name, o in OBJECTIVES.items())


def _end_energy(system, profile):
    """E(T) of ``system`` from its disturbance (Eq. 62) under ``profile``, on its own grid."""
    run = simulate(
        system,
        car_motion(profile, system.elevator.initial_length_m),
        profile.end_time_s,
        modes=MODES,
        basis=BASIS,
        intervals=150,
    )
    return float(run.energy_J[-1])


def test_gain_is_two_simulations_each_and_eq51(case, design):
    # the "optimal" profile here is ruckig at the quintic's limits: any profile does, and
    # this one needs no NLP. The model's gain from its own two runs under the profiles
    # scaled by Eq. (51); the energies' common scale cancels in the ratio
    e = case.prototype.elevator
    quintic = quintic_for(e)
    other = ruckig_for(e, quintic.peak_jerk_m_s3)
    setting = Setting(MODES, BASIS, other)
    reference = prepare(case, ["gain"], setting)["gain"]
    score = OBJECTIVES["gain"].score(case, design, reference, setting)
    s = Similarity.between(case.prototype, design)
    prototype = 100 * (
        1 - _end_energy(case.prototype, other) / _end_energy(case.prototype, quintic)
    )
    predicted = 100 * (
        1
        - _end_energy(design, scale_profile(other, s))
        / _end_energy(design, scale_profile(quintic, s))
    )
    # the same trips on other output grids: CVODES at rtol 1e-8 gives E(T) to about 1e-7
    # of itself, the gains (a few %) to 1e-5 points; 1e-4 allowed
    assert score["prototype_gain_percent"] == pytest.approx(prototype, abs=1e-4)
    assert score["predicted_gain_percent"] == pytest.approx(predicted, abs=1e-4)
    assert score["value"] == pytest.approx(
        100 * abs(predicted - prototype) / abs(prototype), rel=1e-3
    )


def _fd_first_frequency_Hz(system, length_m):
    """f1 of -(T y')' + EI y'''' = ω² ρ y on [0, l], y = y' = 0 at both ends, by second-order
    finite differences (y' = 0 by the mirror ghost node), with the cable model's tension
    law at rest: T(x) = T0a(l) + e ρ g (l − x), x from the sheave or guide, T0a the band
    loop's (or T0) at constant velocity. The grid resolves the bending layer δ = √(EI/T)
    by 30 points (error (h/δ)² of the layer's share 2δ/l of f1), within 1500-24000 points,
    where the round-off of EI/h⁴ against ρω² stays below 1e-6."""
    e = system.elevator
    rho, EI = e.linear_density_kg_m, e.bending_stiffness_N_m2
    T0a = float(top_of_car_tension(system, length_m, 0.0))
    points = int(np.clip(30 * length_m / np.sqrt(EI / T0a), 1500, 24000))
    h = length_m / points
    x_mid = (np.arange(points) + 0.5) * h  # T at the half nodes
    T = T0a + e.gravity_sign * e.gravity_m_s2 * rho * (length_m - x_mid)
    n = points - 1  # interior nodes
    stiffness = (
        sp.diags([-T[1:-1], T[:-1] + T[1:], -T[1:-1]], [-1, 0, 1], shape=(n, n), format="lil")
        / h**2
    )
    bending = sp.diags(
        [np.ones(n - 2), -4 * np.ones(n - 1), 6 * np.ones(n), -4 * np.ones(n - 1), np.ones(n - 2)],
        [-2, -1, 0, 1, 2],
        shape=(n, n),
        format="lil",
    )
    bending[0, 0] = bending[-1, -1] = 7.0  # ghost y_-1 = y_1 (y' = 0), y_0 = 0
    K = (stiffness + EI / h**4 * bending).tocsc()
    omega2 = sla.eigsh(K, k=1, sigma=0.0, which="LM", return_eigenvectors=False)[0] / rho
    return float(np.sqrt(omega2) / (2 * np.pi))


def test_frequency_ratio_is_the_beams(case, design):
    # the layered basis at n = 14 gives the clamped tensioned beam's f1 to 6e-5 or better
    # (against n = 30), the finite differences to 5e-5 (see _fd_first_frequency_Hz), for
    # the rope and the band alike: tolerance 2e-4 on ratios 2-8 % away from 1
    e = case.prototype.elevator
    lengths = np.array(
        [e.final_length_m, 0.5 * (e.final_length_m + e.initial_length_m), e.initial_length_m]
    )
    ratios = first_frequency_ratios(case, design, 14, "layered", lengths)
    s = Similarity.between(case.prototype, design)
    for l, ratio in zip(lengths, ratios, strict=True):
        model = _fd_first_frequency_Hz(design, l * s.length_ratio) * s.time_ratio
        expected = model / _fd_first_frequency_Hz(case.prototype, l)
        assert ratio == pytest.approx(expected, rel=2e-4)
    # and the objective's value is the largest error of those ratios over its grid
    setting = Setting(14, "layered")
    score = OBJECTIVES["frequency"].score(
        case, design, prepare(case, ["frequency"], setting)["frequency"], setting
    )
    lo, hi = score["frequency_ratio_range"]
    assert lo <= ratios.min() and ratios.max() <= hi
    assert score["value"] == pytest.approx(100 * max(1 - lo, hi - 1), rel=1e-12)


def _swayed(system, building, profile, end_time_s):
    """The trip under the building's harmonic sway at phase 0, ζ of the building, from the
    disturbance on the ends' static offsets (written out here as tests/test_sway_scaling.py
    does)."""
    e = system.elevator
    motion = car_motion(profile, e.initial_length_m)
    a = building.top_amplitude_m
    z = building.machine_room_height_m
    ratio = float(building.shape(z - e.initial_length_m) / building.shape(z))
    bump = quartic_disturbance(system.disturbance.amplitude_m)
    return simulate(
        CableModel(system, MODES, BASIS, damping_ratio=building.damping_ratio),
        motion,
        end_time_s,
        intervals=400,
        ends=sway_ends(building, motion, harmonic_sway(building), 0.0),
        initial_displacement=lambda xi: bump(xi) + shift_functions(xi) @ [a, ratio * a],
    )


@pytest.mark.slow
def test_sway_error_is_the_trips_energy_error(case, design):
    setting = Setting(MODES, BASIS)
    reference = prepare(case, ["sway"], setting)["sway"]
    score = OBJECTIVES["sway"].score(case, design, reference, setting)
    quintic = quintic_for(case.prototype.elevator)
    s = Similarity.between(case.prototype, design)
    prototype = _swayed(case.prototype, case.building, quintic, quintic.end_time_s)
    scaled = scale_profile(quintic, s)
    model = _swayed(
        design, case.building.scaled(s.length_ratio, s.time_ratio), scaled, scaled.end_time_s
    )
    expected = energy_error_percent(s.to_prototype("energy", model.energy_J), prototype.energy_J)
    # the same runs by CVODES at rtol 1e-8: ε (tens of %) to 1e-5 points; 1e-3 allowed
    assert score["sway_error_percent"] == pytest.approx(expected, abs=1e-3)
    assert expected > 1.0  # this design does not carry the sway over


@pytest.mark.slow
def test_fully_scaled_design_carries_the_sway_over(case):
    # Π1-Π9 matched (Eqs. 11-13) with the prototype's kind of tension: the design's trip
    # under the building's counterpart (Building.scaled) is the prototype's scaled, ε = 0
    # up to the integrators' tolerance (rtol 1e-8; tests/test_sway_scaling.py sees 8e-8 %)
    system = dataclasses.replace(
        model_system(case, fully_scaled_model(case)), band_loop=None, drive=None
    )
    setting = Setting(MODES, BASIS)
    reference = prepare(case, ["sway"], setting)["sway"]
    assert OBJECTIVES["sway"].score(case, system, reference, setting)["value"] < 1e-3

"""The fourth-order Magnus method on the reduced model: its matrix exponential, its order,
the energy it keeps and the trip against the parent model and against CVODES."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
import scipy.linalg

from hoistcable.planning.catalog import named_profile
from hoistcable.planning.motion import car_motion
from hoistcable.symbolic import paper_case
from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.magnus import expm
from hoistcable.symbolic.simulation import simulate

from .test_reduced import _standing, _sway

CASE = paper_case()


def test_expm_matches_scipy_over_a_range_of_norms():
    # Padé [13/13] with scaling and squaring is SciPy's algorithm too (Higham 2005); both
    # are accurate to a few units of roundoff times the growth of the squarings: on
    # normal-sized random matrices of 1-norm 1e-3 to 3e2, measured below 1e-13 of the
    # largest entry; 1e-11 allows the squarings' growth at the largest norms
    rng = np.random.default_rng(7)
    for scale in (1e-4, 1e-2, 0.3, 3.0, 30.0):
        M = rng.normal(size=(20, 9, 9)) * scale
        got, want = expm(M), scipy.linalg.expm(M)
        error = np.abs(got - want).max(axis=(1, 2)) / np.abs(want).max(axis=(1, 2))
        assert error.max() < 1e-11, (scale, error.max())


def test_energy_is_constant_while_the_car_stands():
    # l fixed: the coefficients are constant, so each step's exponential is the exact flow
    # of η̈ = −Λη (to roundoff) whatever its length: over 5 s in 0.5 s steps (about 50
    # periods of the 10th mode a step) the energy stays to 1e-12, 1e-9 allows 1000 times
    parent = CableModel(CASE.prototype, 30, "layered")
    r = simulate(
        parent, _standing(120.0), 5.0, method="magnus", reduced_modes=10, intervals=10, check=True
    )
    assert r.stats["step_s"] == pytest.approx(0.5)
    E = r.energy_J
    assert np.max(np.abs(E / E[0] - 1)) < 1e-9


def _smooth_trip(l0: float, travel_m: float, duration_s: float) -> ca.Function:
    """l = l0 − travel (1 − cos(π t / T)) / 2: every derivative continuous."""
    t = ca.SX.sym("t")
    w = np.pi / duration_s
    l = l0 - travel_m * (1 - ca.cos(w * t)) / 2
    return ca.Function(
        "motion", [t], [l, -travel_m * w * ca.sin(w * t) / 2, -travel_m * w**2 * ca.cos(w * t) / 2]
    )


def test_the_method_is_of_fourth_order():
    # a smooth trip (every derivative of l continuous) of 50 m in 38 s, against CVODES on
    # the same reduced model at rtol 1e-12: halving the step divides a fourth-order
    # method's error by 16. Measured from 0.38 s down: ratios 16.4, 93, 19.2, 16.6, 10.6
    # (errors 3.4e-4 to 6.5e-11, the last at CVODES's own). Where a step spans many periods
    # of the kept modes the error also depends on hω modulo 2π (the 93), so the check
    # takes the pair 47.5 and 23.75 ms (errors 1.2e-8 and 6.9e-10): 11 to 23 holds order 4
    # (order 3 would give 8, order 5 32)
    parent = CableModel(CASE.prototype, 24, "layered")
    motion = _smooth_trip(171.0, 50.0, 38.0)
    kw = dict(reduced_modes=8, intervals=100, check=True)
    exact = simulate(parent, motion, 38.0, method="reduced", rtol=1e-12, atol=1e-15, **kw)
    errors = []
    for step in (0.0475, 0.02375):
        r = simulate(parent, motion, 38.0, method="magnus", step_s=step, **kw)
        errors.append(np.max(np.abs(r.q - exact.q)) / np.max(np.abs(exact.q)))
    assert 11 < errors[0] / errors[1] < 23, errors


@pytest.mark.slow
def test_under_building_sway_the_magnus_method_matches_cvodes():
    # both ends swaying near the rope's first frequency, damped (ζ = 1 %): the forcing
    # enters through the augmented state (x, 1), so the step integrates it with the
    # Gauss points' quadrature. The Magnus method at its default step (38 ms) against
    # CVODES (rtol 1e-10) on the same reduced model (8 of layered n = 16): measured 5.6e-7
    # in displacement and 1.4e-6 in energy (8.2e-7 and 1.4e-6 with 12 of 24); 1e-5
    # allows about seven times
    system = CASE.prototype
    e = system.elevator
    profile = named_profile(CASE, "quintic", "prototype")
    motion = car_motion(profile, e.initial_length_m)
    parent = CableModel(system, 16, "layered", damping_ratio=0.01)
    kw = dict(ends=_sway(0.05, 2 * np.pi * 0.3), intervals=1000, check=True, reduced_modes=8)
    cv = simulate(parent, motion, profile.end_time_s, method="reduced", rtol=1e-10, **kw)
    mg = simulate(parent, motion, profile.end_time_s, method="magnus", **kw)
    y = cv.particle_displacement_m
    dy = np.max(np.abs(mg.particle_displacement_m - y)) / np.max(np.abs(y))
    dE = np.max(np.abs(mg.energy_J - cv.energy_J)) / np.max(cv.energy_J)
    assert mg.stats["step_s"] == pytest.approx(0.038)
    assert dy < 1e-5, dy
    assert dE < 1e-5, dE

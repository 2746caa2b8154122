"""The reduced model (the lowest frozen modes of a converged model) against the model it is
reduced from, exact solutions and the energy."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from hoistcable.planning.catalog import named_profile
from hoistcable.planning.motion import car_motion
from hoistcable.symbolic import paper_case
from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.reduced import ReducedModel, reduced_model
from hoistcable.symbolic.simulation import simulate

from .test_cable import string_error

CASE = paper_case()


@pytest.mark.parametrize("target", ["prototype", "model"])
def test_frozen_frequencies_between_the_table_nodes(target):
    # at the table's nodes the frequencies are the parent's by construction; between them
    # the Chebyshev series in log l, cut at 1e-6 of each block's largest coefficient,
    # misses λ by about that much relative to its largest value: 1e-5 allows the cut
    # and the layered basis's own 1e-8 wiggle in l
    system = CASE.target(target)
    e = system.elevator
    parent = CableModel(system, 30, "layered")
    reduced = ReducedModel(parent, 10)
    lengths = np.geomspace(e.final_length_m, e.initial_length_m, 13)[1:-1] * 1.0071
    for length in lengths:
        got = reduced.frozen_frequencies_Hz(length)
        want = parent.frozen_frequencies_Hz(length)[:10]
        assert np.max(np.abs(got / want - 1)) < 1e-5, length


def test_reduced_modes_outside_the_parent_are_refused():
    parent = CableModel(CASE.prototype, 12, "layered")
    with pytest.raises(ParameterError, match="reduced_modes"):
        ReducedModel(parent, 13)


def _standing(length_m: float) -> ca.Function:
    t = ca.SX.sym("t")
    return ca.Function("motion", [t], [length_m + 0 * t, 0 * t, 0 * t])


def test_energy_is_constant_while_the_car_stands():
    # l fixed: η̈ = −Λ η, whose energy ½ρ(|η̇|² + ηᵀΛη) is the lifted state's (Eq. 61);
    # CVODES at rtol 1e-12 keeps it to about that: 1e-9 allows 1000 times
    parent = CableModel(CASE.prototype, 30, "layered")
    r = simulate(
        parent, _standing(120.0), 5.0, method="reduced", reduced_modes=10, rtol=1e-12, check=True
    )
    E = r.energy_J
    assert np.max(np.abs(E / E[0] - 1)) < 1e-9


def test_constant_speed_string_on_the_reduced_sine_basis():
    # the exact string of test_cable.py (mode 1, shrinking by 3) in the lowest 12 of its
    # 48 sine modes. The series of y_n converges like i^-3, so what is left beyond m
    # terms falls like m^-2: measured 1.07e-3 at m = 12 and 2.8e-4 at 24 (a ratio of 3.9
    # for 4); 3e-3 holds at 12 with a margin of almost 3
    assert string_error(-0.3, 1, method="reduced", reduced_modes=12) < 3e-3


def _sway(amplitude_m: float, omega: float) -> ca.Function:
    t = ca.SX.sym("t")
    u = amplitude_m * ca.sin(omega * t)
    rows = [u, amplitude_m * omega * ca.cos(omega * t), -(omega**2) * u]
    return ca.Function("ends", [t], [ca.vertcat(*rows, *(0.8 * r for r in rows))])


@pytest.mark.slow
@pytest.mark.parametrize("sway", [False, True])
def test_the_papers_trip_on_the_reduced_model_matches_its_parent(sway):
    # the prototype's quintic trip (Eq. 62) with damping ζ = 1 %, and with both ends
    # swaying near the rope's first frequency: the reduced model (16 modes) against its
    # parent (layered n = 24, the Gauss method at its default step, which half of it
    # changes by less than 1e-5). What the reduction leaves out is the initial state's
    # part outside the kept modes (the quartic's series falls like i^-3: 6e-4 of the
    # energy beyond 16 modes), so the energy differs by about that fraction and the
    # displacement by the tail's amplitude, a few times more: measured 3.6e-3 and 6e-4
    # fixed, 6e-4 and 3.3e-4 swaying (so the ends' static residual outside the kept modes
    # is negligible here); 1e-2 and 2e-3 allow about three times
    system = CASE.prototype
    e = system.elevator
    profile = named_profile(CASE, "quintic", "prototype")
    motion = car_motion(profile, e.initial_length_m)
    parent = CableModel(system, 24, "layered", damping_ratio=0.01)
    ends = _sway(0.05, 2 * np.pi * 0.3) if sway else None
    kw = dict(ends=ends, intervals=400, check=True)
    full = simulate(parent, motion, profile.end_time_s, method="gauss", **kw)
    red = simulate(parent, motion, profile.end_time_s, method="reduced", reduced_modes=16, **kw)
    y_full, y_red = full.particle_displacement_m, red.particle_displacement_m
    dy = np.max(np.abs(y_red - y_full)) / np.max(np.abs(y_full))
    dE = np.max(np.abs(red.energy_J - full.energy_J)) / np.max(full.energy_J)
    assert dy < 1e-2, dy
    assert dE < 2e-3, dE
    assert reduced_model(parent, 16).m == 16


@pytest.mark.slow
@pytest.mark.parametrize("method", ["reduced", "magnus"])
def test_from_its_own_modes_the_reduced_model_follows_its_parent(method):
    # the paper's trip (damped, ζ = 1 %) from a state in the span of the kept modes (the
    # parent's first three frozen modes at l0), so that nothing is left out at the start:
    # what differs is the coupling to the modes above the 16th during the trip, measured
    # 4.9e-5 in displacement and 1.9e-6 in energy (CVODES), 5.0e-5 and 1.3e-6 (the Magnus
    # method at its default 38 ms step: its own error is far below the reduction's).
    # Without the terms of Φ' (W = ΦᵀΦ' and the rest) the same run misses by 1.3e-3 and
    # 1.3e-4, so 2e-4 and 1e-5 tell them apart
    system = CASE.prototype
    e = system.elevator
    profile = named_profile(CASE, "quintic", "prototype")
    motion = car_motion(profile, e.initial_length_m)
    parent = CableModel(system, 24, "layered", damping_ratio=0.01)
    _, V = parent.frozen_modes(e.initial_length_m)
    root = np.sqrt(e.initial_length_m)
    q0 = 0.05 * root * (V[:, 0] + 0.5 * V[:, 1] + 0.3 * V[:, 2])

    def shape(xi):
        return parent.basis.evaluate(np.asarray(xi), 0) @ q0 / root

    kw = dict(intervals=400, check=True, initial_displacement=shape)
    full = simulate(parent, motion, profile.end_time_s, method="gauss", **kw)
    red = simulate(parent, motion, profile.end_time_s, method=method, reduced_modes=16, **kw)
    assert red.stats["initial_energy_left_out"] < 1e-9
    y_full = full.particle_displacement_m
    dy = np.max(np.abs(red.particle_displacement_m - y_full)) / np.max(np.abs(y_full))
    dE = np.max(np.abs(red.energy_J - full.energy_J)) / np.max(full.energy_J)
    assert dy < 2e-4, dy
    assert dE < 1e-5, dE


def test_a_stiff_basis_defaults_to_its_reduced_model_and_checks_on_the_model_itself():
    # the registry's order says the defaults: a stiff basis is simulated in its reduced form
    # under error control, and a check of a result (the yardstick, the design search) runs
    # the model itself; STIFF_BASES, which the CLI reads before any model exists, names the
    # bases whose models are stiff
    from hoistcable.symbolic.bases import BASES, STIFF_BASES
    from hoistcable.symbolic.integrators import (
        METHODS,
        default_method,
        full_model_method,
    )

    layered = CableModel(CASE.prototype, 24, "layered")
    assert default_method(layered) == "reduced" and METHODS["reduced"].error_control
    assert default_method(layered, full_model=True) == full_model_method("layered") == "gauss"
    assert full_model_method("clamped") == default_method(CableModel(CASE.prototype, 8)) == "adams"
    for name in BASES:
        options = {"bending_stiffness_N_m2": 0.0} if name == "sine" else {}
        model = CableModel(CASE.prototype, 8, name, **options)
        assert model.basis.stiff == (name in STIFF_BASES), name

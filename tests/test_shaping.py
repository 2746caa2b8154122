"""The adiabatic split of the residual energy, the amplification over all initial states and
the shaping account, against independent computations."""

import dataclasses
import math

import casadi as ca
import numpy as np
import pytest

from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.simulation import simulate
from hoistcable.symbolic.transition import (
    adiabatic_ratios,
    amplification_matrix,
    frozen_modes,
    rest_energy_weight,
    transition_matrix,
)


def _smooth_trip(l0: float, l1: float, duration_s: float) -> ca.Function:
    """l(t) from l0 to l1 by the quintic smoothstep 10s³ − 15s⁴ + 6s⁵ (rest at both ends)."""
    t = ca.SX.sym("t")
    s = t / duration_s
    step = 10 * s**3 - 15 * s**4 + 6 * s**5
    l = l0 + (l1 - l0) * step
    return ca.Function("motion", [t], [l, ca.jacobian(l, t), ca.jacobian(ca.jacobian(l, t), t)])


def _first_mode(xi):
    return 0.05 * np.sin(np.pi * xi)


def test_string_of_fixed_tension_keeps_energy_times_length(case):
    """E l ≈ const for a slowly shortening string of fixed tension (CVODES), and the ratio
    of its frozen frequencies is l0/l_end exactly."""
    # a horizontal string (g = 0): the tension is T0a all along
    p = case.prototype
    system = dataclasses.replace(p, elevator=dataclasses.replace(p.elevator, gravity_m_s2=0.0))
    l0, l1, tension = 171.0, 21.0, 7414.0
    model = CableModel(
        system, 6, "sine", tension="constant", tension_N=tension, bending_stiffness_N_m2=0.0
    )
    # ω_k = kπ √(T/ρ)/l is exact in the sine basis: the ratio is l0/l1 to rounding
    np.testing.assert_allclose(adiabatic_ratios(model, l0, l1), l0 / l1, rtol=1e-10)
    c = math.sqrt(tension / system.elevator.linear_density_kg_m)
    deviations, slowness = [], []
    for duration in (60.0, 600.0):
        r = simulate(
            model,
            _smooth_trip(l0, l1, duration),
            duration,
            intervals=50,
            initial_displacement=_first_mode,
            rtol=1e-10,
        )
        deviations.append(abs(r.energy_J[-1] * l1 / (r.energy_J[0] * l0) - 1))
        # l̇/(l ω1) is largest at the short end: the peak speed 1.875 Δl/T over π c
        slowness.append(1.875 * (l0 - l1) / duration / (math.pi * c))
    # O(slowness): within the slowness itself, and ten times slower is at least 3x closer
    # (first order would give 10x; 3x leaves room for the higher-order remainder)
    assert deviations[0] < slowness[0]
    assert deviations[1] < slowness[1]
    assert deviations[1] < deviations[0] / 3


@pytest.mark.slow
def test_weighted_rope_follows_its_frozen_frequencies_not_its_length(case):
    """With the rope's weight (Eq. 53), E(T)/E(0) of a slow trip approaches Σ E_k(0) r_k /
    E(0) with r_k from the frozen frequencies (7.79), not l0/l_end (8.14)."""
    system = case.prototype
    e = system.elevator
    l0, l1 = e.initial_length_m, e.final_length_m
    model = CableModel(system, 8, "clamped")
    start = frozen_modes(model, l0)
    x0 = model.initial_state(l0, 0.0, _first_mode)
    predicted = float(start.energies_J(model, x0) @ adiabatic_ratios(model, l0, l1))
    predicted /= float(start.energies_J(model, x0).sum())
    r = simulate(
        model,
        _smooth_trip(l0, l1, 400.0),
        400.0,
        intervals=50,
        initial_displacement=_first_mode,
        rtol=1e-10,
    )
    simulated = r.energy_J[-1] / r.energy_J[0]
    # slowness at 400 s: 1.875 x 150 m / 400 s / (π x 86 m/s) = 2.6e-3; 3x that as bound
    assert simulated == pytest.approx(predicted, rel=8e-3)
    assert abs(simulated / (l0 / l1) - 1) > 0.03  # E l = const is 4.5 % off here


def test_transit_time_has_its_closed_form(case):
    """τ = (2/g)(√(T_top/ρ) − √(T0/ρ)) for T = T0 + ρ g s: the quadrature against it."""
    from hoistcable.analysis.studies.shaping import transit_time_s

    system = case.prototype
    e = system.elevator
    rho, g, T0 = e.linear_density_kg_m, e.gravity_m_s2, e.nominal_tension_N
    for l in (e.initial_length_m, e.final_length_m):
        exact = 2 / g * (math.sqrt((T0 + rho * g * l) / rho) - math.sqrt(T0 / rho))
        # trapezoid on 2001 points of a smooth integrand: error ~ (l/2000)² f''; 1e-8 is ample
        assert transit_time_s(system, l) == pytest.approx(exact, rel=1e-8)


def test_transition_matrix_against_simulation_and_liouville(case):
    """Φ x0 gives the E(T) that simulate gives (the same Gauss steps, CasADi's reduced solve
    there, a batched LAPACK one here), and det A = Π r_k² (det Φ = 1)."""
    from hoistcable.planning.motion import car_motion
    from hoistcable.planning.quintic import quintic_for
    from hoistcable.symbolic.simulation import quartic_disturbance

    system = case.prototype
    e = system.elevator
    model = CableModel(system, 8, "layered")
    quintic = quintic_for(e)
    motion = car_motion(quintic, e.initial_length_m)
    r = simulate(model, motion, quintic.end_time_s, intervals=400, method="gauss")
    phi = transition_matrix(model, motion, quintic.end_time_s, step_s=r.stats["step_s"])
    x0 = model.initial_state(e.initial_length_m, 0.0, quartic_disturbance(0.068))
    xT = phi @ x0
    E_T = 0.5 * xT @ rest_energy_weight(model, e.final_length_m) @ xT
    # the same steps: equal to the rounding of 1e4 steps of a stiff basis
    assert E_T == pytest.approx(r.energy_J[-1], rel=1e-8)
    A = amplification_matrix(model, phi, e.initial_length_m, e.final_length_m)
    ratios = adiabatic_ratios(model, e.initial_length_m, e.final_length_m)
    # the product of 9767 step matrices loses about 1e-6 of det Φ to rounding at n = 8
    assert np.sum(np.log(np.linalg.eigvalsh(A))) == pytest.approx(
        2 * np.sum(np.log(ratios)), abs=1e-4
    )
    # the paper's disturbance lies between the best and the worst initial state
    values = np.linalg.eigvalsh(A)
    ratio = E_T / (0.5 * x0 @ rest_energy_weight(model, e.initial_length_m) @ x0)
    assert values.min() <= ratio <= values.max()


def _lab(case):
    from hoistcable.planning.optimal import Companion
    from hoistcable.planning.scaled import table6_similarity

    s = table6_similarity(case)
    return Companion(case.model, s.length_ratio, s.time_ratio)


def test_a_companion_that_is_the_system_itself_changes_nothing(case):
    """With the prototype as its own companion (λ = τ = 1) the objective is 2 E(T)/E_w: the
    same optimum as E(T) alone, and the companion's energies are the system's."""
    from hoistcable.planning.optimal import Companion, optimize_profile

    system = case.prototype
    small = {"modes": 4, "intervals": 40}
    alone = optimize_profile(system, **small)
    twice = optimize_profile(system, companion=Companion(system, 1.0, 1.0), **small)
    info = twice.info["companion"]
    # the same NLP model on both sides: equal to rounding
    assert info["residual_energy_nlp_J"] == pytest.approx(twice.residual_energy_nlp_J, rel=1e-12)
    assert info["warm_start_residual_energy_nlp_J"] == pytest.approx(
        twice.quintic_residual_energy_nlp_J, rel=1e-12
    )
    # a scaled objective has the same minimiser; IPOPT's tolerance 1e-8 on a scale of 2
    assert twice.residual_energy_nlp_J == pytest.approx(alone.residual_energy_nlp_J, rel=1e-5)


@pytest.mark.slow
def test_shaping_account_agrees_with_verify_optimal(case, tmp_path):
    from hoistcable.analysis.studies.shaping import shaping_account, shaping_figure, shaping_html
    from hoistcable.planning.optimal import COMFORT, optimize_profile, verify_optimal
    from hoistcable.planning.structured import optimize_structured
    from hoistcable.symbolic import strict_json

    system = case.prototype
    small = {"modes": 4, "intervals": 40}
    optima = {
        "comfortable": optimize_profile(system, comfort=COMFORT, **small),
        "free": optimize_profile(system, **small),
        "structured": optimize_structured(system, max_jerk_m_s3=1.5, **small),
        "joint": optimize_profile(system, comfort=COMFORT, companion=_lab(case), **small),
    }
    data = shaping_account(case, basis="clamped", check_modes=8, optima=optima, **small)
    rows = {r["key"]: r for r in data["profiles"]}
    for key in ("comfortable", "free"):
        check = verify_optimal(optima[key], system, modes=8)
        # CVODES (rtol 1e-8) against the Gauss method at its default step (energy within 2e-4)
        assert rows[key]["residual_energy_J"] == pytest.approx(check["residual_energy_J"], rel=5e-4)
        assert rows[key]["gain_percent"] == pytest.approx(check["gain_percent"], abs=0.05)
    assert rows["quintic"]["residual_energy_J"] == pytest.approx(
        check["quintic_residual_energy_J"], rel=5e-4
    )
    for row in rows.values():
        # one adiabatic prediction for every profile; the geometric mean is Liouville's
        assert row["ratio_adiabatic"] == data["adiabatic"]["ratio"]
        assert row["log_det_amplification"] == pytest.approx(
            data["adiabatic"]["log_det_bound"], abs=1e-3
        )
    strict_json.dumps(data)  # JSON-able
    fragment = shaping_html(data)
    shaping_figure(data).savefig(tmp_path / "shaping.png")
    assert (tmp_path / "shaping.png").stat().st_size > 0
    assert "adiabatic" in fragment and 'src="figures/shaping.png"' in fragment

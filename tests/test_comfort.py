"""Comfort constraints of the optimal profiles: the cruise's peak-to-peak acceleration and
the jerk's total variation hold on the exact polynomial pieces, on every objective."""

import json

import numpy as np
import pytest

from hoistcable.planning.optimal import COMFORT, Comfort, optimize_profile
from hoistcable.symbolic.errors import ParameterError

SMALL = {"modes": 4, "intervals": 40}


def _cruise_peak_to_peak(result) -> float:
    """max − min of the exact acceleration over the NLP's cruise window, densely sampled."""
    lo, hi = result.info["comfort"]["cruise_window_s"]
    t = np.linspace(lo, hi, 20001)
    return float(np.ptp(result.profile.acceleration(t)))


def _jerk_variation(result) -> float:
    """∫|dj| of the exact pieces, the jumps from and to rest included."""
    p = result.profile
    # within a piece the jerk is constant (jerk control) or linear (snap control, monotone):
    # the variation of dense samples, with rest at both ends, is exact
    j = p.jerk(np.linspace(p.start_time_s, p.end_time_s, 200001))
    return float(np.abs(np.diff(np.r_[0.0, j, 0.0])).sum())


@pytest.fixture(scope="module")
def pair(case):
    free = optimize_profile(case.prototype, **SMALL)
    comfortable = optimize_profile(case.prototype, comfort=COMFORT, **SMALL)
    return free, comfortable


def test_the_bounds_hold_between_the_nodes_and_bind(pair):
    free, comfortable = pair
    bound = COMFORT.cruise_peak_to_peak_m_s2
    # a is linear in each interval (jerk control): the nodes bound it; 1e-7 is IPOPT's tol
    # on the scale of the bound
    assert _cruise_peak_to_peak(comfortable) <= bound * (1 + 1e-6)
    variation = comfortable.info["comfort"]["jerk_variation_bound_m_s3"]
    # the quintic's total variation is four pulses 0 → ±j_peak → 0: 8 x 0.84375 m/s³
    assert variation == pytest.approx(COMFORT.jerk_variation * 8 * 0.84375, rel=1e-12)
    assert _jerk_variation(comfortable) <= variation * (1 + 1e-6)
    # without comfort the optimum pumps the car in the cruise, so the constraints are
    # active: measured (0.86 m/s² peak-to-peak over the window at n = 4, N = 40), not a law
    free_window = {**free.info, "comfort": comfortable.info["comfort"]}
    assert _cruise_peak_to_peak(type(free)(**{**free.__dict__, "info": free_window})) > bound
    # the comfortable optimum is still no worse than its warm start, the quintic
    assert comfortable.residual_energy_nlp_J <= comfortable.quintic_residual_energy_nlp_J
    # and no better than the free one: measured (3.624 against 3.488 J), since both are
    # IPOPT's local optima and only the global one would make it a law
    assert comfortable.residual_energy_nlp_J >= free.residual_energy_nlp_J * (1 - 1e-6)


@pytest.mark.slow
@pytest.mark.parametrize("objective", ["integral", "min-time", "robust"])
def test_every_objective_takes_comfort(case, pair, objective):
    # min-time: a bound the warm start (the quintic at its own T) meets
    bound = 1.5 * pair[1].quintic_residual_energy_nlp_J
    extra = {"energy_max_J": bound} if objective == "min-time" else {}
    modes = 3 if objective == "robust" else SMALL["modes"]
    r = optimize_profile(
        case.prototype,
        objective=objective,
        comfort=COMFORT,
        modes=modes,
        intervals=SMALL["intervals"],
        **extra,
    )
    assert r.success
    assert _cruise_peak_to_peak(r) <= COMFORT.cruise_peak_to_peak_m_s2 * (1 + 1e-6)
    assert _jerk_variation(r) <= r.info["comfort"]["jerk_variation_bound_m_s3"] * (1 + 1e-6)


def test_continuous_jerk_comfort_between_the_nodes(case):
    # snap control: a is quadratic in each interval, bounded through samples with the margin
    # s_max Δ²/8; the dense exact samples must stay within the bound
    r = optimize_profile(
        case.prototype, comfort=COMFORT, continuous_jerk=True, duration_s=39.0, **SMALL
    )
    assert r.success
    assert _cruise_peak_to_peak(r) <= COMFORT.cruise_peak_to_peak_m_s2 * (1 + 1e-6)
    assert _jerk_variation(r) <= r.info["comfort"]["jerk_variation_bound_m_s3"] * (1 + 1e-6)


def test_bad_comfort_bounds():
    with pytest.raises(ParameterError, match="cruise_peak_to_peak_m_s2"):
        Comfort(cruise_peak_to_peak_m_s2=0.0)
    with pytest.raises(ParameterError, match="jerk_variation"):
        Comfort(jerk_variation=-1.0)


def test_cli_comfort_on_by_default_and_off_for_research(capsys):
    from hoistcable.analysis.cli.commands import main

    args = ["optimize", "--basis", "clamped", "--modes", "4", "--intervals", "40"]
    args += ["--check-modes", "8", "--json"]
    assert main([*args, "--no-comfort"]) == 0
    assert json.loads(capsys.readouterr().out)["info"]["comfort"] is None
    assert main([*args, "--cruise-peak-to-peak", "0.2"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["info"]["comfort"]["cruise_peak_to_peak_m_s2"] == 0.2
    assert data["check"]["ride_quality"]["cruise_peak_to_peak_m_s2"] >= 0
    assert main([*args, "--cruise-peak-to-peak", "-1"]) == 2
    assert "cruise_peak_to_peak_m_s2" in capsys.readouterr().err

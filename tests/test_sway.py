"""The rope with both ends swaying at frozen length against the taut string's exact
solutions, and the building input (the [building] table, records, random sway)."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from hoistcable.analysis.cli.commands import main
from hoistcable.analysis.sway.study import resonance_map, sway_study
from hoistcable.symbolic import ParameterError, load_case, paper_case
from hoistcable.symbolic.building import (
    Harmonics,
    load_building,
    narrow_band_sway,
    read_record,
)
from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.sway import RopeSway, floor_response

CASE = paper_case()
T, L = 7414.0, 100.0  # uniform tension [N] and frozen length [m] of the string cases
RHO = CASE.prototype.elevator.linear_density_kg_m
C = np.sqrt(T / RHO)
U_TOP, U_CAR = 0.05, 0.03


def _string(modes: int, basis: str = "layered") -> RopeSway:
    """The prototype's rope as a string: g = 0, EI = 0, uniform T."""
    e = dataclasses.replace(CASE.prototype.elevator, gravity_m_s2=0.0)
    system = dataclasses.replace(CASE.prototype, elevator=e)
    model = CableModel(
        system, modes, basis, tension="constant", tension_N=T, bending_stiffness_N_m2=0.0
    )
    return RopeSway(model)


def _response(rope: RopeSway, kl: float, zeta: float, top=U_TOP, car=U_CAR) -> np.ndarray:
    omega = kl * C / L
    Q = rope.remainder(L, [omega], [top], [car], zeta)
    return rope.displacement(L, Q, [top], [car])[0]


def _closed_form(xi: np.ndarray, kl: float) -> np.ndarray:
    """y = [u_top sin(k(l − x)) + u_car sin(kx)] / sin(kl)."""
    return (U_TOP * np.sin(kl * (1 - xi)) + U_CAR * np.sin(kl * xi)) / np.sin(kl)


def _modal_series(xi: np.ndarray, kl: float, zeta: float, terms: int = 4000) -> np.ndarray:
    """The damped string, independently: y = u_top (1 − ξ) + u_car ξ + Σ v_n √2 sin(nπξ),
    the pseudo-static (linear) shape plus the string's modes damped by ζ each,
    v_n = ω² √2 (u_top + (−1)^(n+1) u_car) / (nπ) / (ω_n² − ω² + 2iζ ω_n ω); for ζ = 0 it
    sums to the closed form. Terms fall like n⁻³: 4000 leave < 1e-7."""
    n = np.arange(1, terms + 1)
    omega, omega_n = kl * C / L, n * np.pi * C / L
    v = omega**2 * np.sqrt(2) * (U_TOP + (-1.0) ** (n + 1) * U_CAR) / (n * np.pi)
    v = v / (omega_n**2 - omega**2 + 2j * zeta * omega_n * omega)
    return U_TOP * (1 - xi) + U_CAR * xi + np.sqrt(2) * np.sin(np.outer(xi, n * np.pi)) @ v


def _relative_error(y: np.ndarray, exact: np.ndarray) -> float:
    return float(np.abs(y - exact).max() / np.abs(exact).max())


@pytest.mark.parametrize("kl", [1.3, 4.0, 7.5])
def test_string_with_swaying_ends_matches_the_closed_form(kl):
    # layered n = 22 (the sway default) with EI = 0: measured 4e-5 to 2.5e-4 (the clamped
    # basis must bend the string's end slopes into layers 1e-3 wide); tolerance 5e-4,
    # twice the largest
    rope = _string(22)
    assert _relative_error(_response(rope, kl, 0.0), _closed_form(rope.xi, kl)) < 5e-4


def test_string_response_converges_in_the_number_of_modes():
    # measured at kl = 4: 4.4e-4 (n = 8), 2.2e-4 (22), 1.4e-4 (40); the clamped basis bends
    # the string's end slopes into layers 1e-3 wide, which sets this slow rate. Asserted as
    # measured, a trend of these three n and not a law: each larger n smaller, n = 40 at
    # least 2.5x below n = 8 and below 3e-4
    kl = 4.0
    errors = [
        _relative_error(_response(_string(n), kl, 0.0), _closed_form(_string(n).xi, kl))
        for n in (8, 22, 40)
    ]
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] < errors[0] / 2.5 and errors[2] < 3e-4


def test_modal_series_sums_to_the_closed_form():
    # the independent damped solution at ζ = 0 (4000 terms, n⁻³ tail): 1e-8 of the peak
    xi = np.linspace(0, 1, 201)
    assert _relative_error(_modal_series(xi, 4.0, 0.0), _closed_form(xi, 4.0)) < 1e-6


@pytest.mark.parametrize("zeta", [0.01, 0.05])
@pytest.mark.parametrize("kl", [1.3, np.pi, 4.0, 2 * np.pi, 7.5])
def test_damped_string_matches_the_modal_series(kl, zeta):
    rope = _string(22)
    # the model's string frequencies are high by δ (2.4e-4, the clamped layers); near a
    # resonance the response's phase moves by δ/ζ of the peak: tolerance 2e-3 + 2 δ/ζ
    lam = np.linalg.eigvalsh(rope.stiffness(L))
    exact = np.arange(1, 4) * np.pi * C / L
    delta = float(np.max(np.abs(np.sqrt(lam[:3]) / exact - 1)))
    error = _relative_error(_response(rope, kl, zeta), _modal_series(rope.xi, kl, zeta))
    assert error < 2e-3 + 2 * delta / zeta


def test_resonances_at_kl_n_pi():
    rope = _string(22)
    omega_n = np.sqrt(np.linalg.eigvalsh(rope.stiffness(L))[:3])
    kl = omega_n * L / C
    # natural frequencies of the rope at kl = nπ (measured 2.4e-4 high, the clamped layers)
    np.testing.assert_allclose(kl, np.pi * np.arange(1, 4), rtol=3e-4)

    def peak(omega: float, car: float) -> float:
        Q = rope.remainder(L, [omega], [U_TOP], [car], 0.0)
        return float(np.abs(rope.displacement(L, Q, [U_TOP], [car])).max())

    # 1e-6 off the first resonance the undamped response is about 1e5 the input
    assert peak(omega_n[0] * (1 + 1e-6), U_CAR) > 1e4 * U_TOP
    # a rigid translation (u_car = u_top) cannot excite the antisymmetric second mode
    assert peak(omega_n[1] * (1 + 1e-6), U_TOP) < 10 * U_TOP
    assert peak(omega_n[2] * (1 + 1e-6), U_TOP) > 1e4 * U_TOP
    with pytest.raises(ParameterError, match="unbounded"):  # exactly at it, undamped
        peak(omega_n[0], U_CAR)


def test_no_sway_gives_no_response_exactly():
    rope = RopeSway(CableModel(CASE.prototype, 22, "layered"))
    Q = rope.remainder(120.0, [1.0, 2.0], [0.0, 0.0], [0.0, 0.0], 0.01)
    y = rope.displacement(120.0, Q, [0.0, 0.0], [0.0, 0.0])
    assert np.all(Q == 0) and np.all(y == 0)


def test_steady_state_solves_with_the_frequencies_of_the_cable_model():
    # the stiffness of the solve is assembled here anew: its eigenvalues must be the
    # model's frozen frequencies to rounding
    model = CableModel(CASE.prototype, 22, "layered")
    rope = RopeSway(model)
    for length in (21.0, 80.0, 171.0):
        own = np.sqrt(np.linalg.eigvalsh(rope.stiffness(length))) / (2 * np.pi)
        np.testing.assert_allclose(own, model.frozen_frequencies_Hz(length), rtol=1e-12)


def test_building_tuned_to_a_floor_resonates_there():
    # a building whose period is the rope's first period at floor 20: floor 20 is in the
    # resonance band, and the steady amplitude over the floors peaks there
    building = load_building()
    model = CableModel(CASE.prototype, 22, "layered")
    f20 = model.frozen_frequencies_Hz(building.rope_length_m(20))[0]
    tuned = building.with_options(period_s=1 / f20)
    fmap = resonance_map(model, tuned, f20, 0.01)
    assert 20 in fmap.resonant_floors and 40 not in fmap.resonant_floors
    rope = RopeSway(model)
    sway = Harmonics([f20], [tuned.top_amplitude_m])
    amplitudes = {f: floor_response(rope, tuned, f, sway).steady_amplitude_m for f in range(17, 24)}
    assert max(amplitudes, key=amplitudes.get) == 20


def test_quasi_static_sway_takes_the_static_shape_under_gravity():
    # far below the rope's first frequency the rope takes its static shape, (T y_x)_x = 0
    # with T = T0 + ρ g (l − x) (Eq. 53): y = u_top [1 − ln(T(0)/T(x)) / ln(T(0)/T(l))]
    # with the car at rest at ground level; EI's clamped layers (√(EI/T) = 1.4 cm of 171 m)
    # and ω² = (2π 1e-4 Hz)² leave < 2e-4 of u_top
    rope = RopeSway(CableModel(CASE.prototype, 22, "layered"))
    e, length = CASE.prototype.elevator, 171.0
    Q = rope.remainder(length, [2 * np.pi * 1e-4], [0.05], [0.0], 0.01)
    y = rope.displacement(length, Q, [0.05], [0.0])[0]
    tension = e.nominal_tension_N + RHO * e.gravity_m_s2 * length * (1 - rope.xi)
    exact = 0.05 * (1 - np.log(tension[0] / tension) / np.log(tension[0] / tension[-1]))
    assert np.abs(y - exact).max() < 2e-4 * 0.05
    # the building's sway at floor 1 of the linear building leaves the rope at the sheave
    r = floor_response(rope, load_building(), 1, Harmonics([1e-4], [0.05]))
    assert r.car_ratio == 0.0 and abs(r.amplification - 1) < 1e-6


def test_building_table_defaults_and_errors(tmp_path):
    building = load_building()
    assert building.period_s == pytest.approx(0.025 * 171.0)  # the 0.025 H rule
    assert building.rope_length_m(1) == 171.0 and building.rope_length_m(51) == 21.0
    path = tmp_path / "case.toml"
    path.write_text('base = "paper"\n[building]\nperiod_s = 5.5\nmode_shape = "cantilever"\n')
    own = load_building(path)
    assert own.period_s == 5.5 and own.height_m == 171.0 and own.mode_shape == "cantilever"
    assert load_case(path).prototype == CASE.prototype  # the case file takes the table
    path.write_text('base = "paper"\n[building]\nhighest_served_floor = 58\n')
    with pytest.raises(ParameterError, match=r"building\.highest_served_floor"):
        load_building(path)
    path.write_text('base = "paper"\n[building]\nperiod = 5.5\n')
    with pytest.raises(ParameterError, match="did you mean 'period_s'"):
        load_building(path)


def test_cli_json_and_one_line_errors(tmp_path, capsys):
    assert main(["sway", "--json", "--building-period", "3.8"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["building_frequency_Hz"] == pytest.approx(1 / 3.8)
    assert len(out["floors"]) == 51
    first = out["floors"][0]
    assert {"floor", "rope_length_m", "steady_amplitude_m", "amplification"} <= set(first)
    assert len(first["natural_frequencies_Hz"]) >= 3
    assert isinstance(out["resonant_floors"], list)
    path = tmp_path / "case.toml"
    path.write_text('base = "paper"\n[building]\nmode_shape = "tower"\n')
    assert main(["sway", "--config", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("hoistcable: error: building.mode_shape = 'tower'") and "\n" not in err


def test_model_target_carries_the_building_over_by_the_scaling_laws(capsys):
    assert main(["sway", "--json", "--target", "model"]) == 0
    out = json.loads(capsys.readouterr().out)
    p, m = CASE.prototype.elevator, CASE.model.elevator
    length = m.initial_length_m / p.initial_length_m
    time = length * np.sqrt(
        p.nominal_tension_N * m.linear_density_kg_m / (m.nominal_tension_N * p.linear_density_kg_m)
    )  # Eq. (7)
    assert out["building_period_s"] == pytest.approx(0.025 * 171.0 * time, rel=1e-12)
    assert out["top_amplitude_m"] == pytest.approx(0.05 * length, rel=1e-12)
    assert out["floors"][0]["rope_length_m"] == pytest.approx(m.initial_length_m)
    assert out["lab_counterpart"]["period_s"] == pytest.approx(out["building_period_s"])


def _write(path, header: str, t: np.ndarray, u: np.ndarray) -> None:
    rows = (f"{float(a)!r},{float(b)!r}" for a, b in zip(t, u, strict=True))
    path.write_text(header + "\n" + "\n".join(rows))


def test_record_of_displacement_and_acceleration(tmp_path):
    f, a = 0.25, 0.04  # 150 whole cycles in 600 s
    t = np.arange(0, 600, 0.05)
    _write(tmp_path / "d.csv", "time_s,displacement_mm", t, 1e3 * a * np.cos(2 * np.pi * f * t))
    record = read_record(tmp_path / "d.csv")
    # a sampled sine of whole cycles is one FFT bin: exact to rounding
    assert record.dominant_frequency_Hz == pytest.approx(f, rel=1e-12)
    assert np.abs(record.amplitude_m).max() == pytest.approx(a, rel=1e-9)
    accel = -((2 * np.pi * f) ** 2) * a * np.cos(2 * np.pi * f * t)
    _write(tmp_path / "a.csv", "time_s,acceleration_m_s2", t, accel)
    record = read_record(tmp_path / "a.csv")
    assert record.dominant_frequency_Hz == pytest.approx(f, rel=1e-12)
    # the end tapers spread 10 % of the record over neighbouring bins: within 2 %
    assert np.abs(record.amplitude_m).max() == pytest.approx(a, rel=0.02)


def test_bad_records_are_one_line_errors(tmp_path):
    t = np.arange(0, 10, 0.1)
    path = tmp_path / "r.csv"
    _write(path, "time,displacement_m", t, np.sin(t))
    with pytest.raises(ParameterError, match="header"):
        read_record(path)
    back = t.copy()
    back[30] = back[29]
    _write(path, "time_s,displacement_m", back, np.sin(t))
    with pytest.raises(ParameterError, match="increase strictly"):
        read_record(path)
    u = np.sin(t)
    u[5] = np.nan
    _write(path, "time_s,displacement_m", t, u)
    with pytest.raises(ParameterError, match="not finite"):
        read_record(path)


def test_narrow_band_sway_is_seeded_and_has_the_top_rms():
    building = load_building()
    one, two = narrow_band_sway(building, seed=7), narrow_band_sway(building, seed=7)
    np.testing.assert_array_equal(one.amplitude_m, two.amplitude_m)
    # RMS a_top/√2 by construction (Parseval over one repetition, to rounding)
    samples = one.samples(one.amplitude_m[:, None])[:, 0]
    assert np.sqrt(np.mean(samples**2)) == pytest.approx(building.top_amplitude_m / np.sqrt(2))
    # the spectrum peaks at the building's frequency (within one harmonic spacing)
    spacing = one.frequency_Hz[1] - one.frequency_Hz[0]
    assert abs(one.dominant_frequency_Hz - building.frequency_Hz) <= spacing


def test_study_under_random_sway_reports_every_floor():
    building = load_building()
    study = sway_study(CASE, sway=narrow_band_sway(building, seed=1))
    assert [r.floor for r in study.floors] == list(range(1, 52))
    assert all(np.isfinite(r.steady_amplitude_m) and r.amplification >= 1 for r in study.floors)


def test_cli_record_plot_and_refusals(tmp_path, capsys):
    t = np.arange(0, 400, 0.1)
    _write(tmp_path / "r.csv", "time_s,displacement_m", t, 0.05 * np.sin(2 * np.pi * 0.25 * t))
    plot = tmp_path / "sway.png"
    args = ["sway", "--record", str(tmp_path / "r.csv"), "--plot", str(plot), "--json"]
    assert main(args) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["building_frequency_Hz"] == pytest.approx(0.25, rel=1e-9)  # the record's
    assert plot.stat().st_size > 0
    assert main(args) == 2  # an existing plot needs --force
    assert "exists already" in capsys.readouterr().err
    assert main(["sway", "--frequencies", "30"]) == 2
    assert "--frequencies = 30" in capsys.readouterr().err


def test_mode_shapes_meet_their_boundary_conditions():
    from hoistcable.symbolic.building import MODE_SHAPES

    h = 1e-3
    for name, phi in MODE_SHAPES.items():
        assert phi(np.array(0.0)) == pytest.approx(0.0, abs=1e-14), name
        assert phi(np.array(1.0)) == pytest.approx(1.0, rel=1e-14), name
    # the cantilever's first mode: φ'(0) = 0 (clamped at the ground), φ''(1) = φ'''(1) = 0
    # (free top); measured 8e-7, 1e-6, 5e-6 by central differences of step 1e-3, against
    # φ'' ≈ 3.5 at the base
    phi = MODE_SHAPES["cantilever"]
    slope0 = (phi(np.array(h)) - phi(np.array(-h))) / (2 * h)
    s = 1 + h * np.arange(-2, 3)
    v = phi(s)
    second = (v[3] - 2 * v[2] + v[1]) / h**2
    third = (v[4] - 2 * v[3] + 2 * v[1] - v[0]) / (2 * h**3)
    assert abs(slope0) < 1e-5 and abs(second) < 1e-4 and abs(third) < 1e-3
    # the car's share in the linear building: φ(z_car)/φ(z_top) = (f − 1) × 3 m / 171 m
    assert load_building().car_ratio(20) == pytest.approx(19 * 3 / 171, rel=1e-14)

"""The rope-sway monitor: its estimate against the full cable model under the same building
motion, what its sensors can observe, its decisions, and the command on files and on
standard input."""

from __future__ import annotations

import dataclasses
import io
import json
import shutil
import subprocess
import sys
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from hoistcable.analysis.monitor.decisions import DecisionRule
from hoistcable.analysis.monitor.run import Monitor
from hoistcable.analysis.monitor.streams import merged, open_stream
from hoistcable.symbolic.cable import CableModel, shift_functions
from hoistcable.symbolic.config import paper_case
from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.estimator import Sensor
from hoistcable.symbolic.operation import Operation
from hoistcable.symbolic.simulation import simulate

FLOOR = 11  # the paper's building: 141 m of rope, f1 = 0.318 Hz
SPAN_S, SAMPLES = 120.0, 2400


def _stream(kind: str, name: str, header: str, rows) -> object:
    text = header + "\n" + "".join(",".join(f"{v:.12g}" for v in r) + "\n" for r in rows)
    return open_stream("-", kind, "--" + kind, name, stdin=io.StringIO(text))


@pytest.fixture(scope="module")
def resonant():
    """The paper's case with the building's period on the rope's first mode at FLOOR, and
    the building's free vibration released from 5 cm at rest (the motion the filter's
    building model assumes, so that what is compared is the rope's model)."""
    case = paper_case()
    b = case.building
    parent = CableModel(case.prototype, 22, "layered", damping_ratio=b.damping_ratio)
    length = float(b.rope_length_m(FLOOR))
    f1 = parent.frozen_frequencies_Hz(length)[0]
    op = Operation(displacement_noise_m=1e-4)
    case = dataclasses.replace(case, building=b.with_options(period_s=1 / f1), operation=op)
    w, zeta = 2 * np.pi * f1, op.building_damping_ratio
    t = ca.SX.sym("t")
    wd = w * np.sqrt(1 - zeta**2)
    top = 0.05 * ca.exp(-zeta * w * t) * (ca.cos(wd * t) + zeta * w / wd * ca.sin(wd * t))
    return case, length, t, top


def test_estimate_follows_the_full_model_under_building_motion(resonant):
    """Building displacement measured at the machine room (noise 0.1 mm on 5 cm), the car
    parked at a resonant floor: the monitor's largest rope displacement relative to the
    shaft against the full converged model (layered n = 22, Gauss, damped, both ends moving)
    within 0.5 % of the peak over 120 s. Measured 0.04 % (the six kept modes against 22
    and the filter's estimate of the building from noisy samples); the bound leaves room
    for the rounding of another machine, and would fail by 20x on a start with the rope's
    velocity 0 where the monitor assumes it moves with the ends (8 % at first)."""
    case, length, t, top = resonant
    b = case.building
    ratio = float(b.shape(b.machine_room_height_m - length) / b.shape(b.machine_room_height_m))
    rows = []
    for u in (top, ratio * top):
        u_dot = ca.jacobian(u, t)
        rows += [u, u_dot, ca.jacobian(u_dot, t)]
    ends = ca.Function("ends", [t], [ca.vertcat(*rows)])
    motion = ca.Function("parked", [t], [length + 0 * t, 0 * t, 0 * t])
    model = CableModel(case.prototype, 22, "layered", damping_ratio=b.damping_ratio)
    full = simulate(
        model,
        motion,
        SPAN_S,
        intervals=SAMPLES,
        ends=ends,
        # the rope at rest on the ends' shift (no sway of its own), as the monitor starts
        initial_displacement=lambda xi: 0.05 * shift_functions(xi) @ np.array([1.0, ratio]),
        method="gauss",
        check=True,
    )
    xi = np.linspace(0, 1, 81)
    u_top = np.asarray(ca.Function("u", [t], [top]).map(SAMPLES + 1)(full.time_s[None, :]))[0]
    wall = b.shape(b.machine_room_height_m - xi * length) / b.shape(b.machine_room_height_m)
    truth = np.abs(full.field(xi) - np.outer(u_top, wall)).max(axis=1)

    monitor = Monitor(case, [Sensor("displacement", b.machine_room_height_m, 1e-4)])
    streams = [
        _stream(
            "building", "building", "time_s,displacement_m", zip(full.time_s, u_top, strict=True)
        ),
        _stream("car", "car", "time_s,floor", [(0.0, FLOOR)]),
    ]
    estimate = np.array([r.rope_max_displacement_m for r in monitor.run(merged(streams), streams)])
    assert truth.max() > 0.3  # the resonance builds up from 5 cm
    assert np.abs(estimate - truth).max() / truth.max() < 0.005
    assert monitor.decisions[-1].decision == "park"


def test_building_sensors_alone_observe_no_rope_mode(resonant):
    """The joint model is block triangular: the PBH test finds no rope mode observable from
    a building accelerometer, and each forgets at its modal damping rate 1/(ζ ω_j), ω_j the
    parent's frozen frequencies (to 1e-6: the tables' own accuracy, Λ cut at 1e-10)."""
    case, length, _, _ = resonant
    b = case.building
    monitor = Monitor(case, [Sensor("acceleration", b.machine_room_height_m, 0.005)])
    seen = monitor.estimator.observability(length)
    assert seen.observable_modes == [] and seen.building_observable
    parent = monitor.reduced.parent
    omega = 2 * np.pi * parent.frozen_frequencies_Hz(length)[: monitor.reduced.m]
    expected = 1 / (b.damping_ratio * omega)
    got = np.array([seen.forgetting_time_s[j] for j in seen.unobservable_modes])
    np.testing.assert_allclose(got, expected, rtol=1e-6)


def test_unobserved_rope_error_decays_at_the_damping_rate(resonant):
    """Without process noise the covariance of an unobservable mode is the free damped
    oscillator's: its energy-weighted variance λ P_ηη + P_η̇η̇ falls like e^(−2ζωt); the
    rate measured over 60 s within 1 % (RK4 at 20 ms: ω h = 0.04, its damping error
    (ωh)^6/72 per step is negligible; the 1 % covers the variance's twice-per-period
    ripple of relative size ζ)."""
    case, length, _, _ = resonant
    b = case.building
    op = Operation(rope_process_rms_m=0.0, building_sway_rms_m=1e-9)
    case = dataclasses.replace(case, operation=op)
    monitor = Monitor(case, [Sensor("acceleration", b.machine_room_height_m, 0.005)])
    m = monitor.reduced.m
    lam = monitor.reduced.tables(np.array([length]))["lam"][0, 0]
    x, P = monitor.estimator.initial()
    energy = []
    times = np.arange(0, 60.0 + 1e-9, 0.02)
    for _ in times:
        energy.append(lam * P[0, 0] + P[m, m])
        x, P, _ = monitor.estimator.step(x, P, [0.0], [1.0], [length, 0, 0], 0.02)
        P = np.asarray(P)
    rate = -np.polyfit(times, np.log(energy), 1)[0]
    assert rate == pytest.approx(2 * b.damping_ratio * np.sqrt(lam), rel=0.01)


def test_a_rope_sensor_makes_the_rope_observable(resonant):
    """The rope swinging freely from the paper's quartic start (10 cm), the building still:
    the building accelerometer alone cannot see it (the estimate stays near zero, its error
    decays only at ζω), a rope sensor 40 m below the sheave brings the estimate to the full
    model's within 5 % of the initial sway after 20 s."""
    case, length, t, _ = resonant
    b = case.building
    model = CableModel(case.prototype, 22, "layered", damping_ratio=b.damping_ratio)
    motion = ca.Function("parked", [t], [length + 0 * t, 0 * t, 0 * t])
    full = simulate(
        model,
        motion,
        30.0,
        intervals=600,
        initial_displacement=lambda xi: 16 * 0.1 * xi**2 * (1 - xi) ** 2,
        method="gauss",
        check=True,
    )
    xi = np.linspace(0, 1, 81)
    truth = np.abs(full.field(xi)).max(axis=1)
    height = b.machine_room_height_m - 40.0
    at_sensor = full.field(np.array([40.0 / length]))[:, 0]
    quiet = np.zeros_like(full.time_s)

    def run(with_rope: bool) -> np.ndarray:
        sensors = [Sensor("acceleration", b.machine_room_height_m, 0.005)]
        streams = [
            _stream(
                "building", "b", "time_s,acceleration_m_s2", zip(full.time_s, quiet, strict=True)
            ),
            _stream("car", "car", "time_s,floor", [(0.0, FLOOR)]),
        ]
        if with_rope:
            sensors.append(Sensor("rope", height, 0.005))
            streams.append(
                _stream(
                    "rope",
                    "rope",
                    "time_s,displacement_m",
                    zip(full.time_s, at_sensor, strict=True),
                )
            )
        monitor = Monitor(case, sensors)
        rows = [r for r in monitor.run(merged(streams), streams) if r is not None]
        times = np.array([r.time_s for r in rows])
        values = np.array([r.rope_max_displacement_m for r in rows])
        return np.interp(full.time_s, times, values)

    late = full.time_s >= 20.0
    blind, seeing = run(False), run(True)
    assert np.abs(blind - truth)[late].max() > 0.5 * truth[late].max()
    assert np.abs(seeing - truth)[late].max() < 0.05 * 0.1


# -- decisions --------------------------------------------------------------------------
def test_decisions_rise_at_once_and_fall_after_the_hysteresis():
    op = Operation(clearance_m=0.2, hysteresis_s=10.0)  # reduced at 0.1 m, park at 0.16 m
    rule = DecisionRule(op)
    assert rule.decide(0.0, 0.05, 0.05).decision == "normal"
    assert rule.decide(1.0, 0.05, 0.12).decision == "reduced-speed"  # predicted
    assert rule.decide(2.0, 0.17, 0.17).decision == "park"
    held = rule.decide(3.0, 0.01, 0.01)
    assert held.decision == "park" and held.reason.startswith("holding park")
    assert rule.decide(12.9, 0.01, 0.01).decision == "park"
    assert rule.decide(13.0, 0.01, 0.01).decision == "normal"


def test_a_void_estimate_is_cautious_and_keeps_a_park():
    rule = DecisionRule(Operation())
    void = rule.decide(0.0, 0.0, 0.0, "building sensor 1 silent for 2 s")
    assert void.decision == "reduced-speed" and "estimate void" in void.reason
    rule.decide(1.0, 1.0, 1.0)
    assert rule.decide(2.0, 0.0, 0.0, "stream out of order").decision == "park"


def test_operation_table_is_checked():
    with pytest.raises(ParameterError, match="reduced_speed_fraction"):
        Operation(reduced_speed_fraction=0.9, park_fraction=0.8)
    with pytest.raises(ParameterError, match="park_fraction"):
        Operation(park_fraction=1.5)


# -- the command ------------------------------------------------------------------------
def _cli(*args: str, stdin: str | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "hoistcable", "monitor", *args],
        input=stdin,
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_monitor_reads_standard_input_line_by_line(tmp_path):
    """Rows come out as the building's samples arrive on standard input (one per sample);
    a sample that goes back in time voids the estimate with that reason, the decision is
    cautious, and the run goes on."""
    car = tmp_path / "car.csv"
    car.write_text("time_s,floor\n0,20\n")
    times = [0.0, 0.05, 0.1, 0.07, 0.15, 0.2]
    text = "time_s,acceleration_m_s2\n" + "".join(f"{t},0.001\n" for t in times)
    out = _cli("--building", "-", "--car", str(car), stdin=text)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.strip().splitlines()
    assert lines[0].startswith("time_s,rope_max_displacement_m,rope_max_at_m,predicted_peak_m")
    assert len(lines) == 1 + len(times)
    assert "went back in time" in lines[4] and ",reduced-speed," in lines[4]
    assert "advisory" in out.stderr and "not observable" in out.stderr
    load = tmp_path / "load.csv"
    load.write_text("time_s,load_kg\n0,200\n")
    summary = _cli("--building", "-", "--car", str(car), "--load", str(load), "--json", stdin=text)
    assert summary.returncode == 0, summary.stderr
    assert json.loads(summary.stdout)["model"]["load_kg"] == 200.0
    summary = _cli("--building", "-", "--car", str(car), "--json", stdin=text)
    data = json.loads(summary.stdout)
    assert data["observability"]["observable_modes"] == []
    assert any("went back in time" in v["reason"] for v in data["voids"])


def test_monitor_bad_input_is_one_line(tmp_path):
    car = tmp_path / "car.csv"
    car.write_text("time_s,position\n0,1\n")
    building = tmp_path / "b.csv"
    building.write_text("time_s,acceleration_m_s2\n0,0\n")
    out = _cli("--building", str(building), "--car", str(car))
    assert out.returncode == 2
    assert out.stderr.strip().count("\n") == 0 and "--car" in out.stderr
    existing = tmp_path / "rows.csv"
    existing.write_text("keep")
    car.write_text("time_s,floor\n0,1\n")
    out = _cli("--building", str(building), "--car", str(car), "-o", str(existing))
    assert out.returncode == 2 and existing.read_text() == "keep"


DRIVER = Path(__file__).parents[1] / "examples" / "monitor_driver.c"


@pytest.mark.skipif(shutil.which("gcc") is None, reason="gcc is not installed")
def test_exported_step_in_c_matches_the_python_monitor(tmp_path):
    """`monitor --export`: the generated C step (the tables as data, static work arrays),
    compiled with gcc -O0 and run by the example's driver over 300 samples (the car
    travelling through a rope sensor's reach, samples missing), against the step the Python
    monitor runs on the same inputs: the same floating-point operations in another order,
    so the state and covariance agree to 1e-9 of their largest entry."""
    building = tmp_path / "b.csv"
    building.write_text("time_s,acceleration_m_s2\n")
    rope = tmp_path / "r.csv"
    rope.write_text("time_s,displacement_m\n")
    car = tmp_path / "car.csv"
    car.write_text("time_s,floor\n")
    folder = tmp_path / "c"
    out = _cli(
        "--building", str(building), "--car", str(car), "--rope-sensor", str(rope),
        "--rope-sensor-height", "60", "--export", str(folder),
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    program = tmp_path / "driver"
    subprocess.run(
        ["gcc", "-O0", str(DRIVER), str(folder / "hoistcable_monitor.c"), "-I", str(folder),
         "-o", str(program), "-lm"],
        check=True,
    )  # fmt: skip
    case = paper_case()
    b = case.building
    monitor = Monitor(case, [Sensor("acceleration", 171.0, 0.005), Sensor("rope", 60.0, 0.005)])
    x, P = monitor.estimator.initial()
    rng = np.random.default_rng(7)
    steps, dt = 300, 0.05
    stream = [float(steps), float(x.size), 2.0, *x, *P.ravel(order="F")]
    python = []
    for s in range(steps):
        t = s * dt
        car = [
            100.0 + 2.5 * t + 0.1 * t**2,
            2.5 + 0.2 * t,
            0.2,
        ]  # the rope reaches 60 m at l = 111 m
        z = [0.02 * np.sin(1.4 * t) + 1e-3 * rng.standard_normal(), 0.01 * np.cos(2 * t)]
        available = [1.0, float(s % 3 != 0)]
        stream += [*z, *available, *car, dt]
        x, P, _ = monitor.step(x, P, z, available, car, dt)
        x, P = np.asarray(x).ravel(), np.asarray(P)
        python.append(np.concatenate([x, P.ravel(order="F")]))
    run = subprocess.run(
        [str(program)], input=np.array(stream).tobytes(), capture_output=True, check=True
    )
    c = np.frombuffer(run.stdout, dtype=float).reshape(steps, -1)
    python = np.array(python)
    scale = np.abs(python).max(axis=1, keepdims=True)
    assert np.abs(c - python).max(axis=None) / scale.min() < 1e-9
    assert b.machine_room_height_m - 60.0 > 100.0  # the sensor out of reach at the start


def test_a_trip_towards_a_resonant_floor_is_predicted():
    """The 330 m tower (examples/tower_330m.toml) swaying by 5 cm at its period, the car
    parked at floor 40 (174 m of rope, off resonance) and then travelling down at 2 m/s:
    with its destination, floor 1 (330 m, within the building's band), the monitor predicts
    the sway the rope will build there; without, only the sway where the car is. Measured:
    0.28 m against 0.027 m; the bound, 5x, asks that the trip is predicted at all."""
    from hoistcable.symbolic.config import load_case

    case = load_case(Path(__file__).parents[1] / "examples" / "tower_330m.toml")
    b = case.building
    w = 2 * np.pi / b.period_s
    t = np.arange(0, 64, 0.05)

    def run(destination: bool) -> list:
        car = [(0.0, 156.0, 0.0, 0.0, 40.0)] + [
            (s, 156.0 - 2.0 * (s - 60.0), -2.0, 0.0, 1.0) for s in np.arange(60.0, 64.0, 0.5)
        ]
        header = "time_s,height_m,velocity_m_s,acceleration_m_s2"
        streams = [
            _stream(
                "building",
                "b",
                "time_s,acceleration_m_s2",
                zip(t, -(w**2) * 0.05 * np.sin(w * t), strict=True),
            ),
            _stream(
                "car",
                "car",
                header + (",destination_floor" if destination else ""),
                [row if destination else row[:4] for row in car],
            ),
        ]
        monitor = Monitor(case, [Sensor("acceleration", b.machine_room_height_m, 0.005)])
        return list(monitor.run(merged(streams), streams))

    standing, travelling = run(False)[-1], run(True)[-1]
    assert travelling.predicted_peak_m > 5 * standing.predicted_peak_m
    assert standing.decision == "normal" and travelling.decision == "park"


def test_the_load_sets_the_ropes_tension():
    """A load L in the paper's car (m_e = 756 kg): T0 grows by (m_e + L)/m_e, so at the
    shortest rope (21 m, where the rope's own weight is ρgl/T0 = 3 % of the tension) the
    first frequency grows like the taut string's √(T), within 2 % (measured 0.34 % below);
    the load stream switches the filter's model."""
    case = paper_case()
    monitor = Monitor(case, [Sensor("acceleration", 171.0, 0.005)])
    empty = monitor.reduced.frozen_frequencies_Hz(21.0)[0]
    mass = case.prototype.elevator.car_mass_kg
    monitor.set_load(600.0)
    loaded = monitor.reduced.frozen_frequencies_Hz(21.0)[0]
    assert loaded / empty == pytest.approx(np.sqrt((mass + 600.0) / mass), rel=0.02)
    streams = [
        _stream("building", "b", "time_s,acceleration_m_s2", [(0.0, 0.0), (0.1, 0.0)]),
        _stream("car", "car", "time_s,floor", [(0.0, 30.0)]),
        _stream("load", "load", "time_s,load_kg", [(0.05, 300.0)]),
    ]
    monitor = Monitor(case, [Sensor("acceleration", 171.0, 0.005)])
    list(monitor.run(merged(streams), streams))
    assert monitor.load_kg == 300.0


def test_a_rope_sensor_out_of_reach_voids_the_estimate():
    """A rope sensor alone, 100 m up (the rope reaches it for l >= 71 m), the car at floor
    40 (54 m of rope): nothing can be measured, so the estimate is void and the decision
    cautious; with the car at floor 1 (171 m) the sensor sees the rope."""
    case = paper_case()

    def last(floor: int):
        streams = [
            _stream("car", "car", "time_s,floor", [(0.0, floor)]),
            _stream("rope", "r", "time_s,displacement_m", [(0.0, 0.0), (0.1, 0.0)]),
        ]
        monitor = Monitor(case, [Sensor("rope", 100.0, 0.005)])
        return list(monitor.run(merged(streams), streams))[-1]

    blind, seeing = last(40), last(1)
    assert blind.decision == "reduced-speed" and "out of the rope's reach" in blind.reason
    assert seeing.decision == "normal"


def test_a_rope_sensor_must_be_where_the_rope_runs():
    """At or above the machine room (171 m) the rope is not there; below the car's lowest
    position (150 m under the sheave, floor 1) the rope never reaches the sensor."""
    case = paper_case()
    for height in (171.0, 0.0):
        with pytest.raises(ParameterError, match="--rope-sensor-height"):
            Monitor(case, [Sensor("rope", height, 0.005)])

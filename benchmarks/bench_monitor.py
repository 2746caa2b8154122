"""The rope-sway monitor's cost a sample, against a Kalman filter discretised by a matrix
exponential per sample (the textbook way), in the same run.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_monitor.py [--seconds 400]

The 330 m tower of ``examples/tower_330m.toml``, the car parked at floor 1 (330 m of rope,
in the building's band), one accelerometer at the machine room sampled at 20 Hz: 60 s of
shaking at the building's period, then its free decay.

- ``monitor``: :class:`analysis.monitor.run.Monitor` over the whole record (every row: the
  estimate, the largest displacement along the rope, the decision; the horizon's
  prediction once a second).
- ``expm``: the same model and noise, each sample's transition exp(F dt) and its process
  noise by Van Loan's block exponential (``scipy.linalg.expm`` of a 2N x 2N matrix), the
  update in numpy; the estimate only, no outputs. Its rope estimate is compared with the
  monitor's (the two discretisations of one filter).
- ``C step``: ``monitor --export``'s ``hoistcable_monitor_step`` built with gcc -O2, run by
  ``examples/monitor_driver.c``; the time a step is the difference of a run of 20,000 and
  of 200,000 steps over the 180,000 between them.
"""

from __future__ import annotations

import argparse
import io
import platform
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np
import scipy.linalg

from hoistcable.analysis.monitor.run import Monitor
from hoistcable.analysis.monitor.streams import merged, open_stream
from hoistcable.symbolic.config import load_case
from hoistcable.symbolic.estimator import Sensor
from hoistcable.symbolic.export import write_monitor_export

ROOT = Path(__file__).resolve().parents[1]


def record(period_s: float, seconds: float, rate_Hz: float = 20.0) -> tuple[np.ndarray, np.ndarray]:
    """The building's acceleration at the machine room: 0.1 m at its period for 60 s (a
    10 s ramp), then the free decay at 2 % damping."""
    t = np.arange(0.0, seconds, 1 / rate_Hz)
    w, zeta = 2 * np.pi / period_s, 0.02
    fine = np.arange(0.0, seconds, 1e-3)
    b = 0.1 * np.sin(w * fine) * np.minimum(fine / 10, 1)
    late = fine >= 60
    s = fine[late] - 60
    b0, v0 = 0.1 * np.sin(w * 60), 0.1 * w * np.cos(w * 60)
    wd = w * np.sqrt(1 - zeta**2)
    b[late] = np.exp(-zeta * w * s) * (
        b0 * np.cos(wd * s) + (v0 + zeta * w * b0) / wd * np.sin(wd * s)
    )
    return t, np.interp(t, fine, np.gradient(np.gradient(b, fine), fine))


def expm_filter(
    monitor: Monitor, t: np.ndarray, a: np.ndarray, length_m: float
) -> tuple[np.ndarray, list]:
    """The filter with exp(F dt) and Van Loan's Q_d each sample (F, G, Q and H evaluated
    each sample, as a moving car needs); its states."""
    est = monitor.estimator
    R = np.diag([s.noise**2 for s in est.sensors])
    x, P = est.initial()
    N = x.size
    out = []
    for i in range(t.size):
        dt = t[i] - t[i - 1] if i else 0.0
        F, G = (np.asarray(v) for v in est.joint([length_m, 0.0, 0.0]))
        Qc = np.diag(np.asarray(est.noise_intensity(length_m)).ravel())
        H, _ = (np.asarray(v) for v in est.measurement_function(length_m))
        block = np.zeros((2 * N, 2 * N))
        block[:N, :N], block[:N, N:], block[N:, N:] = -F, G @ Qc @ G.T, F.T
        E = scipy.linalg.expm(block * dt)
        A = E[N:, N:].T
        x = A @ x
        P = A @ P @ A.T + A @ E[:N, N:]
        S = H @ P @ H.T + R
        K = np.linalg.solve(S, H @ P).T
        x = x + K @ (a[i] - H @ x)
        J = np.eye(N) - K @ H
        P = J @ P @ J.T + K @ R @ K.T
        out.append((x, P))
    return out


def rk4_filter(monitor: Monitor, t: np.ndarray, a: np.ndarray, length_m: float) -> list:
    """The monitor's own step alone, sample by sample; its states."""
    x, P = monitor.estimator.initial()
    out = []
    for i in range(t.size):
        dt = t[i] - t[i - 1] if i else 0.0
        x, P, _ = monitor.step(x, P, [a[i]], [1.0], [length_m, 0.0, 0.0], dt)
        x, P = np.asarray(x).ravel(), np.asarray(P)
        out.append((x, P))
    return out


def c_step_us(monitor: Monitor) -> float:
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "c"
        write_monitor_export(monitor.step, folder, max_step_s=monitor.estimator.max_step_s)
        program = Path(tmp) / "driver"
        subprocess.run(
            ["gcc", "-O2", str(ROOT / "examples" / "monitor_driver.c"),
             str(folder / "hoistcable_monitor.c"), "-I", str(folder), "-o", str(program), "-lm"],
            check=True,
        )  # fmt: skip
        x, P = monitor.estimator.initial()
        per = [0.0, 1.0, 330.0, 0.0, 0.0, 0.05]
        times = []
        for steps in (20_000, 200_000):
            data = np.concatenate([[steps, x.size, 1], x, P.ravel(), np.tile(per, steps)])
            start = time.perf_counter()
            subprocess.run([str(program)], input=data.tobytes(), capture_output=True, check=True)
            times.append(time.perf_counter() - start)
        return (times[1] - times[0]) / 180_000 * 1e6


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--seconds", type=float, default=400.0)
    args = parser.parse_args()
    print(
        f"machine: {platform.machine()}, {platform.processor()}, Python {platform.python_version()}"
    )
    case = load_case(ROOT / "examples" / "tower_330m.toml")
    b = case.building
    t, a = record(b.period_s, args.seconds)
    text = "time_s,acceleration_m_s2\n" + "".join(
        f"{ti:.4f},{ai:.8g}\n" for ti, ai in zip(t, a, strict=True)
    )
    start = time.perf_counter()
    monitor = Monitor(
        case,
        [Sensor("acceleration", b.machine_room_height_m, case.operation.acceleration_noise_m_s2)],
    )
    build = time.perf_counter() - start
    streams = [
        open_stream("-", "building", "--building", "b", stdin=io.StringIO(text)),
        open_stream("-", "car", "--car", "car", stdin=io.StringIO("time_s,floor\n0,1\n")),
    ]
    start = time.perf_counter()
    rows = list(monitor.run(merged(streams), streams))
    ours = time.perf_counter() - start
    length = float(b.rope_length_m(1))
    start = time.perf_counter()
    reference = expm_filter(monitor, t, a, length)
    theirs = time.perf_counter() - start
    start = time.perf_counter()
    own = rk4_filter(monitor, t, a, length)
    step = time.perf_counter() - start
    est = monitor.estimator
    largest = np.array([est.largest(x, P, length)[0] for x, P in reference])
    estimate = np.array([r.rope_max_displacement_m for r in rows])
    print(f"record: {t.size} samples over {args.seconds:g} s; model build {build:.2f} s")
    print(
        f"monitor (whole rows)  {ours:6.2f} s  {ours / t.size * 1e3:6.3f} ms a sample  "
        f"real time x{args.seconds / ours:.0f}"
    )
    print(f"filter, RK4 step      {step:6.2f} s  {step / t.size * 1e3:6.3f} ms a sample")
    print(
        f"filter, expm + Van Loan {theirs:4.2f} s  {theirs / t.size * 1e3:6.3f} ms a sample  "
        f"(RK4 step / expm: {theirs / step:.2f})"
    )
    peak = largest.max()
    print(
        f"largest rope displacement {estimate.max():.4f} m (expm {peak:.4f} m); largest "
        f"difference {np.abs(estimate - largest).max() / peak * 100:.3f} % of the peak; "
        f"states {max(np.abs(x1 - x2).max() for (x1, _), (x2, _) in zip(own, reference, strict=True)):.2e}"
    )
    print(f"decisions: {[(d.time_s, d.decision) for d in monitor.decisions]}")
    print(f"C step (gcc -O2): {c_step_us(monitor):.1f} us")


if __name__ == "__main__":
    main()

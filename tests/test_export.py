"""Export of the cable model: generated C compiled with gcc, loaded with casadi.external and
matched against the in-memory functions; Jacobians against finite differences."""

import json
import shutil
import subprocess
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from hoistcable.analysis.cli.commands import main
from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.export import (
    export_functions,
    reduced_export_functions,
    theta_of,
    write_export,
)
from hoistcable.symbolic.galerkin import modal_ode
from hoistcable.symbolic.tension import top_of_car_tension

N = 6


def sample_inputs(system, seed=3):
    rng = np.random.default_rng(seed)
    e = system.elevator
    x = rng.normal(size=2 * N) * np.r_[np.ones(N), 30 * np.ones(N)]
    return (
        x,
        0.8 * e.initial_length_m,
        -0.6 * e.max_velocity_m_s,
        0.4 * e.max_acceleration_m_s2,
        theta_of(system),
    )


@pytest.mark.parametrize("target", ["prototype", "model"])
def test_exported_ode_is_the_simulators(case, target):
    system = case.target(target)
    x, l, ld, ldd, theta = sample_inputs(system)
    e = system.elevator
    p = [e.linear_density_kg_m, e.bending_stiffness_N_m2, e.gravity_m_s2, e.gravity_sign]
    expected = modal_ode(N)(x, l, ld, ldd, top_of_car_tension(system, l, ldd), p)
    got = export_functions(system, N)["ode"](x, l, ld, ldd, theta)
    np.testing.assert_allclose(np.array(got), np.array(expected), rtol=1e-14, atol=1e-12)


@pytest.mark.parametrize("target", ["prototype", "model"])
def test_jacobians_against_finite_differences(case, target):
    system = case.target(target)
    fs = export_functions(system, N)
    x, l, ld, ldd, theta = sample_inputs(system)
    jac = np.array(fs["ode_jac_theta"](x, l, ld, ldd, theta))
    size = np.max(np.abs(np.array(fs["ode"](x, l, ld, ldd, theta))))
    for k in range(4):
        # central differences: O(h²) truncation (1e-8 relative here) plus round-off
        # eps·|xdot|/h, which the absolute tolerance covers
        h = 1e-4 * abs(theta[k])
        up, down = list(theta), list(theta)
        up[k] += h
        down[k] -= h
        fd = (
            np.array(fs["ode"](x, l, ld, ldd, up)) - np.array(fs["ode"](x, l, ld, ldd, down))
        ).ravel() / (2 * h)
        np.testing.assert_allclose(jac[:, k], fd, rtol=1e-6, atol=1e-13 * size / h)
    jx = np.array(fs["ode_jac_x"](x, l, ld, ldd, theta))
    assert jx.shape == (2 * N, 2 * N)
    np.testing.assert_array_equal(jx[:N, N:], np.eye(N))  # dq/dt = q̇


def test_rk4_step_is_fourth_order(case):
    system = case.prototype
    fs = export_functions(system, N)
    x, l, _, _, theta = sample_inputs(system)
    still = np.array([[l, 0.0, 0.0]] * 3)

    def run(h, steps):
        state = x
        for _ in range(steps):
            state = fs["rk4_step"](state, still, h, theta)
        return np.array(state).ravel()

    T = 0.05
    reference = run(T / 400, 400)
    errors = [np.max(np.abs(run(T / k, k) - reference)) for k in (25, 50)]
    assert np.log2(errors[0] / errors[1]) == pytest.approx(4.0, abs=0.3)


@pytest.mark.skipif(shutil.which("gcc") is None, reason="gcc is not installed")
@pytest.mark.parametrize("target", ["prototype", "model"])
def test_generated_c_compiles_and_matches(case, target, tmp_path):
    system = case.target(target)
    folder = write_export(system, N, tmp_path / "export").path
    source = next(folder.glob("*.c"))
    library = folder / "model.so"
    subprocess.run(
        ["gcc", "-O2", "-fPIC", "-shared", str(source), "-o", str(library), "-lm"], check=True
    )
    x, l, ld, ldd, theta = sample_inputs(system)
    for name, f in export_functions(system, N).items():
        compiled = ca.external(name, str(library))
        loaded = ca.Function.load(str(folder / f"{name}.casadi"))
        if name == "rk4_step":
            args = (x, np.array([[l, ld, ldd]] * 3), 1e-3, theta)
        else:
            args = (x, l, ld, ldd, theta)
        expected = np.array(f(*args))
        scale = max(np.max(np.abs(expected)), 1.0)
        assert np.max(np.abs(np.array(compiled(*args)) - expected)) <= 1e-12 * scale, name
        assert np.max(np.abs(np.array(loaded(*args)) - expected)) <= 1e-12 * scale, name


def test_export_cli_refuses_to_overwrite(tmp_path, capsys):
    out = tmp_path / "exp"
    assert main(["export", "--basis", "clamped", "--modes", "4", "-o", str(out)]) == 0
    assert (out / "README.txt").exists()
    assert main(["export", "--basis", "clamped", "--modes", "4", "-o", str(out)]) == 2
    assert "--force" in capsys.readouterr().err
    assert main(["export", "--basis", "clamped", "--modes", "4", "-o", str(out), "--force"]) == 0


DRIVER = Path(__file__).resolve().parents[1] / "examples" / "rk4_driver.c"


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("gcc") is None, reason="gcc is not installed")
def test_exported_reduced_rk4_runs_the_papers_trip_in_c(case, tmp_path):
    # the layered model reduced to 12 modes, exported; the example's C driver (gcc -O0:
    # the generated step compiles in seconds) runs the prototype's
    # quintic trip with its RK4 step at 5 ms (within the stable step, 17 ms) and the
    # particle's displacement matches simulate's reduced method (CVODES at rtol 1e-8 on
    # the same reduced model) within 0.5 %: RK4's phase error at 5 ms is below 1e-3 rad a
    # step for the 12th mode at 21 m and far less for the modes that carry the motion
    from hoistcable.planning.catalog import named_profile
    from hoistcable.planning.motion import car_motion
    from hoistcable.symbolic.cable import CableModel
    from hoistcable.symbolic.integrators import motion_on_grid
    from hoistcable.symbolic.reduced import reduced_model
    from hoistcable.symbolic.simulation import quartic_disturbance, simulate

    system = case.prototype
    e = system.elevator
    export = write_export(system, 22, tmp_path / "export", basis="layered", reduced_modes=12)
    assert export.stable_step_s >= 5e-3
    source = next(export.path.glob("*.c"))
    program = tmp_path / "driver"
    header = f'-DHEADER="{source.with_suffix(".h")}"'
    subprocess.run(
        ["gcc", "-O0", header, str(DRIVER), str(source), "-o", str(program), "-lm"], check=True
    )
    profile = named_profile(case, "quintic", "prototype")
    motion = car_motion(profile, e.initial_length_m)
    end, steps = profile.end_time_s, 7600
    h = end / steps
    times = h * np.arange(steps)
    samples = [motion_on_grid(motion, times + f * h) for f in (0.0, 0.5, 1.0)]
    # per step, column-major 3 x 3 with rows t, t + h/2, t + h: l(3), l̇(3), l̈(3)
    per_step = np.stack([np.stack([s[k] for s in samples], 1) for k in range(3)], 1)
    parent = CableModel(system, 22, "layered")
    reduced = reduced_model(parent, 12)
    x0 = parent.initial_state(
        e.initial_length_m, 0.0, quartic_disturbance(system.disturbance.amplitude_m)
    )
    eta0 = reduced.project(x0, e.initial_length_m, 0.0).state
    payload = (
        np.array([steps], dtype=np.int64).tobytes()
        + np.array([h]).tobytes()
        + eta0.tobytes()
        + per_step.reshape(steps, 9).tobytes()
    )
    done = subprocess.run([str(program)], input=payload, capture_output=True, check=True)
    states = np.frombuffer(done.stdout, dtype=float).reshape(steps, 24)[9::10].T  # every 50 ms
    reference = simulate(parent, motion, end, intervals=760, method="reduced", reduced_modes=12)
    grid = reference.time_s[1:]
    lengths, rates, _ = motion_on_grid(motion, grid)
    q = reduced.lift(states, lengths, rates)
    xi = 1 - system.disturbance.particle_offset_m / lengths
    y = parent.field_velocity(q[:22].T, q[22:].T, lengths, rates, xi)[0]
    want = reference.particle_displacement_m[1:]
    assert np.max(np.abs(y - want)) / np.max(np.abs(want)) < 5e-3


def test_export_json_gives_the_reduced_step(tmp_path, capsys, case):
    # the layered default is exported reduced; its RK4 step is stable up to 2√2/ω_m at the
    # tables' shortest length (less 1 %), ω_m from the full model's frozen frequency there
    out = tmp_path / "exp"
    assert main(["export", "--modes", "16", "--reduced-modes", "6", "-o", str(out), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert (summary["modes"], summary["reduced_modes"]) == (16, 6)
    e = case.prototype.elevator
    f6 = CableModel(case.prototype, 16, "layered").frozen_frequencies_Hz(0.95 * e.final_length_m)[5]
    want = 0.99 * 2 * np.sqrt(2) / (2 * np.pi * f6)
    assert summary["stable_step_s"] == pytest.approx(want, rel=1e-5)
    assert summary["stable_step_s"] > 5e-3


@pytest.mark.slow
def test_reduced_export_jacobian_in_theta_is_the_frequencies_derivative(case):
    # at rest, the reduced ode's row of η̈_j in η_j is −λ_j (ω_j² of the frozen mode j), so
    # its θ-Jacobian at x = e_j is −∂λ_j/∂θ. Independently, from the full model: by
    # Hellmann-Feynman ∂λ_j/∂θ = v_jᵀ (∂K0/∂θ) v_j with K0 = c_E E + c_D D + c_F F, i.e.
    # −v_jᵀ(c_D D + c_F F)v_j / ρ in ρ, v_jᵀ F v_j / (ρ l⁴) in EI, v_jᵀ D v_j / (ρ l²) in T0
    # (the prototype's T0a at rest is T0) and 0 in m_e. The derivative's natural scale is
    # λ_j/θ_i; the tables' central differences (step 1e-4 of θ_i) of Λ fitted to about 1e-8
    # miss by about 1e-8 of it (measured 7e-9 in ρ and EI): 1e-6 allows 100x
    from hoistcable.symbolic.reduced import reduced_model

    system = case.prototype
    parent = CableModel(system, 16, "layered")
    reduced = reduced_model(parent, 5)
    f = reduced_export_functions(reduced)["ode_jac_theta"]
    theta = theta_of(system)
    rho, EI = parent.linear_density_kg_m, parent.bending_stiffness_N_m2
    D, F = parent.matrix("D"), parent.matrix("F")
    for length in (37.3, 122.9):
        _, V = parent.frozen_modes(length)
        T0 = float(parent.top_of_car_tension(length, 0.0))
        cD, cF = T0 / (rho * length**2), EI / (rho * length**4)
        for j in range(5):
            x = np.zeros(10)
            x[j] = 1.0
            jac = np.array(f(x, length, 0.0, 0.0, theta))[5 + j]
            v = V[:, j]
            want = -np.array(
                [
                    -(v @ (cD * D + cF * F) @ v) / rho,
                    v @ F @ v / (rho * length**4),
                    v @ D @ v / (rho * length**2),
                    0.0,
                ]
            )
            lam = v @ parent.rest_stiffness(length) @ v
            scale = lam / np.array(theta)
            assert np.all(np.abs(jac - want) <= 1e-6 * scale), (length, j, jac, want)

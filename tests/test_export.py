"""Export of the cable model: generated C compiled with gcc, loaded with casadi.external and
matched against the in-memory functions; Jacobians against finite differences."""

import shutil
import subprocess

import casadi as ca
import numpy as np
import pytest

from hoistcable.analysis.cli.commands import main
from hoistcable.symbolic.export import export_functions, theta_of, write_export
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
    folder = write_export(system, N, tmp_path / "export")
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

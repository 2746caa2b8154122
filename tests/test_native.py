"""The hand-written C kernel of Eq. (58) against the CasADi graph it replaces."""

import casadi as ca
import numpy as np
import pytest

from hoistcable.planning.catalog import named_profile
from hoistcable.planning.motion import car_motion
from hoistcable.symbolic import compiled, native
from hoistcable.symbolic.galerkin import modal_ode
from hoistcable.symbolic.simulation import simulate
from hoistcable.symbolic.tension import top_of_car_tension
from hoistcable.symbolic.trial_functions import modal_integrals

STATE = (52.0, -3.1, 0.37, 8123.0)  # l, l̇, l̈, T0a: a prototype moment in the flight
P = [1.005, 1.39, 9.81, 1.0]


@pytest.mark.parametrize("n", [1, 7, 30])
def test_kernel_is_the_galerkin_right_hand_side(n):
    # Same products, summed in another order (SIMD): agreement to a few ulps times n.
    x = np.random.default_rng(n).normal(size=2 * n)
    ref = np.asarray(modal_ode(n)(x, *STATE, P)).ravel()
    c = [float(v) for v in native.coefficients(*STATE, P)]
    got = np.asarray(native.kernel(n)(x, c)).ravel()
    assert np.max(np.abs(got - ref)) <= 1e-14 * n * np.max(np.abs(ref))


def test_kernel_jacobians_are_exact():
    # The ODE is linear in x and in c: the Jacobian in x is the system matrix of modal_ode
    # (SX, exact), the one in c holds the five products; both to round-off.
    n = 12
    x = np.random.default_rng(3).normal(size=2 * n)
    c = np.array([float(v) for v in native.coefficients(*STATE, P)])
    xs, cs = ca.MX.sym("x", 2 * n), ca.MX.sym("c", 7)
    out = native.kernel(n)(xs, cs)
    jx, jc = (
        np.asarray(j)
        for j in ca.Function("j", [xs, cs], [ca.jacobian(out, xs), ca.jacobian(out, cs)])(x, c)
    )
    sx = ca.SX.sym("x", 2 * n)
    ref = np.asarray(ca.Function("r", [sx], [ca.jacobian(modal_ode(n)(sx, *STATE, P), sx)])(x))
    assert np.max(np.abs(jx - ref)) <= 1e-14 * np.max(np.abs(ref))
    m = modal_integrals(n)
    q, qd = x[:n], x[n:]
    products = np.column_stack([m.A @ qd, m.A @ q, q, m.C @ q, m.E @ q, m.D @ q, m.roots**4 * q])
    assert np.allclose(jc[:n], 0.0, atol=0)
    assert np.max(np.abs(jc[n:] + products)) <= 1e-13 * np.max(np.abs(products))


def test_compiled_right_hand_side_and_its_jacobian_follow_the_motion(case):
    # cable_rhs(t, x) = kernel(x, c(t)) with the car's motion and tension compiled in; its
    # Jacobian in t goes through dc/dt: both against the MX graph, to round-off.
    n = 6
    system = case.model
    motion = car_motion(named_profile(case, "quintic", "model"), system.elevator.initial_length_m)
    e = system.elevator
    p = ca.DM([e.linear_density_kg_m, e.bending_stiffness_N_m2, e.gravity_m_s2, e.gravity_sign])
    t, x = ca.MX.sym("t"), ca.MX.sym("x", 2 * n)
    l, l_dot, l_ddot = motion(t)
    T0a = top_of_car_tension(system, l, l_ddot)
    c = ca.vertcat(*native.coefficients(l, l_dot, l_ddot, T0a, p))
    fast = native.cable_rhs(n, ca.Function("c", [t], [c]))(t, x)
    slow = modal_ode(n)(x, l, l_dot, l_ddot, T0a, p)
    both = ca.Function("both", [t, x], [fast, slow, ca.jacobian(fast, t), ca.jacobian(slow, t)])
    state = np.random.default_rng(5).normal(size=2 * n)
    for time_s in (0.05, 0.2, 0.5):  # acceleration, cruise, braking
        f, s, jf, js = (np.asarray(v).ravel() for v in both(time_s, state))
        assert np.max(np.abs(f - s)) <= 1e-13 * np.max(np.abs(s))
        assert np.max(np.abs(jf - js)) <= 1e-12 * np.max(np.abs(js))


@pytest.fixture
def motion(case):
    return car_motion(named_profile(case, "quintic", "model"), case.model.elevator.initial_length_m)


@pytest.mark.parametrize("method", ["adams", "bdf"])
def test_native_simulation_matches_the_mx_graph(case, motion, method):
    # The same ODE through two right-hand sides; CVODES's steps differ only by round-off,
    # so at rtol 1e-10 the energies agree to about that (1e-8 allows 100x); bdf uses the
    # kernel's own Jacobian for Newton.
    kw = dict(modes=8, intervals=50, rtol=1e-10, method=method)
    a = simulate(case.model, motion, 0.3, backend="native", **kw)
    b = simulate(case.model, motion, 0.3, backend="mx", **kw)
    assert np.max(np.abs(a.energy_J - b.energy_J)) <= 1e-8 * np.max(b.energy_J)


def test_without_a_compiler_native_falls_back_with_one_line(
    case, motion, monkeypatch, tmp_path, capsys
):
    monkeypatch.setenv("CC", "no-such-compiler")
    monkeypatch.setenv("PATH", str(tmp_path))
    monkeypatch.setenv("HOISTCABLE_CACHE", str(tmp_path / "cache"))
    native.kernel.cache_clear()
    monkeypatch.setattr(compiled, "_LOADED", {})
    monkeypatch.setattr(native, "_RHS", {})  # nothing compiled earlier in this process
    try:
        fallback = simulate(case.model, motion, 0.1, modes=5, intervals=10, backend="native")
    finally:
        native.kernel.cache_clear()
    lines = [x for x in capsys.readouterr().err.splitlines() if x.startswith("hoistcable:")]
    assert lines and all("no C compiler found" in x for x in lines)
    assert len(set(lines)) == 1 and not (tmp_path / "cache").exists()
    monkeypatch.undo()
    mx = simulate(case.model, motion, 0.1, modes=5, intervals=10, backend="mx")
    assert np.array_equal(fallback.energy_J, mx.energy_J)  # the very same computation


def test_a_failing_compiler_falls_back(case, monkeypatch, tmp_path, capsys):
    fake = tmp_path / "cc"
    fake.write_text("#!/bin/sh\necho 'fake: cannot compile' >&2\nexit 1\n")
    fake.chmod(0o755)
    monkeypatch.setenv("CC", str(fake))
    monkeypatch.setenv("HOISTCABLE_CACHE", str(tmp_path / "cache"))
    assert compiled.build_library("probe", "int x;", notice="MX") is None
    err = capsys.readouterr().err
    assert "cc failed on probe (fake: cannot compile); using the MX right-hand side" in err
    assert list((tmp_path / "cache").iterdir()) == []  # no partial library left behind


def test_a_repeated_run_compiles_nothing(case, motion, monkeypatch, tmp_path):
    # First run compiles into a fresh cache; the second, with the in-memory cache emptied,
    # must load the library from disk without calling the compiler.
    monkeypatch.setenv("HOISTCABLE_CACHE", str(tmp_path))
    monkeypatch.setattr(native, "_RHS", {})
    first = simulate(case.model, motion, 0.1, modes=4, intervals=10)
    assert len(list(tmp_path.glob("cable_rhs_4_*.so"))) == 1

    def no_compiler(*args, **kwargs):
        raise AssertionError("the compiler was called again")

    monkeypatch.setattr(compiled.subprocess, "run", no_compiler)
    monkeypatch.setattr(native, "_RHS", {})
    again = simulate(case.model, motion, 0.1, modes=4, intervals=10)
    assert np.array_equal(first.energy_J, again.energy_J)

"""The discretised equations of Sec. 7: structure of the matrices, the ODE against the
matrix form, and the energy against a direct quadrature of its definition."""

import casadi as ca
import numpy as np
import pytest

from hoistcable.symbolic.galerkin import energy_function, modal_ode, system_matrices
from hoistcable.symbolic.trial_functions import clamped_beam_modes

N = 8
ARGS = (2.3, -1.7, 0.4, 150.0, [0.04, 0.012, 9.81, -1.0])  # l, l̇, l̈, T0a, (ρ, EI, g, e)


@pytest.fixture(scope="module")
def matrices():
    return [np.array(x) for x in system_matrices(N)(*ARGS)]


def test_symmetry(matrices):
    M, G, K, H, R, S = matrices
    for sym in (M, K, S):
        assert np.max(np.abs(sym - sym.T)) < 1e-12 * np.max(np.abs(sym))
    for skew in (G, H, R):  # R = 2ρ (l̇/l) A is skew too (B.10)
        assert np.max(np.abs(skew + skew.T)) < 1e-12 * np.max(np.abs(skew))


def test_ode_is_the_matrix_form(matrices):
    M, G, K, H, _, _ = matrices
    x = np.random.default_rng(5).normal(size=2 * N)
    xdot = np.array(modal_ode(N)(x, *ARGS)).ravel()
    q, qd = x[:N], x[N:]
    np.testing.assert_allclose(xdot[:N], qd)
    np.testing.assert_allclose(xdot[N:], -np.linalg.solve(M, G @ qd + (K + H) @ q), rtol=1e-12)


def test_energy_against_its_definition():
    # E = ½ ∫ [ρ (Dy/Dt)² + T y_x² + EI y_xx²] dx with y = l^(-1/2) Σ q ψ(x/l),
    # Dy/Dt = y_t + l̇ y_x, T = T0a + ρ (e g − l̈)(l − x): evaluated on a fine grid.
    l, ld, ldd, T0a, (rho, EI, g, e) = ARGS
    rng = np.random.default_rng(7)
    q, qd = rng.normal(size=N), rng.normal(size=N)
    xi = np.linspace(0, 1, 200001)
    psi, dpsi, ddpsi = (clamped_beam_modes(xi, N, k) for k in range(3))
    y_t = (qd @ psi.T - 0.5 * ld / l * (q @ psi.T) - ld / l * xi * (q @ dpsi.T)) / np.sqrt(l)
    y_x = (q @ dpsi.T) / l**1.5
    y_xx = (q @ ddpsi.T) / l**2.5
    T = T0a + rho * (e * g - ldd) * l * (1 - xi)
    density = 0.5 * (rho * (y_t + ld * y_x) ** 2 + T * y_x**2 + EI * y_xx**2)
    direct = np.trapezoid(density, xi) * l
    galerkin = float(energy_function(N)(np.concatenate([q, qd]), *ARGS))
    assert galerkin == pytest.approx(direct, rel=1e-8)  # trapezoid error (h = 5e-6)² x z⁴


def test_functions_are_built_once():
    assert modal_ode(N) is modal_ode(N) and energy_function(N) is energy_function(N)
    assert isinstance(modal_ode(N), ca.Function)
    assert modal_ode(N).name_in() == ["x", "l", "l_dot", "l_ddot", "T0a", "p"]

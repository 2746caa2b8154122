"""Appendix B: clamped-clamped beam eigenfunctions and the integral matrices."""

import numpy as np
import pytest

from hoistcable.symbolic.trial_functions import (
    clamped_beam_modes,
    clamped_beam_roots,
    modal_integrals,
    quadrature_order,
)


def test_roots_solve_the_frequency_equation_to_full_precision():
    z = clamped_beam_roots(200)
    sech = 2 * np.exp(-z) / (1 + np.exp(-2 * z))
    # cos z cosh z = 1, divided by cosh z; |d/dz (cos z − sech z)| ≈ 1, so the residual is
    # the float resolution of z itself, eps·z
    assert np.all(np.abs(np.cos(z) - sech) <= 2 * np.finfo(float).eps * z)
    assert z[0] == pytest.approx(4.730040744862704, rel=1e-15)  # β1 L of a clamped beam
    assert z[1] == pytest.approx(7.853204624095838, rel=1e-15)
    # the asymptote (i + ½) π of docs/errata.md is approached, not met
    i = np.arange(1, 201)
    assert (
        abs(z[4] - 5.5 * np.pi) > 1e-9 and np.max(np.abs(z[10:] - (i[10:] + 0.5) * np.pi)) < 1e-12
    )


def test_orthonormal_at_150_modes():
    m = modal_integrals(150)
    assert np.max(np.abs(m.gram - np.eye(150))) < 1e-10


def test_quadrature_is_converged():
    n = 60
    coarse, fine = modal_integrals(n), modal_integrals(n, 2 * quadrature_order(n))
    for name in ("B", "C", "D", "E", "F", "X"):
        a, b = getattr(coarse, name), getattr(fine, name)
        assert np.max(np.abs(a - b)) <= 1e-12 * np.max(np.abs(b)), name


def test_integral_identities():
    m = modal_integrals(40)
    # ∫ ψ'' ψ'' = z⁴ δ (ψ'''' = z⁴ ψ and orthonormality); B + Bᵀ = I (by parts)
    np.testing.assert_allclose(m.F, np.diag(m.roots**4), atol=1e-9 * m.roots[-1] ** 4)
    np.testing.assert_allclose(m.B + m.B.T, np.eye(40), atol=1e-11)
    np.testing.assert_allclose(m.A, -m.A.T, atol=1e-11)
    # ∫ ξ ψ_k ψ_i' + ∫ ξ ψ_i ψ_k' = −δ_ki (by parts), used by Eq. (60)
    np.testing.assert_allclose(m.X + m.X.T, -np.eye(40), atol=1e-11)


@pytest.mark.parametrize("derivative", [0, 1, 2])
def test_derivatives_against_finite_differences(derivative):
    xi = np.linspace(0.02, 0.98, 11)
    h = 1e-6
    fd = (clamped_beam_modes(xi + h, 6, derivative) - clamped_beam_modes(xi - h, 6, derivative)) / (
        2 * h
    )
    exact = clamped_beam_modes(xi, 6, derivative + 1)
    # central differences: O(h²) times the next derivative, z⁴ ≲ 1e5 here, plus round-off
    assert np.max(np.abs(fd - exact)) < 1e-6 * np.max(np.abs(exact))


def test_clamped_boundaries():
    ends = np.array([0.0, 1.0])
    assert np.max(np.abs(clamped_beam_modes(ends, 100, 0))) < 1e-12
    assert np.max(np.abs(clamped_beam_modes(ends, 100, 1))) < 1e-9 * clamped_beam_roots(100)[-1]

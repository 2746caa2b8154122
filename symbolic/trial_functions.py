"""Trial functions of the Galerkin method (Appendix B): the orthonormal eigenfunctions ψ_i
of a clamped-clamped (fixed-fixed) uniform beam of unit length, and their integrals.

ψ_i is evaluated in the stable form (B.5) with β_i = 1 (docs/errata.md: B.4 cancels in float64;
the functions of B.1 have unit norm), and z_i = κ_i π solves cos z cosh z = 1 (B.2) to
full precision for every i, not only through the asymptote (i + ½) π.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

__all__ = [
    "ModalIntegrals",
    "clamped_beam_modes",
    "clamped_beam_roots",
    "integrals_of",
    "modal_integrals",
    "quadrature_order",
]


@functools.lru_cache(maxsize=32)
def clamped_beam_roots(n: int) -> np.ndarray:
    """z_i = κ_i π, i = 1..n, the positive roots of cos z cosh z = 1 (Eq. B.2).

    Newton's method on cos z − sech z = 0 from z = (i + ½) π; sech z is evaluated as
    2 e^(−z) / (1 + e^(−2z)), so nothing overflows for large i.
    """
    z = (np.arange(1, n + 1) + 0.5) * np.pi
    for _ in range(50):
        e = np.exp(-z)
        sech = 2 * e / (1 + e * e)
        tanh = (1 - e * e) / (1 + e * e)
        f = np.cos(z) - sech
        step = f / (-np.sin(z) + sech * tanh)
        z = z - step
        if np.all(np.abs(step) <= 1e-15 * z):
            break
    z.setflags(write=False)
    return z


def clamped_beam_modes(xi: np.ndarray, n: int, derivative: int = 0) -> np.ndarray:
    """ψ_i^(derivative)(ξ) for i = 1..n at the points ``xi``, shape (len(xi), n) (Eq. B.5)."""
    xi = np.asarray(xi, dtype=float)[:, None]
    z = clamped_beam_roots(n)[None, :]
    ez = np.exp(-z)
    s, c = np.sin(z), np.cos(z)
    den = 1 - ez * ez - 2 * ez * s
    sigma = (1 + ez * ez - 2 * ez * c) / den  # Eq. (B.3), divided through by cosh z
    e0, e2 = np.exp(-z * xi), np.exp(-z * (2 - xi))
    e1m, e1p = np.exp(-z * (1 - xi)), np.exp(-z * (1 + xi))
    zx = z * xi
    # d/dξ of the four exponentials: −z e0, +z e2, +z e1m, −z e1p
    signs = [(1, 1, 1, 1), (-1, 1, 1, -1)]
    k = derivative % 2
    s0, s2, s1m, s1p = signs[k]
    growth = (s0 * e0 - s2 * e2 + s1m * (c - s) * e1m - s1p * (s + c) * e1p) / den
    trig = [
        -np.cos(zx) + sigma * np.sin(zx),
        np.sin(zx) + sigma * np.cos(zx),
        np.cos(zx) - sigma * np.sin(zx),
        -np.sin(zx) - sigma * np.cos(zx),
    ][derivative % 4]
    return z**derivative * (trig + growth)


def quadrature_order(n: int) -> int:
    """Gauss-Legendre points that integrate products of ψ_1..ψ_n to round-off: the
    highest product oscillates like cos 2 z_n ξ and has boundary layers e^(−z_n ξ); three
    points per unit of z_n / π, plus 64, are converged (tests/test_trial_functions.py)."""
    return 3 * n + 64


@dataclass(frozen=True)
class ModalIntegrals:
    """The constant integrals of Appendix B for n trial functions (all n x n, [k, i]):

    ``B`` ∫(1−ξ) ψ_k ψ_i' (B.7, B.9, B.10); ``A`` = B − ½ I, skew since B + Bᵀ = I;
    ``C`` ∫(1−ξ)² ψ_k' ψ_i'; ``D`` ∫ ψ_k' ψ_i'; ``E`` ∫(1−ξ) ψ_k' ψ_i' (B.8, B.11);
    ``F`` ∫ ψ_k'' ψ_i'' (diag(z⁴) for the clamped modes); ``X`` ∫ ξ ψ_k ψ_i' (Eq. 60,
    docs/errata.md); ``gram`` ∫ ψ_k ψ_i; ``bending`` the diagonal of F as the basis defines
    it (z⁴), and ``roots`` the z_i of the clamped modes (None for other bases).
    """

    n: int
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    E: np.ndarray
    F: np.ndarray
    X: np.ndarray
    gram: np.ndarray
    bending: np.ndarray
    roots: np.ndarray | None = None


def integrals_of(
    n: int,
    nodes: np.ndarray,
    weights: np.ndarray,
    evaluate: Callable[[np.ndarray, int], np.ndarray],
    bending: np.ndarray,
    roots: np.ndarray | None = None,
) -> ModalIntegrals:
    """The integrals of the n functions ``evaluate(xi, derivative)`` by the quadrature
    ``nodes``, ``weights`` on [0, 1]."""
    xi, w = nodes, weights
    psi, dpsi, ddpsi = (evaluate(xi, d) for d in range(3))

    def integral(f: np.ndarray, left: np.ndarray, right: np.ndarray) -> np.ndarray:
        return (left * (w * f)[:, None]).T @ right

    one = np.ones_like(xi)
    B = integral(1 - xi, psi, dpsi)
    out = ModalIntegrals(
        n=n,
        A=B - 0.5 * np.eye(n),
        B=B,
        C=integral((1 - xi) ** 2, dpsi, dpsi),
        D=integral(one, dpsi, dpsi),
        E=integral(1 - xi, dpsi, dpsi),
        F=integral(one, ddpsi, ddpsi),
        X=integral(xi, psi, dpsi),
        gram=integral(one, psi, psi),
        bending=np.asarray(bending, dtype=float),
        roots=roots,
    )
    for name in ("A", "B", "C", "D", "E", "F", "X", "gram", "bending"):
        getattr(out, name).setflags(write=False)
    return out


@functools.lru_cache(maxsize=16)
def modal_integrals(n: int, order: int | None = None) -> ModalIntegrals:
    """The integrals of the n clamped-beam modes by Gauss-Legendre quadrature of ``order``
    points (default :func:`quadrature_order`), computed once per n."""
    if not isinstance(n, int) or isinstance(n, bool) or n < 1:
        from hoistcable.symbolic.errors import ParameterError

        raise ParameterError("modes", n, "must be a whole number >= 1")
    order = quadrature_order(n) if order is None else order
    nodes, weights = np.polynomial.legendre.leggauss(order)
    roots = clamped_beam_roots(n)
    return integrals_of(
        n,
        0.5 * (nodes + 1.0),
        0.5 * weights,
        lambda xi, d: clamped_beam_modes(xi, n, d),
        roots**4,
        roots,
    )

"""Trial-function bases ψ_i(ξ), 0 ≤ ξ ≤ 1, of the Galerkin model (Eqs. 54-55), by name.

Every basis is orthonormal in L2(0, 1) and diagonalises the bending integral
F = ∫ ψ_k'' ψ_i'' (so the right-hand side keeps the structure of Appendix B: F = diag(f)).
Each carries the quadrature that integrates products of its functions to round-off.

- ``clamped``: the clamped-beam eigenfunctions of Appendix B (Eq. B.5), f_i = (κ_i π)⁴.
  The paper's basis. Each function carries a boundary layer of width about 1/(κ_i π) in
  ξ, while the cable's real layer at a clamped end is ε = √(EI/T)/l wide (8e-5 to 6.5e-4
  for the prototype), so the frequencies converge slowly (0.84 % high at n = 30, l = 21 m).
- ``sine``: √2 sin(iπξ), pinned (ψ = ψ'' = 0 at the ends). Exact for a string (EI = 0);
  with EI > 0 it models pinned ends, which Eq. (52) is not, so the cable model refuses it.
- ``layered``: sines and cosines of iπξ with exponential boundary-layer functions
  e^(−ξ/δ_j), e^(−(1−ξ)/δ_j), the widths δ_j spread geometrically over the trip's range of
  ε, restricted to the clamped subspace ψ = ψ' = 0 at both ends, orthonormalised. It
  gives the clamped tensioned beam's frequencies to 1e-7..1e-8 at every length of the trip
  from about 30 functions, but its narrowest layers make the model stiff (highest
  frequency about 1e5 rad/s at l_end for the prototype).
- ``legendre``: polynomials of degree ≤ n + 3 in ξ restricted to clamped ends (the span of
  Shen's Legendre basis), orthonormalised: an independent family that resolves a layer
  of width δ from n of about 1/√δ, with spurious high frequencies growing like n⁴ (stiff).

:data:`BASES` is the registry; the CLI's ``--basis`` choices are its keys.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.trial_functions import (
    clamped_beam_modes,
    clamped_beam_roots,
    quadrature_order,
)

__all__ = [
    "BASES",
    "MAX_MODES",
    "Basis",
    "LayerWidths",
    "make_basis",
]

# The largest basis any command builds: n x n dense integrals and a quadrature of about
# 3n points; 400 keeps the matrices at a few MB and the build under a minute.
MAX_MODES = 400


@dataclass(frozen=True)
class LayerWidths:
    """The range of the dimensionless boundary-layer width ε = √(EI/T)/l over a trip."""

    smallest: float
    largest: float

    def widths(self, count: int) -> np.ndarray:
        """``count`` widths spread geometrically over the range (a little below its bottom)."""
        lo, hi = self.smallest / 1.15, max(self.largest, self.smallest * 1.2)
        return np.geomspace(lo, hi, count)


@dataclass(frozen=True, eq=False)
class Basis:
    """n orthonormal trial functions with diagonal F; ``evaluate(xi, derivative)`` gives
    ψ^(d)(ξ), shape (len(ξ), n). ``nodes``/``weights`` integrate their products."""

    name: str
    n: int
    evaluate: Callable[[np.ndarray, int], np.ndarray]
    bending: np.ndarray  # f_i = ∫ ψ_i''², the diagonal of F
    nodes: np.ndarray
    weights: np.ndarray
    clamped: bool  # ψ = ψ' = 0 at both ends
    description: str
    stiff: bool = False  # functions narrower than the cable's layer: integrate implicitly


def _gauss(order: int) -> tuple[np.ndarray, np.ndarray]:
    x, w = np.polynomial.legendre.leggauss(order)
    return 0.5 * (x + 1.0), 0.5 * w


def graded_quadrature(
    narrowest: float, finest: int, per_panel: int = 16
) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre panels on [0, 1], graded geometrically (ratio 1.5) from a quarter of
    the narrowest layer width at each end, no panel wider than 1/finest: resolves layers
    e^(−ξ/δ) with δ ≥ ``narrowest`` and oscillations up to about ``finest`` π."""
    edges = [0.0]
    h = narrowest / 4
    cap = 1.0 / max(finest, 8)
    while edges[-1] + h < 0.5:
        edges.append(edges[-1] + h)
        h = min(1.5 * h, cap)
    half = np.array([*edges, 0.5])
    edges_all = np.concatenate([half, 1.0 - half[-2::-1]])
    g, w = np.polynomial.legendre.leggauss(per_panel)
    a, b = edges_all[:-1, None], edges_all[1:, None]
    return (0.5 * (b - a) * (g + 1) + a).ravel(), (0.5 * (b - a) * w).ravel()


def _clamped(n: int, widths: LayerWidths | None) -> Basis:
    nodes, weights = _gauss(quadrature_order(n))
    bending = clamped_beam_roots(n) ** 4
    return Basis(
        "clamped",
        n,
        lambda xi, d=0: clamped_beam_modes(xi, n, d),
        bending,
        nodes,
        weights,
        True,
        "clamped-beam eigenfunctions (Appendix B)",
    )


def _sine(n: int, widths: LayerWidths | None) -> Basis:
    k = np.arange(1, n + 1) * np.pi

    def evaluate(xi: np.ndarray, d: int = 0) -> np.ndarray:
        z = np.asarray(xi, dtype=float)[:, None] * k
        trig = (np.sin, np.cos, lambda v: -np.sin(v), lambda v: -np.cos(v))[d % 4]
        return np.sqrt(2.0) * k**d * trig(z)

    nodes, weights = _gauss(2 * n + 32)
    return Basis("sine", n, evaluate, k**4, nodes, weights, False, "pinned sines √2 sin(iπξ)")


def _raw(xi: np.ndarray, sines: int, cosines: int, deltas: np.ndarray, d: int) -> np.ndarray:
    """The layered basis's raw functions: sin(iπξ) (i = 1..sines), cos(iπξ) (i = 0..
    cosines−1), e^(−ξ/δ), e^(−(1−ξ)/δ); derivative d ≤ 2."""
    xi = np.asarray(xi, dtype=float)[:, None]
    ks = np.arange(1, sines + 1) * np.pi
    kc = np.arange(0, cosines) * np.pi
    s = [np.sin(ks * xi), ks * np.cos(ks * xi), -(ks**2) * np.sin(ks * xi)][d]
    c = [np.cos(kc * xi), -kc * np.sin(kc * xi), -(kc**2) * np.cos(kc * xi)][d]
    e0, e1 = np.exp(-xi / deltas), np.exp(-(1 - xi) / deltas)
    l0 = [e0, -e0 / deltas, e0 / deltas**2][d]
    l1 = [e1, e1 / deltas, e1 / deltas**2][d]
    return np.hstack([s, c, l0, l1])


def _orthonormal_clamped(
    raw: Callable[[np.ndarray, int], np.ndarray], nodes: np.ndarray, weights: np.ndarray
) -> np.ndarray:
    """Coefficients T (raw -> basis): the raw span restricted to ψ = ψ' = 0 at both ends,
    L2-orthonormal, rotated so that F is diagonal (ascending)."""
    ends = np.array([0.0, 1.0])
    constraints = np.vstack([raw(ends, 0), raw(ends, 1)])
    _, s, vt = np.linalg.svd(constraints)
    rank = int(np.sum(s > 1e-12 * s[0]))
    Z = vt[rank:].T
    P0, P2 = raw(nodes, 0) @ Z, raw(nodes, 2) @ Z
    gram = P0.T @ (weights[:, None] * P0)
    ev, V = np.linalg.eigh(gram)
    keep = ev > 1e-13 * ev.max()
    T = Z @ (V[:, keep] / np.sqrt(ev[keep]))
    P2 = raw(nodes, 2) @ T
    F = P2.T @ (weights[:, None] * P2)
    _, U = np.linalg.eigh(0.5 * (F + F.T))
    return T @ U


def _layered_parts(n: int, widths: LayerWidths) -> tuple[int, int, np.ndarray]:
    """Sines, cosines and widths of an n-function layered basis: 2 widths, one more
    every 9 functions above 8, at most 5; the rest shared by sines and cosines (the 4 end conditions remove 4)."""
    count = int(np.clip(2 + (n - 8) // 9, 2, 5))
    trig = n + 4 - 2 * count
    return (trig + 1) // 2, trig // 2, widths.widths(count)


def _from_raw(name: str, n: int, raw, narrowest: float, finest: int, description: str) -> Basis:
    nodes, weights = graded_quadrature(narrowest, finest)
    T = _orthonormal_clamped(raw, nodes, weights)[:, :n]

    def evaluate(xi: np.ndarray, d: int = 0) -> np.ndarray:
        return raw(xi, d) @ T

    P2 = evaluate(nodes, 2)
    bending = np.einsum("pi,p,pi->i", P2, weights, P2)
    return Basis(name, T.shape[1], evaluate, bending, nodes, weights, True, description, True)


def _layered(n: int, widths: LayerWidths | None) -> Basis:
    if widths is None:
        raise ParameterError("basis", "layered", "needs the trip's range of layer widths")
    if n < 6:
        raise ParameterError("modes", n, "must be >= 6 for the layered basis")
    sines, cosines, deltas = _layered_parts(n, widths)
    for extra in range(0, n, 2):  # near-dependent raw functions are dropped: add trig ones
        s, c = sines + (extra + 1) // 2, cosines + extra // 2

        def raw(xi: np.ndarray, d: int = 0, s=s, c=c) -> np.ndarray:
            return _raw(xi, s, c, deltas, d)

        basis = _from_raw(
            "layered",
            n,
            raw,
            float(deltas.min()),
            max(s, c),
            f"{s} sines, {c} cosines, layers of widths " + ", ".join(f"{d:.2g}" for d in deltas),
        )
        if basis.n == n:
            return basis
    raise ParameterError("modes", n, "gives too few independent layered functions")


def _legendre_raw(degree: int):
    """Legendre polynomials P_0..P_degree of 2ξ − 1 and their first two derivatives in ξ."""
    eye = np.eye(degree + 1)
    derivatives = [eye]
    for _ in range(2):
        derivatives.append(np.array([np.polynomial.legendre.legder(c) for c in derivatives[-1]]))

    def raw(xi: np.ndarray, d: int = 0) -> np.ndarray:
        z = 2.0 * np.asarray(xi, dtype=float) - 1.0
        coefficients = derivatives[d]
        return (2.0**d) * np.polynomial.legendre.legval(z, coefficients.T).T

    return raw


def _legendre(n: int, widths: LayerWidths | None) -> Basis:
    if n < 2:
        raise ParameterError("modes", n, "must be >= 2 for the legendre basis")
    raw = _legendre_raw(n + 3)  # n + 4 polynomials, 4 end conditions
    narrowest = 1.0 / (n + 4) ** 2  # Legendre nodes crowd the ends like 1/n²
    return _from_raw(
        "legendre",
        n,
        raw,
        narrowest,
        n + 4,
        f"polynomials of degree <= {n + 3} with clamped ends (Shen's Legendre basis)",
    )


BASES: dict[str, Callable[[int, LayerWidths | None], Basis]] = {
    "clamped": _clamped,
    "sine": _sine,
    "layered": _layered,
    "legendre": _legendre,
}


@functools.lru_cache(maxsize=64)
def make_basis(name: str, n: int, widths: LayerWidths | None = None) -> Basis:
    """The basis ``name`` of :data:`BASES` with n functions (built once per arguments)."""
    if name not in BASES:
        raise ParameterError("basis", name, "must be one of " + ", ".join(sorted(BASES)))
    if not isinstance(n, int) or isinstance(n, bool) or not 1 <= n <= MAX_MODES:
        raise ParameterError(
            "modes", n, f"must be a whole number from 1 to {MAX_MODES} (dense n x n matrices)"
        )
    return BASES[name](n, widths)

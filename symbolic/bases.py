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
    "CONVERGENCE_MODES",
    "DEFAULT_MODES",
    "MAX_MODES",
    "OPTIMAL_MODES",
    "REDUCED_PARENT_MODES",
    "STIFF_BASES",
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
    """The layered basis's raw functions: e^(−ξ/δ), e^(−(1−ξ)/δ), then sin(iπξ) and
    cos((i−1)πξ) interleaved (sin π, cos 0, sin 2π, cos π, ...) up to ``sines`` sines and
    ``cosines`` cosines; derivative d ≤ 2. The order is the order of preference."""
    xi = np.asarray(xi, dtype=float)[:, None]
    ks = np.arange(1, sines + 1) * np.pi
    kc = np.arange(0, cosines) * np.pi
    s = [np.sin(ks * xi), ks * np.cos(ks * xi), -(ks**2) * np.sin(ks * xi)][d]
    c = [np.cos(kc * xi), -kc * np.sin(kc * xi), -(kc**2) * np.cos(kc * xi)][d]
    e0, e1 = np.exp(-xi / deltas), np.exp(-(1 - xi) / deltas)
    l0 = [e0, -e0 / deltas, e0 / deltas**2][d]
    l1 = [e1, e1 / deltas, e1 / deltas**2][d]
    trig = np.empty((xi.shape[0], sines + cosines))
    both = min(sines, cosines)
    trig[:, 0 : 2 * both : 2], trig[:, 1 : 2 * both : 2] = s[:, :both], c[:, :both]
    trig[:, 2 * both :] = s[:, both:] if sines > both else c[:, both:]
    return np.hstack([l0, l1, trig])


# Directions of the raw span whose singular value (unit-norm raw functions) is below this
# fraction of the largest are dropped: near-dependent combinations would amplify round-off
# by its inverse.
INDEPENDENCE = 1e-7


def _orthonormal_clamped(
    raw: Callable[[np.ndarray, int], np.ndarray],
    nodes: np.ndarray,
    weights: np.ndarray,
) -> np.ndarray:
    """Coefficients T (raw -> basis): the raw span restricted to ψ = ψ' = 0 at both ends,
    L2-orthonormal, rotated so
    that F is diagonal (ascending). The weighted samples of the unit-norm raw functions are
    decomposed directly (SVD), not their Gram matrix, whose eigenvectors lose accuracy as
    the square of the condition number: the basis is orthonormal to round-off. Directions
    below :data:`INDEPENDENCE` are never kept."""
    root = np.sqrt(weights)[:, None]
    samples = root * raw(nodes, 0)
    scale = 1.0 / np.linalg.norm(samples, axis=0)
    ends = np.array([0.0, 1.0])
    constraints = np.vstack([raw(ends, 0), raw(ends, 1)]) * scale
    _, s, vt = np.linalg.svd(constraints)
    rank = int(np.sum(s > 1e-12 * s[0]))
    Z = scale[:, None] * vt[rank:].T
    _, s, vt = np.linalg.svd(samples @ Z, full_matrices=False)
    keep = int(np.sum(s > INDEPENDENCE * s[0]))
    T = Z @ (vt[:keep].T / s[:keep])
    _, s, vt = np.linalg.svd(samples @ T, full_matrices=False)  # again, for the round-off
    T = T @ (vt.T / s)
    P2 = raw(nodes, 2) @ T
    F = P2.T @ (weights[:, None] * P2)
    _, U = np.linalg.eigh(0.5 * (F + F.T))
    return T @ U


def _layered_parts(n: int, widths: LayerWidths) -> tuple[int, np.ndarray]:
    """Trigonometric functions to start from and the widths of an n-function layered
    basis: 2 widths, one more every 9 functions above 8, at most 5; n + 4 raw functions
    in all (the 4 end conditions remove 4)."""
    count = int(np.clip(2 + (n - 8) // 9, 2, 5))
    return n + 4 - 2 * count, widths.widths(count)


def _basis_from(name: str, raw, T: np.ndarray, nodes, weights, description: str) -> Basis:
    def evaluate(xi: np.ndarray, d: int = 0) -> np.ndarray:
        return raw(xi, d) @ T

    P2 = evaluate(nodes, 2)
    bending = np.einsum("pi,p,pi->i", P2, weights, P2)
    return Basis(name, T.shape[1], evaluate, bending, nodes, weights, True, description, True)


def _from_raw(name: str, n: int, raw, narrowest: float, finest: int, description: str) -> Basis:
    nodes, weights = graded_quadrature(narrowest, finest)
    T = _orthonormal_clamped(raw, nodes, weights)[:, :n]
    return _basis_from(name, raw, T, nodes, weights, description)


def _layered(n: int, widths: LayerWidths | None) -> Basis:
    """Raw functions in a fixed order (layers, then sines and cosines by frequency); when
    some are near-dependent (dropped), trigonometric ones are added one at a time until the
    span has n directions. Adding one function adds at most one direction, so no direction
    is ever cut off, and the span at n + 1 contains the span at n for the same widths: the
    frequencies converge monotonically in n (Rayleigh-Ritz) between changes of the width
    count."""
    if widths is None:
        raise ParameterError("basis", "layered", "needs the trip's range of layer widths")
    if n < 6:
        raise ParameterError("modes", n, "must be >= 6 for the layered basis")
    start, deltas = _layered_parts(n, widths)
    for trig in range(start, start + n + 1):
        sines, cosines = (trig + 1) // 2, trig // 2

        def raw(xi: np.ndarray, d: int = 0, s=sines, c=cosines) -> np.ndarray:
            return _raw(xi, s, c, deltas, d)

        description = f"{sines} sines, {cosines} cosines, layers of widths " + ", ".join(
            f"{d:.2g}" for d in deltas
        )
        nodes, weights = graded_quadrature(float(deltas.min()), max(sines, 8))
        T = _orthonormal_clamped(raw, nodes, weights)
        if T.shape[1] == n:
            return _basis_from("layered", raw, T, nodes, weights, description)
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


# The number of functions a command uses when none is given, by basis. Simulations: an n
# at which the paper's prototype trip is within 1 % in displacement and 0.1 % in energy of
# the converged solution with a margin (layered 22: 0.61 %, 0.026 %; 20 gives 0.84 %, 18
# misses with 1.06 %; the band needs 18), for
# clamped the paper's 30 (which converges the energy only), for legendre the band's 40.
# The optimal profile's NLP needs E(T) only: layered 18 (the planned gain is the same as at
# 12 to 0.01 points). Convergence studies: a sequence up to about twice the default.
# benchmarks/RESULTS.md has the measurements.
DEFAULT_MODES = {"clamped": 30, "layered": 22, "legendre": 40, "sine": 30}
# the bases whose functions are narrower than the cable's layer (Basis.stiff)
STIFF_BASES = frozenset({"layered", "legendre"})
# the parent of a reduced model (symbolic/reduced.py), whose cost is at build time only:
# layered 40 converges its lowest 22 frozen frequencies to 0.1 % on the paper's trips, so
# that the default 20 kept modes are the converged ones (at 22 only the lowest 12 are)
REDUCED_PARENT_MODES = {"layered": 40}
OPTIMAL_MODES = {"clamped": 30, "layered": 18, "legendre": 40, "sine": 30}
CONVERGENCE_MODES = {
    "clamped": (10, 20, 30, 40, 60, 100, 150),
    "layered": (12, 18, 22, 26, 34, 44),
    "legendre": (20, 40, 60, 90, 120),
    "sine": (10, 20, 30, 40, 60, 100, 150),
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

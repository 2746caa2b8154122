"""Chebyshev interpolants of tables in the cable's length: a smooth (C-infinity) fit in l of
many entries at once, evaluated as numbers or as a CasADi expression (so IPOPT's Hessians
and generated C see one polynomial, not a piecewise one)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

__all__ = ["ChebyshevTable", "fit_chebyshev"]


@dataclass(frozen=True)
class ChebyshevTable:
    """Σ_k c_k T_k(s) of every entry, s = (2l − (lo + hi)) / (hi − lo) on ``range_m``
    (with log l, log lo and log hi in place of l, lo and hi when ``log``);
    ``coefficients`` (degree + 1, entries); ``error``: the largest error at the midpoints
    between the fit's nodes, relative to each entry's largest value."""

    range_m: tuple[float, float]
    coefficients: np.ndarray
    error: float
    log: bool = False

    @property
    def degree(self) -> int:
        return self.coefficients.shape[0] - 1

    def variable(self, length_m: Any) -> Any:
        lo, hi = self.range_m
        if self.log:
            log = ca.log if _casadi(length_m) else np.log
            lo, hi, length_m = np.log(lo), np.log(hi), log(length_m)
        return (2 * length_m - (lo + hi)) / (hi - lo)

    def values(self, length_m: np.ndarray) -> np.ndarray:
        """The entries at each length, (N, entries)."""
        s = self.variable(np.atleast_1d(np.asarray(length_m, dtype=float)))
        return np.polynomial.chebyshev.chebvander(s, self.degree) @ self.coefficients

    def expression(self, length_m: Any, coefficients: Any | None = None) -> Any:
        """The entries at ``length_m`` (CasADi), a column: one matrix-vector product with
        the polynomials T_0..T_d of the recurrence; ``coefficients`` (an expression of the
        same shape) in place of the table's own."""
        s = self.variable(length_m)
        T = [1, s]
        for _ in range(2, self.degree + 1):
            T.append(2 * s * T[-1] - T[-2])
        T = ca.vertcat(*T[: self.degree + 1])
        if coefficients is not None:
            return ca.mtimes(coefficients.T, T)
        # sparse: a block of a lower degree than the table costs only its own terms
        return ca.mtimes(ca.sparsify(ca.DM(self.coefficients.T)), T)

    def derivative(self) -> ChebyshevTable:
        """The table of d/ds of every entry (ds/dl = 2 / (hi − lo), or 2 / (l (log hi −
        log lo)) when ``log``)."""
        coef = np.polynomial.chebyshev.chebder(self.coefficients)
        return ChebyshevTable(self.range_m, coef, self.error, self.log)


def fit_chebyshev(
    values: Callable[[np.ndarray], np.ndarray],
    range_m: tuple[float, float],
    *,
    nodes: int = 64,
    cut: float = 1e-11,
    log: bool = False,
    error_of: str = "entry",
    max_degree: int | None = None,
) -> ChebyshevTable:
    """The interpolant of ``values(l) -> (N, entries)`` on ``range_m`` at ``nodes``
    Chebyshev nodes (in log l when ``log``), its series cut where the coefficients fall
    below ``cut`` of the largest (and at ``max_degree``), checked at the ``nodes - 1`` midpoints between the nodes:
    ``error`` relative to each entry's largest value (``error_of="entry"``) or to the
    table's (``"table"``)."""
    lo, hi = (np.log(r) for r in range_m) if log else range_m

    def at(s: np.ndarray) -> np.ndarray:
        lengths = lo + (hi - lo) * (s + 1) / 2
        return np.asarray(values(np.exp(lengths) if log else lengths), dtype=float)

    theta = np.pi * (np.arange(nodes) + 0.5) / nodes
    table = at(np.cos(theta))
    coef = (2 / nodes) * np.cos(np.outer(np.arange(nodes), theta)) @ table
    coef[0] /= 2
    size = np.abs(coef).max(axis=1)
    kept = np.nonzero(size > cut * size.max())[0]
    degree = int(kept.max()) if kept.size else 0  # an all-zero table is the constant 0
    if max_degree is not None:
        degree = min(degree, max_degree)
    coef = coef[: degree + 1]
    check = np.cos(np.pi * np.arange(1, nodes) / nodes)
    exact = at(check)
    fitted = np.polynomial.chebyshev.chebval(check, coef).T
    scale = np.abs(exact).max(axis=0) if error_of == "entry" else np.abs(exact).max()
    error = float(np.max(np.abs(fitted - exact) / (scale + 1e-300)))
    return ChebyshevTable((float(range_m[0]), float(range_m[1])), coef, error, log)


def _casadi(value: Any) -> bool:
    return type(value).__module__.startswith("casadi")

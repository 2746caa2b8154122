"""The two-stage Gauss-Legendre method (order 4, A-stable, symplectic): the one copy of its
Butcher tableau and of its step, which every Gauss step of the project takes: the
simulator's, the NLP's, the transition matrix's and the sway objective's.

c_i = ½ ∓ √3/6 are the stage times as fractions of a step, a_ij the stage weights and
b_i = ½ the weights of the update. :func:`gauss_next` is the step of the cable's linear
second-order system, written once over a few array operations (:data:`CASADI` for
expressions, :data:`NUMPY` for numbers, batched over leading axes)."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

__all__ = [
    "CASADI",
    "GAUSS_A",
    "GAUSS_B",
    "GAUSS_C",
    "NUMPY",
    "Algebra",
    "gauss_next",
    "gauss_points",
]

_R = math.sqrt(3) / 6
GAUSS_C = (0.5 - _R, 0.5 + _R)
GAUSS_A = ((0.25, 0.25 - _R), (0.25 + _R, 0.25))
GAUSS_B = (0.5, 0.5)


@dataclass(frozen=True)
class Algebra:
    """The operations of :func:`gauss_next` on one kind of array: ``rows(x, lo, hi)``
    (rows lo to hi of each matrix), ``height`` (its number of rows), ``eye``, ``hcat`` and
    ``vcat`` (lists of blocks), ``mtimes``, and ``solve(A, b, solver)``."""

    rows: Callable[[Any, int | None, int | None], Any]
    height: Callable[[Any], int]
    eye: Callable[[int], Any]
    hcat: Callable[[list], Any]
    vcat: Callable[[list], Any]
    mtimes: Callable[[Any, Any], Any]
    solve: Callable[[Any, Any, str], Any]


CASADI = Algebra(
    rows=lambda x, lo, hi: x[lo:hi, :],
    height=lambda x: x.size1(),
    eye=ca.DM.eye,
    hcat=lambda blocks: ca.horzcat(*blocks),
    vcat=lambda blocks: ca.vertcat(*blocks),
    mtimes=ca.mtimes,
    solve=lambda A, b, solver: ca.solve(A, b, solver, {}),
)
# numbers, each matrix a stack over the leading axes (one step per entry); LAPACK's LU
NUMPY = Algebra(
    rows=lambda x, lo, hi: x[..., lo:hi, :],
    height=lambda x: x.shape[-2],
    eye=np.eye,
    hcat=lambda blocks: np.concatenate(blocks, axis=-1),
    vcat=lambda blocks: np.concatenate(blocks, axis=-2),
    mtimes=np.matmul,
    solve=lambda A, b, solver: np.linalg.solve(A, b),
)


def gauss_next(
    x: Any,
    K: list,
    G: list,
    h: Any,
    f: list | None = None,
    solver: str = "qr",
    algebra: Algebra = CASADI,
) -> Any:
    """One step of the two-stage Gauss-Legendre method (order 4, A-stable, with
    |R(iy)| = 1: the stiff boundary-layer modes of a layered basis neither grow nor damp,
    and the step is set by the accuracy of the low modes) for ẋ = [[0, I], [−K_j, −G_j]] x
    (+ [0, f_j]) at the two Gauss points j: a CasADi expression, or with
    ``algebra=NUMPY`` numbers (x, K_j and G_j then stacks of matrices over leading axes;
    x may hold several states as columns, 2n x m).

    The stages are reduced to their velocities:
    V_i + h Σ_j a_ij G_j V_j + h² Σ_j Σ_l a_ij a_jl K_j V_l = v − h Σ_j a_ij K_j q
    (+ h Σ_j a_ij f_j), a 2n x 2n dense solve (CasADi's ``solver``); Q_i = q + h Σ_j a_ij V_j."""
    o = algebra
    n = o.height(x) // 2
    q, v = o.rows(x, None, n), o.rows(x, n, None)
    a = GAUSS_A
    I = o.eye(n)
    blocks, rhs = [], []
    for i in range(2):
        row = []
        for m in range(2):
            block = h * a[i][m] * G[m] + h**2 * sum(a[i][j] * a[j][m] * K[j] for j in range(2))
            row.append(block + (I if i == m else 0))
        blocks.append(o.hcat(row))
        rhs_i = v - h * sum(a[i][j] * o.mtimes(K[j], q) for j in range(2))
        if f is not None:
            rhs_i = rhs_i + h * (a[i][0] * f[0] + a[i][1] * f[1])
        rhs.append(rhs_i)
    V = o.solve(o.vcat(blocks), o.vcat(rhs), solver)
    Vs = [o.rows(V, None, n), o.rows(V, n, None)]
    Qs = [q + h * (a[i][0] * Vs[0] + a[i][1] * Vs[1]) for i in range(2)]
    q_next = q + h / 2 * (Vs[0] + Vs[1])
    v_next = v - h / 2 * sum(o.mtimes(K[i], Qs[i]) + o.mtimes(G[i], Vs[i]) for i in range(2))
    if f is not None:
        v_next = v_next + h / 2 * (f[0] + f[1])
    return o.vcat([q_next, v_next])


def gauss_points(start_s: np.ndarray, h: float) -> np.ndarray:
    """The two Gauss points t + c_i h of each step of length h starting at ``start_s``, in
    turn (2N)."""
    out = np.empty(2 * start_s.size)
    out[0::2], out[1::2] = start_s + GAUSS_C[0] * h, start_s + GAUSS_C[1] * h
    return out

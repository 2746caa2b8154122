"""The fourth-order Magnus method on the reduced model: an exponential step, exact for
frozen coefficients and stable at any length.

The reduced model (:mod:`symbolic.reduced`) is linear in its state, x' = A(t) x + b(t),
x = (η, η̇): A(t) is the Jacobian of :meth:`ReducedModel.xdot` under the car's motion and
b(t) the force of the moving ends (zero when they stand still). With the augmented state
z = (x, 1) and Ã = [[A, b], [0, 0]], one step of length h from t is

    z(t + h) = exp(Ω) z(t),   Ω = h/2 (Ã_1 + Ã_2) + (√3/12) h² [Ã_2, Ã_1],

Ã_i at the two Gauss points t + (1/2 ∓ √3/6) h (Iserles and Nørsett's fourth-order
truncation of the Magnus series). A step may span several periods of the kept modes; the
error then stays bounded but falls as h⁴ only once hω_m is below about π.
The exponentials of all the steps are taken at once (:func:`expm`); the trip is then a
product of transition matrices. It runs in numpy with no integrator and no error control:
its accuracy against the converged model is measured in ``benchmarks/RESULTS.md``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import casadi as ca
import numpy as np

from hoistcable.symbolic.arrays import call, mapped
from hoistcable.symbolic.gauss import gauss_points

__all__ = [
    "STAGE_INPUTS",
    "expm",
    "magnus_exponents",
    "propagate",
    "stage_function",
    "transitions",
]

STAGE_INPUTS = ("motion", "ends")

# Higham (2005), "The scaling and squaring method for the matrix exponential revisited":
# the [13/13] Padé approximant's coefficients and the 1-norm up to which it is exact to
# double precision
_PADE13 = (
    64764752532480000.0,
    32382376266240000.0,
    7771770303897600.0,
    1187353796428800.0,
    129060195264000.0,
    10559470521600.0,
    670442572800.0,
    33522128640.0,
    1323241920.0,
    40840800.0,
    960960.0,
    16380.0,
    182.0,
    1.0,
)
_THETA13 = 5.371920351148152


# matrices a batch of expm: a batch of small matrices that stays in the cache (twice as
# fast at 40 x 40 as one batch of a thousand)
_EXPM_BATCH = 64
# steps whose stage values are computed in one call (their transitions take 13 MB at m = 20)
_BLOCK_STEPS = 1024


def expm(M: np.ndarray) -> np.ndarray:
    """exp of each matrix of a stack (..., k, k): the [13/13] Padé approximant with scaling
    and squaring (Higham 2005), each matrix scaled by its own power of two."""
    M = np.asarray(M, dtype=float)
    shape = M.shape
    M = M.reshape(-1, shape[-1], shape[-1])
    out = np.empty_like(M)
    for first in range(0, M.shape[0], _EXPM_BATCH):
        out[first : first + _EXPM_BATCH] = _expm_batch(M[first : first + _EXPM_BATCH])
    return out.reshape(shape)


def _expm_batch(M: np.ndarray) -> np.ndarray:
    """:func:`expm` of a stack (N, k, k) at once."""
    norms = np.abs(M).sum(axis=-2).max(axis=-1)
    with np.errstate(divide="ignore"):
        s = np.maximum(0, np.ceil(np.log2(norms / _THETA13))).astype(int)
    X = M / (2.0**s)[:, None, None]
    b = _PADE13
    X2 = X @ X
    X4 = X2 @ X2
    X6 = X4 @ X2
    # U = X [X6 (b13 X6 + b11 X4 + b9 X2) + b7 X6 + b5 X4 + b3 X2 + b1 I], V the even terms
    U = X @ _pade_half(X2, X4, X6, b[1::2])
    V = _pade_half(X2, X4, X6, b[0::2])
    E = np.linalg.solve(V - U, V + U)
    for k in range(int(s.max(initial=0))):
        more = np.flatnonzero(s > k)
        if more.size == s.size:
            E = E @ E
        else:
            E[more] = E[more] @ E[more]
    return E


def _pade_half(X2: np.ndarray, X4: np.ndarray, X6: np.ndarray, c: tuple) -> np.ndarray:
    """X6 (c6 X6 + c5 X4 + c4 X2) + c3 X6 + c2 X4 + c1 X2 + c0 I, for the odd or the even
    coefficients of the [13/13] Padé approximant."""
    high = c[6] * X6
    high += c[5] * X4
    high += c[4] * X2
    out = X6 @ high
    out += c[3] * X6
    out += c[2] * X4
    out += c[1] * X2
    diagonal = np.arange(X2.shape[-1])
    out[:, diagonal, diagonal] += c[0]
    return out


def stage_function(reduced: Any, *, with_ends: bool) -> ca.Function:
    """``magnus_stage(motion, ends) -> (A, b)``: the Jacobian of the reduced right-hand side
    in x (2m x 2m) and its value at x = 0 (the ends' force), under motion = (l, l̇, l̈) and the
    six END_INPUTS (ignored when ``with_ends`` is false). Exact: the model is linear in x."""
    x = ca.SX.sym("x", 2 * reduced.m)
    motion, ends = ca.SX.sym("motion", 3), ca.SX.sym("ends", 6)
    xdot = reduced.xdot(x, motion, ends if with_ends else None)
    A = ca.jacobian(xdot, x)
    b = ca.substitute(xdot, x, ca.DM.zeros(x.shape))
    return ca.Function(
        "magnus_stage",
        [motion, ends],
        [ca.densify(A), ca.densify(b)],
        list(STAGE_INPUTS),
        ["A", "b"],
    )


def _augmented(A: np.ndarray, b: np.ndarray | None) -> np.ndarray:
    """[[A, b], [0, 0]] of each stage (N, k + 1, k + 1), or A itself without b."""
    if b is None:
        return A
    N, k = A.shape[0], A.shape[1]
    out = np.zeros((N, k + 1, k + 1))
    out[:, :k, :k] = A
    out[:, :k, k] = b
    return out


def magnus_exponents(A1: np.ndarray, A2: np.ndarray, h: float | np.ndarray) -> np.ndarray:
    """Ω of each step (module docstring) from Ã at its two Gauss points (N, k, k) and its
    length h (one, or N)."""
    h = np.asarray(h, dtype=float).reshape(-1, 1, 1) if np.ndim(h) else float(h)
    return h / 2 * (A1 + A2) + (np.sqrt(3) / 12) * h**2 * (A2 @ A1 - A1 @ A2)


def _stages(
    stage: ca.Function, motion: np.ndarray, ends: np.ndarray | None
) -> tuple[np.ndarray, np.ndarray]:
    """A (N, 2m, 2m) and Ã (N, k, k) at the N stage points of ``motion`` (3 x N) and
    ``ends`` (6 x N, or None for fixed ends)."""
    count = motion.shape[1]
    k = stage.size1_out(0)
    inputs = (motion, np.zeros((6, count)) if ends is None else ends)
    A_wide, b = call(mapped(stage, count), *inputs)
    # the mapped A is k x (k count): its columns A_0, A_1, ... side by side
    A_T = A_wide.T.reshape(count, k, k)
    A = A_T.transpose(0, 2, 1)
    return A, _augmented(A, None if ends is None else b.T)


def transitions(
    stage: ca.Function, motion: np.ndarray, ends: np.ndarray | None, h: float
) -> np.ndarray:
    """exp(Ω) of every step (N, k, k), k = 2m (+ 1 with the ends): ``motion`` (3 x 2N) and
    ``ends`` (6 x 2N) at the two Gauss points of each step in turn, h the step."""
    A, Z = _stages(stage, motion, ends)
    steps = motion.shape[1] // 2
    out = np.empty((steps, Z.shape[1], Z.shape[1]))
    for first in range(0, steps, _EXPM_BATCH):
        rows = slice(2 * first, 2 * (first + _EXPM_BATCH))
        Omega = magnus_exponents(Z[rows][0::2], Z[rows][1::2], h)
        out[first : first + _EXPM_BATCH] = _balanced_expm(Omega, A[rows][0::2])
    return out


def propagate(
    stage: ca.Function,
    x0: np.ndarray,
    motion: Callable[[np.ndarray], np.ndarray],
    ends: Callable[[np.ndarray], np.ndarray] | None,
    start_s: float,
    h: float,
    steps: int,
    every: int,
) -> np.ndarray:
    """The reduced states after every ``every``-th of ``steps`` Magnus steps of length h
    from x0 at ``start_s`` (2m x steps / every): ``motion(t)`` (3 x N) and ``ends(t)``
    (6 x N) give the inputs at the stage times, taken a block of steps at a time."""
    x = np.append(x0, 1.0) if ends is not None else np.array(x0, dtype=float)
    out = []
    for first in range(0, steps, _BLOCK_STEPS):
        count = min(_BLOCK_STEPS, steps - first)
        t = gauss_points(start_s + h * np.arange(first, first + count), h)
        P = transitions(stage, motion(t), None if ends is None else ends(t), h)
        for j in range(count):
            x = P[j] @ x
            if (first + j + 1) % every == 0:
                out.append(x[: x0.size])
    return np.array(out).T.reshape(x0.size, -1)


def _balanced_expm(Omega: np.ndarray, A: np.ndarray) -> np.ndarray:
    """exp(Ω) of each step, taken in the coordinates (η, η̇/ω, 1), ω² the diagonal of the
    step's stiffness (−A's lower left block): there the blocks of Ω are all of the size
    hω, so the exponential needs a few squarings where the raw Ω (its block hK of size
    hω²) needs many."""
    m = A.shape[1] // 2
    scale = np.ones(Omega.shape[:2])
    omega = np.sqrt(np.abs(np.diagonal(A[:, m:, :m], axis1=1, axis2=2)))
    scale[:, m : 2 * m] = np.where(omega > 0, omega, 1.0)
    ratio = scale[:, None, :] / scale[:, :, None]
    return _expm_batch(Omega * ratio) / ratio

"""The Galerkin-discretised equations of the translating, tensioned beam (Sec. 7, Eq. 58,
Appendix B), derived anew from Eq. (1): a separate transcription in the paper's matrices,
kept so that tests and benchmarks can hold the cable model that the toolkit runs
(:mod:`symbolic.cable`) against it.

With y = l^(-1/2) Σ q_i ψ_i(ξ), ξ = x/l (Eqs. 54-55), the material derivative D/Dt =
∂t + l̇ ∂x of Eq. (1) becomes Dy/Dt = l^(-1/2) [w_t + (l̇/l) L w] with w = Σ q_i ψ_i and
L w = (1 − ξ) w' − w/2 (Eq. 57). Projecting on l^(-1/2) ψ_k over 0 < x < l:

    ρ q̈ + 2ρ (l̇/l) A q̇ + [ρ (l̈/l − l̇²/l²) A + ρ (l̇/l)² (I/4 − C)
                           + ρ (e g − l̈)/l E + T0a/l² D + EI/l⁴ F] q = 0,

with the integrals A = B − I/2, C, D, E, F of :mod:`symbolic.trial_functions`. These are
M, G, K, H of Eqs. (B.6)-(B.9), with the primes of docs/errata.md. The energy
E = ½ ∫ [ρ (Dy/Dt)² + T y_x² + EI y_xx²] dx is ½ [q̇ᵀ M q̇ + q̇ᵀ R q + qᵀ S q] (Eq. 61,
B.10-B.11, with docs/errata.md's q̇ᵀ R q and l̇² in S).
"""

from __future__ import annotations

import functools

import casadi as ca

from hoistcable.symbolic.trial_functions import ModalIntegrals, modal_integrals

__all__ = [
    "MOTION_INPUTS",
    "PARAMETER_NAMES",
    "energy_function",
    "modal_ode",
    "ode_coefficients",
    "system_matrices",
]

PARAMETER_NAMES = ("rho", "EI", "g", "e")
MOTION_INPUTS = ("l", "l_dot", "l_ddot", "T0a")


def _symbols(sym: type) -> tuple:
    l, l_dot, l_ddot, T0a = (sym.sym(name) for name in MOTION_INPUTS)
    p = sym.sym("p", len(PARAMETER_NAMES))
    return l, l_dot, l_ddot, T0a, p


def ode_coefficients(l, l_dot, l_ddot, T0a, p) -> dict:
    """The scalar coefficients of the constant matrices in Eq. (58) (and ρ), p = (ρ, EI, g, e)."""
    rho, EI, g, e = (p[i] for i in range(4))
    alpha = l_dot / l
    return {
        "G": 2 * rho * alpha,  # x A, Eq. (B.7)
        "H": rho * (l_ddot / l - alpha**2),  # x A, Eq. (B.9)
        "K_I": rho * alpha**2 / 4,  # Eq. (B.8)
        "K_C": -rho * alpha**2,
        "K_E": rho * (e * g - l_ddot) / l,
        "K_D": T0a / l**2,
        "K_F": EI / l**4,
        "rho": rho,
    }


@functools.lru_cache(maxsize=16)
def system_matrices(n: int) -> ca.Function:
    """``matrices(l, l_dot, l_ddot, T0a, p) -> (M, G, K, H, R, S)`` of Eqs. (58) and (61) as
    SX expressions; p = (ρ, EI, g, e). For checking and export; the ODE uses
    :func:`modal_ode`, which never forms them."""
    m: ModalIntegrals = modal_integrals(n)
    l, l_dot, l_ddot, T0a, p = _symbols(ca.SX)
    k = ode_coefficients(l, l_dot, l_ddot, T0a, p)
    I = ca.DM.eye(n)
    A, C, D, E, F = (ca.DM(x) for x in (m.A, m.C, m.D, m.E, m.F))
    M = k["rho"] * I
    G = k["G"] * A
    K = k["K_I"] * I + k["K_C"] * C + k["K_E"] * E + k["K_D"] * D + k["K_F"] * F
    H = k["H"] * A
    R = k["G"] * A  # Eq. (B.10): −ρ l̇/l I + 2ρ l̇/l B = 2ρ (l̇/l) A
    S = -k["K_I"] * I - k["K_C"] * C + k["K_E"] * E + k["K_D"] * D + k["K_F"] * F  # Eq. (B.11)
    return ca.Function(
        "matrices",
        [l, l_dot, l_ddot, T0a, p],
        [M, G, K, H, R, S],
        [*MOTION_INPUTS, "p"],
        ["M", "G", "K", "H", "R", "S"],
    )


def _dense_products(n: int, q, q_dot):
    m = modal_integrals(n)
    A, C, D, E = (ca.DM(x) for x in (m.A, m.C, m.D, m.E))
    z4 = ca.DM(m.bending)
    return (
        ca.mtimes(A, q),
        ca.mtimes(A, q_dot),
        ca.mtimes(C, q),
        ca.mtimes(D, q),
        ca.mtimes(E, q),
        z4 * q,
    )


@functools.lru_cache(maxsize=16)
def modal_ode(n: int) -> ca.Function:
    """``cable_ode(x, l, l_dot, l_ddot, T0a, p) -> xdot`` for the state x = (q, q̇), 2n.

    Built on MX with the constant matrices as dense matrix-vector products: only six
    scalar coefficients depend on time, so the graph stays small for large n.
    """
    x = ca.MX.sym("x", 2 * n)
    l, l_dot, l_ddot, T0a, p = _symbols(ca.MX)
    q, q_dot = x[:n], x[n:]
    k = ode_coefficients(l, l_dot, l_ddot, T0a, p)
    Aq, Aqd, Cq, Dq, Eq, Fq = _dense_products(n, q, q_dot)
    force = (
        k["G"] * Aqd
        + k["H"] * Aq
        + k["K_I"] * q
        + k["K_C"] * Cq
        + k["K_E"] * Eq
        + k["K_D"] * Dq
        + k["K_F"] * Fq
    )
    q_ddot = -force / k["rho"]
    return ca.Function(
        "cable_ode",
        [x, l, l_dot, l_ddot, T0a, p],
        [ca.vertcat(q_dot, q_ddot)],
        ["x", *MOTION_INPUTS, "p"],
        ["xdot"],
    )


@functools.lru_cache(maxsize=16)
def energy_function(n: int) -> ca.Function:
    """``energy(x, l, l_dot, l_ddot, T0a, p) -> E`` of Eq. (61) [J]."""
    x = ca.MX.sym("x", 2 * n)
    l, l_dot, l_ddot, T0a, p = _symbols(ca.MX)
    q, q_dot = x[:n], x[n:]
    k = ode_coefficients(l, l_dot, l_ddot, T0a, p)
    Aq, _, Cq, Dq, Eq, Fq = _dense_products(n, q, q_dot)
    Sq = -k["K_I"] * q - k["K_C"] * Cq + k["K_E"] * Eq + k["K_D"] * Dq + k["K_F"] * Fq
    energy = 0.5 * (k["rho"] * ca.dot(q_dot, q_dot) + k["G"] * ca.dot(q_dot, Aq) + ca.dot(q, Sq))
    return ca.Function(
        "energy", [x, l, l_dot, l_ddot, T0a, p], [energy], ["x", *MOTION_INPUTS, "p"], ["E"]
    )

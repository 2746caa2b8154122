"""The cable model: one object that owns the physics of the n-mode Galerkin model of Eq. (1)
and gives every function the simulator, the NLP, the export and the native kernel use.

With y = l^(-1/2) Σ q_i ψ_i(ξ), ξ = x/l (Eqs. 54-55) and D/Dt = ∂t + l̇ ∂x, Eq. (1) reads
ρ D²y/Dt² − (T y_x)_x + EI y_xxxx = 0 with T = T0a(t) + ρ (e g − l̈)(l − x) (Eq. 53).
Projecting on l^(-1/2) ψ_k (``symbolic/galerkin.py`` has the derivation):

    ρ q̈ + ρ c_G A q̇ + ρ [c_H A + c_I I + c_C C + c_E E + c_D D + c_F F] q = 0,

with A = B − I/2, B = ∫(1−ξ) ψ_k ψ_i', C = ∫(1−ξ)² ψ_k' ψ_i', D = ∫ ψ_k' ψ_i',
E = ∫(1−ξ) ψ_k' ψ_i', F = ∫ ψ_k'' ψ_i'' (diagonal for every basis of
:mod:`symbolic.bases`) and the seven coefficients of :data:`COEFFICIENTS`.

Energy (Eq. 61): E = ½ ∫ [ρ (Dy/Dt)² + T y_x² + EI y_xx²] dx. Its rate, from Eq. (1) with
y = y_x = 0 at x = 0 and x = l(t) (so Dy/Dt = 0 at both ends, (Dy/Dt)_x = l̇ y_xx at 0 and
0 at l), integrating by parts and using DT/Dt = Ṫ0a − ρ l⃛ (l − x):

    dE/dt = −½ EI l̇ y_xx(0, t)² + ½ ∫_0^l [Ṫ0a − ρ l⃛ (l − x)] y_x² dx.

The first term is the power the sheave end feeds in as the cable is drawn over it (positive
while the cable shortens, l̇ < 0: the "unstable shortening" of Sec. 7); the second is the
work of the changing tension. At rest both vanish: E is constant.

Moving ends (building sway): the sheave end moves laterally by u_top(t), the car end by
u_car(t). With the shift s = u_top σ0(ξ) + u_car σ1(ξ), σ1 = 3ξ² − 2ξ³, σ0 = 1 − σ1 (whose
slopes vanish at both ends), y = s + w and w keeps the basis's end conditions. Since
Ds/Dt = u̇ σ + u α (1−ξ) σ' (α = l̇/l, Dξ/Dt = α (1 − ξ)),

    D²s/Dt² = ü σ + 2 u̇ α (1−ξ) σ' + u [α² (1−ξ)² σ'' + (l̈/l − 2α²)(1−ξ) σ'],
    (T s_x)_x = u/l² [T σ'' − ρ (e g − l̈) l σ'],  EI s_xxxx = 0,

and projecting ρ D²s/Dt² − (T s_x)_x on l^(-1/2) ψ_k gives the force on the right-hand
side, per unit ρ (sum over the two ends j, coefficients of :data:`COEFFICIENTS`):

    f_k = −l^(1/2) Σ_j [ü_j P0 + u̇_j c_G P1 + u_j (c_G²/4 P2 + (c_H − c_G²/4) P1
                         − c_D Q0 − c_E (Q1 − R))]_j,

P0 = ∫σ ψ_k, P1 = ∫(1−ξ) σ' ψ_k, P2 = ∫(1−ξ)² σ'' ψ_k, Q0 = ∫σ'' ψ_k,
Q1 = ∫(1−ξ) σ'' ψ_k, R = ∫σ' ψ_k (:attr:`CableModel.shift_projections`).

Damping (``damping_ratio`` ζ, default 0: the paper's undamped model, the same expressions
to the bit): modal, ζ in every mode of the rope at rest and at the current length,
C(l) = V diag(2ζ ω_n) Vᵀ = 2ζ K(l)^(1/2) for K(l) = c_E E + c_D D + c_F F at rest
(:meth:`CableModel.damping_matrix`). It acts on the dynamic part of the remainder,
q − q_ps, q_ps = g(l) (u_car − u_top) the rope's static shape for the ends' current offsets
(:meth:`CableModel.pseudo_static_remainder`, K q = f of the ends' tension terms at rest), so
a rigid or quasi-static sway is not damped:

    q̈ = [Eq. 58 and f] − C(l) [q̇ − g(l) (u̇_car − u̇_top)],

(the rate of q_ps at the current length; its change with l is left out). The frequency
domain of :mod:`symbolic.sway` solves the same operator, iω C (Q − Q_ps). CasADi
expressions take C(l) and g(l) from a Chebyshev fit over the system's travel
(:attr:`CableModel.damping_fit`, error stated there).

Inputs are named groups: ``x`` = (q, q̇) and ``motion`` = (l, l̇, l̈) at the same time, and
for moving ends ``ends`` = :data:`END_INPUTS`. The
tension law is the system's (Eq. 53 for the prototype, the band loop of Sec. 5.2 for the
model) or a named law of :data:`TENSION_LAWS`.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any

import casadi as ca
import numpy as np

from hoistcable.symbolic.bases import BASES, Basis, LayerWidths, make_basis
from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.gauss import gauss_next
from hoistcable.symbolic.parameters import System
from hoistcable.symbolic.tension import rope_tension, top_of_car_tension
from hoistcable.symbolic.trial_functions import ModalIntegrals, integrals_of

__all__ = [
    "COEFFICIENTS",
    "END_INPUTS",
    "MOTION_INPUTS",
    "TENSION_LAWS",
    "CableModel",
    "ModalIntegrals",
    "end_force_of",
    "gauss_next",
    "gauss_step_of_coefficients",
    "initial_state",
    "modal_integrals",
    "rk4_next",
    "shift_functions",
]

MOTION_INPUTS = ("l", "l_dot", "l_ddot")
GAUSS_LINEAR_SOLVER = "lapacklu"  # CasADi's linear solver of the Gauss step (see _gauss)
END_INPUTS = ("u_top", "u_top_dot", "u_top_ddot", "u_car", "u_car_dot", "u_car_ddot")


def shift_functions(xi: np.ndarray, derivative: int = 0) -> np.ndarray:
    """σ0 and σ1 of the moving ends (module docstring) at ξ, shape (len(ξ), 2)."""
    xi = np.asarray(xi, dtype=float)
    s1 = [3 * xi**2 - 2 * xi**3, 6 * xi - 6 * xi**2, 6 - 12 * xi, -12 + 0 * xi][derivative]
    s0 = (1 - s1) if derivative == 0 else -s1
    return np.stack([s0, s1], axis=1)


# The one table of the right-hand side: coefficient name, the matrix it multiplies and the
# vector that matrix acts on. q̈ = −Σ c · M v. The native kernel, the MX right-hand side and
# the energy are generated from it.
COEFFICIENTS = (
    ("G", "A", "q_dot"),  # 2 l̇/l, Eq. (B.7)
    ("H", "A", "q"),  # l̈/l − (l̇/l)², Eq. (B.9)
    ("I", "I", "q"),  # (l̇/l)²/4, Eq. (B.8)
    ("C", "C", "q"),  # −(l̇/l)²
    ("E", "E", "q"),  # (e g − l̈)/l
    ("D", "D", "q"),  # T0a/(ρ l²)
    ("F", "F", "q"),  # EI/(ρ l⁴)
)


def _constant_tension(tension_N: float) -> Callable[[System, Any, Any], Any]:
    def law(system: System, length_m: Any, length_ddot_m_s2: Any) -> Any:
        return tension_N + 0 * length_m

    return law


# name -> factory(**options) -> law(system, l, l̈) -> T0a
TENSION_LAWS: dict[str, Callable[..., Callable[[System, Any, Any], Any]]] = {
    "system": lambda: top_of_car_tension,
    "constant": _constant_tension,
}


@functools.lru_cache(maxsize=64)
def modal_integrals(basis: Basis) -> ModalIntegrals:
    """The integrals of ``basis`` with its own quadrature, computed once per basis."""
    return integrals_of(basis.n, basis.nodes, basis.weights, basis.evaluate, basis.bending)


def _casadi(value: Any) -> bool:
    return type(value).__module__.startswith("casadi")


def table_sum(c: list, matrices: list, vector: str) -> Any:
    """Σ c_k M_k over the terms of :data:`COEFFICIENTS` that act on ``vector`` (``q`` or
    ``q_dot``), for coefficients and matrices in the table's order: CasADi, or numbers or
    arrays of one shape with NumPy matrices (then a stack of matrices over that shape)."""

    def term(ck: Any, M: Any) -> Any:
        if not isinstance(M, np.ndarray):
            return ck * M
        return ck * ca.DM(M) if _casadi(ck) else np.multiply.outer(ck, M)

    terms = [
        term(ck, M)
        for ck, M, (_, _, v) in zip(c, matrices, COEFFICIENTS, strict=True)
        if v == vector
    ]
    return sum(terms[1:], terms[0])


def coefficient_values(l, l_dot, l_ddot, T0a, rho, EI, g, e) -> dict[str, Any]:
    """The seven coefficients of :data:`COEFFICIENTS` (numbers or CasADi), Eqs. (B.7)-(B.9)
    divided by ρ."""
    alpha = l_dot / l
    return {
        "G": 2 * alpha,
        "H": l_ddot / l - alpha**2,
        "I": alpha**2 / 4,
        "C": -(alpha**2),
        "E": (e * g - l_ddot) / l,
        "D": T0a / (rho * l**2),
        "F": EI / (rho * l**4),
    }


def initial_state(
    basis: Basis,
    length_m: float,
    car_speed_m_s: float,
    displacement: Callable[[np.ndarray], np.ndarray],
    velocity: Callable[[np.ndarray], np.ndarray] | None = None,
) -> np.ndarray:
    """x(0) = (q(0), q̇(0)) in ``basis`` from y(ξ l, 0) and y_t(ξ l, 0) given as functions
    of ξ (Eqs. 59-60, with the prime of Eq. 60 restored; the car may be moving at speed
    v = −l̇)."""
    xi, w = basis.nodes, basis.weights
    psi = basis.evaluate(xi, 0)
    root = np.sqrt(length_m)
    q0 = root * (psi.T @ (w * np.asarray(displacement(xi), dtype=float)))
    qd0 = np.zeros(basis.n)
    if velocity is not None:
        qd0 = root * (psi.T @ (w * np.asarray(velocity(xi), dtype=float)))
    X = modal_integrals(basis).X  # X[k, i] = ∫ ξ ψ_k ψ_i'
    v0 = car_speed_m_s
    qd0 = qd0 + v0 / length_m * (X.T @ q0) + v0 / (2 * length_m) * q0  # Eq. (60)
    return np.concatenate([q0, qd0])


def _number(value: Any) -> Any:
    """A parameter as a float, or as it is when it is a CasADi symbol (see :meth:`with_system`)."""
    return value if _casadi(value) else float(value)


class CableModel:
    """The n-mode model of a system's cable with a named basis and tension law.

    ``CableModel(system, modes, basis="clamped")``; ``tension="constant"`` with
    ``tension_N=T`` gives a uniform T0a and ``bending_stiffness_N_m2=0`` the string limit
    of the same cable (for the exact test cases). The model owns ρ, EI,
    g, e, the trial functions and their integrals, and every physical quantity derived from
    them: the tension along the rope (:meth:`tension_along`), its largest value over a trip
    (:meth:`largest_tension_N`), the frozen frequencies and their bound
    (:meth:`highest_frequency_bound_Hz`); its CasADi Functions are built once.

    ``basis`` is a name of :data:`BASES` or a :class:`Basis` itself (of ``modes``
    functions), which is then taken as it is.
    """

    def __init__(
        self,
        system: System,
        modes: int,
        basis: str | Basis = "clamped",
        *,
        tension: str = "system",
        bending_stiffness_N_m2: float | None = None,
        damping_ratio: float = 0.0,
        **tension_options: float,
    ) -> None:
        if not isinstance(system, System):
            raise ParameterError(
                "system", type(system).__name__, "must be a System (case.prototype or case.model)"
            )
        if isinstance(basis, Basis):
            if basis.n != modes:
                raise ParameterError("modes", modes, f"must be the basis's n = {basis.n}")
        elif basis not in BASES:
            raise ParameterError("basis", basis, "must be one of " + ", ".join(sorted(BASES)))
        if tension not in TENSION_LAWS:
            raise ParameterError(
                "tension", tension, "must be one of " + ", ".join(sorted(TENSION_LAWS))
            )
        self.system = system
        e = system.elevator
        self.linear_density_kg_m = _number(e.linear_density_kg_m)
        EI = e.bending_stiffness_N_m2 if bending_stiffness_N_m2 is None else bending_stiffness_N_m2
        self.bending_stiffness_N_m2 = _number(EI)
        numeric_EI = isinstance(self.bending_stiffness_N_m2, float)
        if numeric_EI and not (
            np.isfinite(self.bending_stiffness_N_m2) and self.bending_stiffness_N_m2 >= 0
        ):
            raise ParameterError(
                "bending_stiffness_N_m2", bending_stiffness_N_m2, "must be a finite number >= 0"
            )
        self.gravity_m_s2 = _number(e.gravity_m_s2)
        self.gravity_sign = int(e.gravity_sign)
        self.tension_law = TENSION_LAWS[tension](**tension_options)
        self.tension_name = tension
        self.tension_options = tuple(sorted(tension_options.items()))
        if isinstance(basis, Basis):
            self.basis: Basis = basis
        else:
            widths = self._layer_widths() if basis != "clamped" else None
            self.basis = make_basis(basis, modes, widths)
        if not self.basis.clamped and numeric_EI and self.bending_stiffness_N_m2 > 0:
            raise ParameterError(
                "basis",
                self.basis.name,
                "has pinned ends: only for a string (EI = 0); Eq. (52) clamps both ends",
            )
        self.n = modes
        self.integrals = modal_integrals(self.basis)
        if not (isinstance(damping_ratio, int | float) and 0 <= damping_ratio < 1):
            raise ParameterError("damping_ratio", damping_ratio, "must be a number in [0, 1)")
        self.damping_ratio = float(damping_ratio)

    def _layer_widths(self) -> LayerWidths:
        """ε = √(EI/T)/l at both ends of the cable, at l0 and l_end, car at rest (EI of the
        system)."""
        e = self.system.elevator
        EI = e.bending_stiffness_N_m2
        values = []
        for l in (e.initial_length_m, e.final_length_m):
            T0 = float(self.top_of_car_tension(l, 0.0))
            T_top = float(self.tension_along(l, 0.0, 0.0, top_of_car_tension_N=T0))
            values += [np.sqrt(EI / T) / l for T in (T0, T_top) if T > 0]
        if not values or EI <= 0:
            return LayerWidths(1e-3, 1e-3)
        return LayerWidths(min(values), max(values))

    def with_system(self, system: System) -> CableModel:
        """A new model of ``system`` with this model's basis (the same functions, integrals
        and layer widths), tension law and number of modes; ρ, EI, g, e and everything
        derived from them are the new system's (nothing is carried over). Its ρ, EI and
        tension inputs may be CasADi symbols (for Jacobians in them); its expressions
        (:meth:`xdot`, :meth:`energy_expression`, :meth:`rk4_expression`) then depend on
        those symbols."""
        if self.damping_ratio:
            raise ParameterError(
                "damping_ratio", self.damping_ratio, "needs numeric parameters: use 0 here"
            )
        return CableModel(
            system, self.n, self.basis, tension=self.tension_name, **dict(self.tension_options)
        )

    @property
    def name(self) -> str:
        return f"{self.system.name}, n = {self.n}, {self.basis.name} basis"

    def key(self) -> tuple:
        """What identifies the model (for caches)."""
        return (
            self.system,
            self.n,
            self.basis.name,
            self.tension_name,
            self.tension_options,
            self.bending_stiffness_N_m2,
            self.damping_ratio,
        )

    # -- coefficients and tension --------------------------------------------------------
    def top_of_car_tension(self, l: Any, l_ddot: Any) -> Any:
        """T0a(l, l̈) [N] by the model's tension law."""
        return self.tension_law(self.system, l, l_ddot)

    def tension_along(
        self, l: Any, l_ddot: Any, xi: Any, *, top_of_car_tension_N: Any | None = None
    ) -> Any:
        """T(ξ l) [N] along the rope, ξ = x/l from the sheave (Eq. 53 with the gravity sign),
        its top-of-car tension by the model's law unless ``top_of_car_tension_N`` is given;
        numbers, arrays (broadcast) or CasADi."""
        T0a = top_of_car_tension_N
        if T0a is None:
            T0a = self.top_of_car_tension(l, l_ddot)
        return rope_tension(self.system.elevator, T0a, l, l_ddot, xi)

    def largest_tension_N(self, lengths: int = 401) -> float:
        """The largest tension anywhere along the rope over any trip within the system's
        limits [N]: l from l_end to l0 (``lengths`` points, both ends included), |l̈| up to
        the elevator's a_max, by the model's tension law (Eq. 53 for the prototype, the
        band loop for the model). T is linear in l̈ and in x for every law, so l̈ = ±a_max
        and the two ends of the rope suffice."""
        e = self.system.elevator
        l = np.linspace(e.final_length_m, e.initial_length_m, lengths)
        a = e.max_acceleration_m_s2
        return float(
            max(np.max(self.tension_along(l, l_ddot, xi)) for l_ddot in (-a, a) for xi in (0, 1))
        )

    def highest_frequency_bound_Hz(self) -> float:
        """An upper bound on every frozen frequency of the model over any trip within the
        system's limits [Hz]: its highest frequency at the shortest length l_end under the
        uniform tension :meth:`largest_tension_N`. The stiffness's quadratic form
        ∫ T w_x² + EI w_xx² grows with T and every frequency falls with l, so no length
        and no tension of the trip gives a higher one (the motion's terms c_G, c_H, c_I,
        c_C are left out: at rest they vanish)."""
        e = self.system.elevator
        T = self.largest_tension_N()
        return float(self.frozen_frequencies_Hz(e.final_length_m, tension_N=T)[-1])

    def coefficients(self, l: Any, l_dot: Any, l_ddot: Any, T0a: Any | None = None) -> list:
        """The seven coefficients in the order of :data:`COEFFICIENTS` (numbers or CasADi)."""
        T0a = self.top_of_car_tension(l, l_ddot) if T0a is None else T0a
        c = coefficient_values(
            l,
            l_dot,
            l_ddot,
            T0a,
            self.linear_density_kg_m,
            self.bending_stiffness_N_m2,
            self.gravity_m_s2,
            self.gravity_sign,
        )
        return [c[name] for name, _, _ in COEFFICIENTS]

    def matrix(self, name: str) -> np.ndarray:
        """The constant matrix of :data:`COEFFICIENTS` named ``name`` (``I``: identity;
        ``F``: diag of the bending integrals)."""
        if name == "I":
            return np.eye(self.n)
        if name == "F":
            return np.diag(self.integrals.bending)
        return getattr(self.integrals, name)

    # -- CasADi functions ---------------------------------------------------------------
    def _acceleration(self, x, c) -> Any:
        n = self.n
        q, q_dot = x[:n], x[n:]
        vectors = {"q": q, "q_dot": q_dot}
        total = 0
        for k, (_, matrix, vector) in enumerate(COEFFICIENTS):
            if matrix == "I":
                product = vectors[vector]
            elif matrix == "F":
                product = ca.DM(self.integrals.bending) * vectors[vector]
            else:
                product = ca.mtimes(ca.DM(self.matrix(matrix)), vectors[vector])
            total = total + c[k] * product
        return -total

    @functools.cached_property
    def rhs(self) -> ca.Function:
        """``cable_ode(x, motion) -> xdot``, x = (q, q̇), motion = (l, l̇, l̈) (Eq. 58)."""
        x = ca.MX.sym("x", 2 * self.n)
        motion = ca.MX.sym("motion", 3)
        return ca.Function(
            "cable_ode", [x, motion], [self.xdot(x, motion)], ["x", "motion"], ["xdot"]
        )

    @functools.cached_property
    def rhs_with_ends(self) -> ca.Function:
        """``cable_ode_ends(x, motion, ends) -> xdot`` with the ends' lateral motion."""
        x = ca.MX.sym("x", 2 * self.n)
        motion = ca.MX.sym("motion", 3)
        ends = ca.MX.sym("ends", len(END_INPUTS))
        return ca.Function(
            "cable_ode_ends",
            [x, motion, ends],
            [self.xdot(x, motion, ends)],
            ["x", "motion", "ends"],
            ["xdot"],
        )

    @functools.cached_property
    def rhs_of_coefficients(self) -> ca.Function:
        """``cable_kernel(x, c) -> xdot`` with the seven coefficients as an input."""
        x = ca.MX.sym("x", 2 * self.n)
        c = ca.MX.sym("c", len(COEFFICIENTS))
        xdot = ca.vertcat(x[self.n :], self._acceleration(x, [c[k] for k in range(c.numel())]))
        return ca.Function("cable_kernel", [x, c], [xdot], ["x", "c"], ["xdot"])

    def _named(self, motion) -> dict[str, Any]:
        values = self.coefficients(motion[0], motion[1], motion[2])
        return dict(zip([name for name, _, _ in COEFFICIENTS], values, strict=True))

    def xdot(self, x: Any, motion: Any, ends: Any | None = None) -> Any:
        """The right-hand side of Eq. (58) as an expression of x = (q, q̇) and motion =
        (l, l̇, l̈) (CasADi), with the force of the moving ends when ``ends`` (the six
        :data:`END_INPUTS`) is given; numbers or symbols in the model's parameters."""
        c = self.coefficients(motion[0], motion[1], motion[2])
        acceleration = self._acceleration(x, c)
        if ends is not None:
            acceleration = acceleration + self.end_force(motion, ends, c)
        if self.damping_ratio:
            C, force = self.damping_terms(motion[0], ends)
            acceleration = acceleration - ca.mtimes(C, x[self.n :]) + force
        return ca.vertcat(x[self.n :], acceleration)

    @functools.cached_property
    def shift_projections(self) -> dict[str, np.ndarray]:
        """P0, P1, P2, Q0, Q1, R of the module docstring, each (n, 2): column 0 the sheave
        end's shift σ0, column 1 the car end's σ1."""
        xi, w = self.basis.nodes, self.basis.weights
        psi = self.basis.evaluate(xi, 0)
        sigma, d1, d2 = (shift_functions(xi, d) for d in range(3))

        def project(f: np.ndarray) -> np.ndarray:
            return psi.T @ (w[:, None] * f)

        one = (1 - xi)[:, None]
        out = {
            "P0": project(sigma),
            "P1": project(one * d1),
            "P2": project(one**2 * d2),
            "Q0": project(d2),
            "Q1": project(one * d2),
            "R": project(d1),
        }
        for value in out.values():
            value.setflags(write=False)
        return out

    def end_force(self, motion: Any, ends: Any, c: list | None = None) -> Any:
        """f of the module docstring: the force per unit ρ of the moving ends on the
        remainder's coordinates (CasADi), ends = :data:`END_INPUTS`."""
        c = self.coefficients(motion[0], motion[1], motion[2]) if c is None else c
        P = self.shift_projections
        columns = {name: ca.DM(P[name]) for name in ("P0", "P1", "P2", "Q0")}
        columns["Q1R"] = ca.DM(P["Q1"] - P["R"])
        return ca.sqrt(motion[0]) * end_force_of(c, columns, ends)

    # -- modal damping ------------------------------------------------------------------
    def rest_stiffness(self, length_m: float, *, tension_N: float | None = None) -> np.ndarray:
        """K/ρ at rest and frozen length, symmetrised (its eigenvalues are ω_n²; at rest
        c_G = c_H = c_I = c_C = 0): by the tension law with gravity, or under a uniform
        ``tension_N`` without gravity when it is given."""
        l = float(length_m)
        if tension_N is None:
            c = self.coefficients(l, 0.0, 0.0)
        else:
            rho, EI = self.linear_density_kg_m, self.bending_stiffness_N_m2
            named = coefficient_values(l, 0.0, 0.0, tension_N, rho, EI, 0.0, 0.0)
            c = [named[name] for name, _, _ in COEFFICIENTS]
        K = self.stiffness(c)
        return 0.5 * (K + K.T)

    def damping_matrix(self, length_m: float, damping_ratio: float | None = None) -> np.ndarray:
        """C = V diag(2ζ ω_n) Vᵀ = 2ζ K^(1/2) at ``length_m`` (module docstring), with the
        model's ζ unless ``damping_ratio`` is given."""
        zeta = self.damping_ratio if damping_ratio is None else float(damping_ratio)
        lam, V = np.linalg.eigh(self.rest_stiffness(length_m))
        if lam[0] <= 0:
            raise ParameterError(
                "length_m", length_m, "gives a rope without tension (K not positive)"
            )
        return (V * (2 * zeta * np.sqrt(lam))) @ V.T

    def pseudo_static_remainder(self, length_m: float) -> np.ndarray:
        """g(l): the remainder's coordinates of the rope's static shape per unit
        u_car − u_top (K g = the at-rest tension terms of :meth:`end_force` for u_car = 1;
        a rigid translation gives none)."""
        l = float(length_m)
        k = self._named((l, 0.0, 0.0))
        P = self.shift_projections
        f = np.sqrt(l) * (k["D"] * P["Q0"][:, 1] + k["E"] * (P["Q1"][:, 1] - P["R"][:, 1]))
        return np.linalg.solve(self.rest_stiffness(l), f)

    @functools.cached_property
    def damping_fit(self) -> dict[str, Any]:
        """Chebyshev interpolants in l over the travel (5 % margin) of l K(l)^(1/2) and
        g(l)/√l (both vary slowly: ω_n ~ 1/l, g ~ √l): 64 Chebyshev nodes, the series cut
        where its coefficients fall below 1e-11 of the largest; ``error`` is the largest
        error at the 63 midpoints between the nodes relative to each entry's largest value."""
        e = self.system.elevator
        lo = 0.95 * min(e.initial_length_m, e.final_length_m)
        hi = 1.05 * max(e.initial_length_m, e.final_length_m)

        def values(s: np.ndarray) -> np.ndarray:
            rows = []
            for l in lo + (hi - lo) * (s + 1) / 2:
                B = l * self.damping_matrix(l, 0.5)  # 2ζ = 1
                rows.append(np.concatenate([B.ravel(), self.pseudo_static_remainder(l) / l**0.5]))
            return np.array(rows)

        nodes = 64
        theta = np.pi * (np.arange(nodes) + 0.5) / nodes
        table = values(np.cos(theta))
        coef = (2 / nodes) * np.cos(np.outer(np.arange(nodes), theta)) @ table
        coef[0] /= 2
        size = np.abs(coef).max(axis=1)
        degree = int(np.nonzero(size > 1e-11 * size.max())[0].max())
        coef = coef[: degree + 1]
        check = np.cos(np.pi * np.arange(1, nodes) / nodes)
        exact = values(check)
        fitted = np.polynomial.chebyshev.chebval(check, coef).T
        error = float(np.max(np.abs(fitted - exact) / (np.abs(exact).max(axis=0) + 1e-300)))
        return {"range_m": (lo, hi), "coefficients": coef, "degree": degree, "error": error}

    def damping_terms(self, length: Any, ends: Any | None = None) -> tuple[Any, Any]:
        """C(l) and C(l) g(l) (u̇_car − u̇_top) (0 without ``ends``) as CasADi expressions
        of the fit :attr:`damping_fit`; the damping force is −C q̇ plus the second."""
        fit, n = self.damping_fit, self.n
        lo, hi = fit["range_m"]
        s = (2 * length - (lo + hi)) / (hi - lo)
        T = [1, s]
        for _ in range(2, fit["degree"] + 1):
            T.append(2 * s * T[-1] - T[-2])
        coef = fit["coefficients"]
        flat = sum(T[k] * ca.DM(coef[k]) for k in range(fit["degree"] + 1))
        C = (2 * self.damping_ratio / length) * ca.reshape(flat[: n * n], n, n)
        if ends is None:
            return C, 0
        g = ca.sqrt(length) * flat[n * n :]
        return C, ca.mtimes(C, g) * (ends[4] - ends[1])

    def _damped_stages(self, G: list, f: list | None, motion: Any, ends: Any | None):
        """The Gauss stages' velocity matrices and forces with the modal damping."""
        terms = [
            self.damping_terms(motion[0, j], None if ends is None else ends[:, j]) for j in (0, 1)
        ]
        G = [G[j] + terms[j][0] for j in (0, 1)]
        return G, None if f is None else [f[j] + terms[j][1] for j in (0, 1)]

    def energy_expression(self, x: Any, motion: Any) -> Any:
        """E of Eq. (61) [J] as an expression of x and motion, with R = 2ρ (l̇/l) A
        (B.10) and S = ρ[−c_I I − c_C C + c_E E + c_D D + c_F F] (B.11, with l̇²)."""
        n = self.n
        c = self._named(motion)
        q, q_dot = x[:n], x[n:]
        A, C, D, E = (ca.DM(self.matrix(k)) for k in "ACDE")
        Sq = (
            -c["I"] * q
            - c["C"] * ca.mtimes(C, q)
            + c["E"] * ca.mtimes(E, q)
            + c["D"] * ca.mtimes(D, q)
            + c["F"] * ca.DM(self.integrals.bending) * q
        )
        rho = self.linear_density_kg_m
        return (
            0.5
            * rho
            * (ca.dot(q_dot, q_dot) + c["G"] * ca.dot(q_dot, ca.mtimes(A, q)) + ca.dot(q, Sq))
        )

    @functools.cached_property
    def energy(self) -> ca.Function:
        """``energy(x, motion) -> E`` [J], Eq. (61): :meth:`energy_expression`."""
        x = ca.MX.sym("x", 2 * self.n)
        motion = ca.MX.sym("motion", 3)
        return ca.Function(
            "energy", [x, motion], [self.energy_expression(x, motion)], ["x", "motion"], ["E"]
        )

    @functools.cached_property
    def matrices(self) -> ca.Function:
        """``matrices(motion) -> (M, G, K, H, R, S)`` of Eqs. (58) and (61), for checks and
        export; the right-hand side never forms them."""
        motion = ca.SX.sym("motion", 3)
        c = self._named(motion)
        rho = self.linear_density_kg_m
        A, C, D, E, F = (ca.DM(self.matrix(k)) for k in "ACDEF")
        I = ca.DM.eye(self.n)
        K = rho * (c["I"] * I + c["C"] * C + c["E"] * E + c["D"] * D + c["F"] * F)
        S = rho * (-c["I"] * I - c["C"] * C + c["E"] * E + c["D"] * D + c["F"] * F)
        return ca.Function(
            "matrices",
            [motion],
            [rho * I, rho * c["G"] * A, K, rho * c["H"] * A, rho * c["G"] * A, S],
            ["motion"],
            ["M", "G", "K", "H", "R", "S"],
        )

    @functools.cached_property
    def rk4_step(self) -> ca.Function:
        """``rk4_step(x, motion, h) -> x_next``: one classical RK4 step of length h with the
        motion (l, l̇, l̈) at t, t + h/2 and t + h as the columns of a 3 x 3 input."""
        x = ca.MX.sym("x", 2 * self.n)
        motion = ca.MX.sym("motion", 3, 3)
        h = ca.MX.sym("h")
        return ca.Function(
            "rk4_step",
            [x, motion, h],
            [self.rk4_expression(x, motion, h)],
            ["x", "motion", "h"],
            ["x_next"],
        )

    def rk4_expression(self, x: Any, motion: Any, h: Any) -> Any:
        """One classical RK4 step as an expression (see :attr:`rk4_step`)."""
        return rk4_next(self.xdot, x, motion, h)

    def stiffness(self, c: list) -> Any:
        """Σ c_k M_k over the q terms of :data:`COEFFICIENTS` (K/ρ of Eq. 58 plus H/ρ),
        for coefficients ``c`` in the table's order: CasADi (dense n x n), or numbers or
        arrays of one shape (then a stack of n x n matrices over that shape)."""
        return table_sum(c, [self.matrix(name) for _, name, _ in COEFFICIENTS], "q")

    def gyroscopic(self, c: list) -> Any:
        """Σ c_k M_k over the q̇ terms of :data:`COEFFICIENTS` (G/ρ of Eq. 58: c_G A), for
        coefficients as :meth:`stiffness` takes them."""
        return table_sum(c, [self.matrix(name) for _, name, _ in COEFFICIENTS], "q_dot")

    @functools.cached_property
    def gauss_step(self) -> ca.Function:
        return self._gauss(with_ends=False)

    @functools.cached_property
    def gauss_step_with_ends(self) -> ca.Function:
        """``gauss_step_ends(x, motion, ends, h) -> x_next``: :attr:`gauss_step` with the
        force of the moving ends, ``ends`` the six :data:`END_INPUTS` at the two Gauss
        points as columns (6 x 2)."""
        return self._gauss(with_ends=True)

    def _gauss(self, *, with_ends: bool) -> ca.Function:
        """``gauss_step(x, motion, h) -> x_next``: one step of the two-stage Gauss-Legendre
        method (:func:`gauss_next`) with this model's coefficients and matrices.
        ``motion`` holds (l, l̇, l̈) at the two Gauss points t + (½ ∓ √3/6) h as its
        columns (3 x 2). The stage solve is LAPACK's LU with partial pivoting in CasADi's
        virtual machine (:data:`GAUSS_LINEAR_SOLVER`), which cannot be generated as C
        (faster than CasADi's QR compiled: ``benchmarks/RESULTS.md``)."""
        n = self.n
        x = ca.MX.sym("x", 2 * n)
        motion = ca.MX.sym("motion", 3, 2)
        ends = ca.MX.sym("ends", len(END_INPUTS), 2)
        h = ca.MX.sym("h")
        c = [self.coefficients(motion[0, j], motion[1, j], motion[2, j]) for j in range(2)]
        K = [self.stiffness(cj) for cj in c]
        G = [self.gyroscopic(cj) for cj in c]
        f = (
            [self.end_force(motion[:, j], ends[:, j], c[j]) for j in range(2)]
            if with_ends
            else None
        )
        if self.damping_ratio:  # C(l) joins c_G A; its pseudo-static part joins f
            G, f = self._damped_stages(G, f, motion, ends if with_ends else None)
        x_next = gauss_next(x, K, G, h, f, GAUSS_LINEAR_SOLVER)
        if f is not None:
            return ca.Function(
                "gauss_step_ends",
                [x, motion, ends, h],
                [x_next],
                ["x", "motion", "ends", "h"],
                ["x_next"],
            )
        return ca.Function("gauss_step", [x, motion, h], [x_next], ["x", "motion", "h"], ["x_next"])

    @functools.cached_property
    def coefficient_matrices(self) -> np.ndarray:
        """The matrices of :data:`COEFFICIENTS` side by side, n x 7n, in the table's order
        (the ``matrices`` input of :func:`gauss_step_of_coefficients`)."""
        return np.hstack([self.matrix(name) for _, name, _ in COEFFICIENTS])

    def coefficients_on(self, motion: np.ndarray) -> np.ndarray:
        """The seven coefficients (rows, in the order of :data:`COEFFICIENTS`) at each
        column of ``motion`` (3 x m: l, l̇, l̈), as numbers."""
        l, l_dot, l_ddot = (np.asarray(row, dtype=float) for row in motion)
        values = self.coefficients(l, l_dot, l_ddot)
        return np.vstack([np.broadcast_to(np.asarray(v, dtype=float), l.shape) for v in values])

    # -- states and outputs -------------------------------------------------------------
    def initial_state(
        self,
        length_m: float,
        car_speed_m_s: float,
        displacement: Callable[[np.ndarray], np.ndarray],
        velocity: Callable[[np.ndarray], np.ndarray] | None = None,
    ) -> np.ndarray:
        """x(0) = (q(0), q̇(0)) from y(ξ l, 0) and y_t(ξ l, 0) given as functions of ξ
        (Eqs. 59-60); see :func:`initial_state`."""
        return initial_state(self.basis, length_m, car_speed_m_s, displacement, velocity)

    def field(self, q: np.ndarray, length_m: np.ndarray, x_fraction: np.ndarray) -> np.ndarray:
        """y(x, t) at x = ``x_fraction`` l(t) for each row of q (N, n) (Eqs. 54-55), (N, M)."""
        psi = self.basis.evaluate(np.asarray(x_fraction, dtype=float), 0)
        return (np.atleast_2d(q) @ psi.T) / np.sqrt(np.asarray(length_m, dtype=float))[:, None]

    def field_velocity(
        self,
        q: np.ndarray,
        q_dot: np.ndarray,
        length_m: np.ndarray,
        length_dot_m_s: np.ndarray,
        xi: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """At ξ(t) (one point per time row): y, the local velocity y_t (Eq. 56) and the
        material velocity Dy/Dt (Eq. 57)."""
        xi = np.asarray(xi, dtype=float)
        psi, dpsi = self.basis.evaluate(xi, 0), self.basis.evaluate(xi, 1)
        w, w_t, w_xi = np.sum(q * psi, 1), np.sum(q_dot * psi, 1), np.sum(q * dpsi, 1)
        root = np.sqrt(length_m)
        rate = length_dot_m_s / length_m
        displacement = w / root
        local = (w_t - rate * (0.5 * w + xi * w_xi)) / root
        material = (w_t + rate * ((1 - xi) * w_xi - 0.5 * w)) / root
        return displacement, local, material

    def curvature_at_sheave(self, q: np.ndarray, length_m: np.ndarray) -> np.ndarray:
        """y_xx(0, t) = l^(-5/2) Σ q_i ψ_i''(0), for the power balance."""
        ddpsi0 = self.basis.evaluate(np.array([0.0]), 2)[0]
        return (np.atleast_2d(q) @ ddpsi0) / np.asarray(length_m, dtype=float) ** 2.5

    def frozen_frequencies_Hz(
        self, length_m: float, *, tension_N: float | None = None
    ) -> np.ndarray:
        """Natural frequencies of the model at a fixed length and rest [Hz]: the eigenvalues
        of K/ρ (:meth:`rest_stiffness`: uniform T = ``tension_N`` and no gravity when
        given, else the tension law with gravity)."""
        omega2 = np.linalg.eigvalsh(self.rest_stiffness(length_m, tension_N=tension_N))
        return np.sqrt(np.abs(omega2)) / (2 * np.pi)

    def frozen_modes(
        self, length_m: float, *, tension_N: float | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """The natural frequencies [Hz] of :meth:`frozen_frequencies_Hz` and the modal
        vectors in q as columns, lowest first; orthonormal, since the basis is orthonormal
        and the mass is ρ I."""
        omega2, vectors = np.linalg.eigh(self.rest_stiffness(length_m, tension_N=tension_N))
        return np.sqrt(np.abs(omega2)) / (2 * np.pi), vectors


def rk4_next(f: Callable[[Any, Any], Any], x: Any, motion: Any, h: Any) -> Any:
    """One classical RK4 step of ẋ = f(x, motion) of length h, the motion (l, l̇, l̈) at t,
    t + h/2 and t + h as the columns of ``motion`` (3 x 3)."""
    k1 = f(x, motion[:, 0])
    k2 = f(x + h / 2 * k1, motion[:, 1])
    k3 = f(x + h / 2 * k2, motion[:, 1])
    k4 = f(x + h * k3, motion[:, 2])
    return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def end_force_of(c: list, columns: dict[str, Any], ends: Any) -> Any:
    """f / √l of the module docstring from the coefficients ``c`` (the order of
    :data:`COEFFICIENTS`) and the projections ``columns`` P0, P1, P2, Q0 and Q1R = Q1 − R
    (one column per end) in any coordinates: the model's, or a reduced model's Φᵀ P."""
    k = dict(zip([name for name, _, _ in COEFFICIENTS], c, strict=True))
    quarter = k["G"] ** 2 / 4
    total = 0
    for j in range(2):
        u, u_dot, u_ddot = ends[3 * j], ends[3 * j + 1], ends[3 * j + 2]
        col = {name: value[:, j] for name, value in columns.items()}
        total = total + (
            u_ddot * col["P0"]
            + u_dot * k["G"] * col["P1"]
            + u
            * (
                quarter * col["P2"]
                + (k["H"] - quarter) * col["P1"]
                - k["D"] * col["Q0"]
                - k["E"] * col["Q1R"]
            )
        )
    return -total


@functools.lru_cache(maxsize=32)
def gauss_step_of_coefficients(n: int, with_force: bool = False, solver: str = "qr") -> ca.Function:
    """``gauss_step_c(x, c, [f,] matrices, h) -> x_next``: the Gauss step of
    :attr:`CableModel.gauss_step` for any cable of n functions, its coefficients ``c``
    (7 x 2, :data:`COEFFICIENTS` at the two Gauss points, :meth:`CableModel.coefficients_on`)
    and ``matrices`` (n x 7n, :attr:`CableModel.coefficient_matrices`) inputs, with
    ``with_force`` a force per unit ρ ``f`` (n x 2, the moving ends'). One function serves
    every cable, basis and case of that n: nothing is built or compiled per design. The
    stage solve is ``solver`` (CasADi's name): the simulator takes LAPACK's LU in CasADi's
    virtual machine (:data:`GAUSS_LINEAR_SOLVER`, faster than CasADi's QR compiled to C:
    ``benchmarks/RESULTS.md``); "qr" can be generated as C."""
    x = ca.MX.sym("x", 2 * n)
    c = ca.MX.sym("c", len(COEFFICIENTS), 2)
    f = ca.MX.sym("f", n, 2)
    matrices = ca.MX.sym("matrices", n, n * len(COEFFICIENTS))
    h = ca.MX.sym("h")
    M = [matrices[:, k * n : (k + 1) * n] for k in range(len(COEFFICIENTS))]
    columns = [[c[k, j] for k in range(len(COEFFICIENTS))] for j in range(2)]
    K = [table_sum(cj, M, "q") for cj in columns]
    G = [table_sum(cj, M, "q_dot") for cj in columns]
    forces = [f[:, 0], f[:, 1]] if with_force else None
    x_next = gauss_next(x, K, G, h, forces, solver)
    inputs, names = [x, c, f, matrices, h], ["x", "c", "f", "matrices", "h"]
    if not with_force:
        del inputs[2], names[2]
    name = f"gauss_step_c{'f' if with_force else ''}_n{n}"
    return ca.Function(name, inputs, [x_next], names, ["x_next"])

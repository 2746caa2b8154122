"""The cable model in its lowest frozen modes: the converged (stiff) model without its
stiff modes, for an integrator under error control, an explicit step and a fast NLP.

The parent is a :class:`~symbolic.cable.CableModel` of n functions (any basis, target,
tension law, damping). At a frozen length l its rest stiffness K0(l) = c_E E + c_D D + c_F F
(Eq. 58 at l̇ = l̈ = 0, :meth:`CableModel.rest_stiffness`) is symmetric, with eigenvalues
λ_1 < ... < λ_n (the frozen ω²) and orthonormal vectors V(l). The reduced model keeps the
first m, Φ(l) = V[:, :m], and q = Φ(l) η. With Φ' = dΦ/dl,

    q̇ = Φ η̇ + l̇ Φ' η,    q̈ = Φ η̈ + 2 l̇ Φ' η̇ + l̈ Φ' η + l̇² Φ'' η.

Eq. (58) with the moving ends' force f and the modal damping C = 2ζ K0^(1/2),
q̈ = −c_G A q̇ − K q + f − C (q̇ − g Δu̇), projected on Φᵀ (ΦᵀΦ = I, ΦᵀC = 2ζ Ω Φᵀ):

    η̈ = −l̇ G1 η̇ − [Λ + l̈ L1 + l̇² L2] η + Φᵀ f − 2ζ Ω (η̇ + l̇ W η − Φᵀg Δu̇),

where W = ΦᵀΦ' (antisymmetric), K = K0 + l̈ K1 + (l̇/l)² K2 with
K1 = A/l − E/l + (∂T0a/∂l̈) D/(ρ l²) and K2 = −A + I/4 − C (T0a is linear in l̈ for every
tension law; the build checks it), and

    G1 = (2/l) ΦᵀAΦ + 2W,   L1 = ΦᵀK1Φ + W,
    L2 = ΦᵀK2Φ / l² + (2/l) ΦᵀAΦ' + ΦᵀΦ'',   ΦᵀΦ'' = W' − Φ'ᵀΦ'.

Φ' comes from the eigenvector-derivative formula over all n modes of the parent,
Φ'_j = Σ_{k≠j} v_k (v_kᵀ K0' v_j) / (λ_j − λ_k), K0' = dK0/dl. The matrices above (not Φ)
are tabulated in l (:mod:`symbolic.chebyshev`, C-infinity, so IPOPT's Hessians and the
generated C see one polynomial), the signs of the vectors fixed by their overlap with
sin(jπξ). Φ and Φ' are tabulated apart, only to lift η back to q for the outputs.

The reduction leaves out the part of a state outside span Φ: a starting state is projected,
η = Φᵀq, η̇ = Φᵀq̇ − l̇ W η, and the energy it leaves out is reported
(:meth:`ReducedModel.project`). The modes above the m-th hold little of a trip's energy;
how little, and what the reduction costs in displacement and energy, is measured in
``benchmarks/RESULTS.md``.
"""

from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from hoistcable.symbolic.arrays import call, mapped
from hoistcable.symbolic.cable import CableModel, end_force_of, rk4_next
from hoistcable.symbolic.chebyshev import ChebyshevTable, fit_chebyshev
from hoistcable.symbolic.errors import ParameterError

__all__ = [
    "DEFAULT_REDUCED_MODES",
    "EXPORT_REDUCED_MODES",
    "THETA_FIELDS",
    "ReducedModel",
    "default_reduced_modes",
    "reduced_model",
]

# m of a simulation: the accuracy goal (0.5 % in displacement, 0.05 % in energy on the
# paper's trips) needs m = 20 of a parent whose 20 lowest frozen modes are converged, which
# the parent's upper half is not (its boundary-layer modes: at n = 22 the layered basis's
# 16th frozen frequency is already 16 % high, at n = 40 its 22nd is within 0.1 %);
# benchmarks/RESULTS.md
DEFAULT_REDUCED_MODES = 20
# m of an exported step: the controller's budget (about 13 µs a step at m = 12, 44 µs at
# m = 16; benchmarks/RESULTS.md)
EXPORT_REDUCED_MODES = 12
# θ of the exported Jacobians: the elevator's fields that the tables depend on
THETA_FIELDS = ("linear_density_kg_m", "bending_stiffness_N_m2", "nominal_tension_N", "car_mass_kg")
_LENGTH_MARGIN = 0.05  # the tables cover the system's travel and 5 % beyond each end
_NODES = 64
# where a block's series is cut, relative to its largest coefficient, and its highest
# degree: the layered basis gives the frozen frequencies to about 1e-8 and ΦᵀΦ' to about
# 1e-6 of its largest entry, so finer tables would fit the basis's error (and cost more)
_CUT = 1e-6
_MAX_DEGREE = 24
# the energy's and the lift's tables are evaluated on the output grid only: as fine as the
# basis allows
_ENERGY_CUT = 1e-10


def _shapes(m: int, damped: bool) -> dict[str, tuple[int, ...]]:
    """The tabulated quantities of the right-hand side and their shapes, in table order
    (the ends' projections always: one table serves fixed and moving ends)."""
    shapes: dict[str, tuple[int, ...]] = {
        "lam": (m,),
        "G1": (m, m),
        "L1": (m, m),
        "L2": (m, m),
        "W": (m, m),
        "tension": (2,),
    }
    shapes.update({k: (m, 2) for k in ("P0", "P1", "P2", "Q0", "Q1R")})
    if damped:
        shapes.update({"omega": (m,), "Phig": (m,)})
    return shapes


@dataclass(frozen=True)
class Projection:
    """A full state projected on the kept modes: the reduced state (η, η̇) and the energy
    [J] of the full state and of the part the reduction keeps."""

    state: np.ndarray
    energy_J: float
    kept_energy_J: float

    @property
    def left_out_fraction(self) -> float:
        """The fraction of the energy outside the kept modes (0 when there is none)."""
        return (self.energy_J - self.kept_energy_J) / self.energy_J if self.energy_J else 0.0


class ReducedModel:
    """The m lowest frozen modes of ``parent`` over its system's travel (module docstring).

    ``ReducedModel(parent, m)``; ``m`` at most the parent's n. The tables are built once,
    at 64 Chebyshev nodes in l; :attr:`table_error` is their largest relative error at the
    midpoints between the nodes. Build it with :func:`reduced_model` to share it."""

    def __init__(self, parent: CableModel, modes: int) -> None:
        if not isinstance(modes, int) or not 1 <= modes <= parent.n:
            raise ParameterError(
                "reduced_modes", modes, f"must be an integer in [1, {parent.n}], the parent's n"
            )
        self.parent = parent
        self.m = modes
        self.n = parent.n
        e = parent.system.elevator
        lo = (1 - _LENGTH_MARGIN) * min(e.initial_length_m, e.final_length_m)
        hi = (1 + _LENGTH_MARGIN) * max(e.initial_length_m, e.final_length_m)
        self.range_m = (float(lo), float(hi))
        self._check_tension_law()
        xi, w = parent.basis.nodes, parent.basis.weights
        psi = parent.basis.evaluate(xi, 0)
        # the sign reference of mode j: √2 sin(jπξ) in the parent's coordinates
        j = np.arange(1, modes + 1)
        self._reference = psi.T @ (w[:, None] * np.sqrt(2) * np.sin(np.pi * np.outer(xi, j)))

    # -- the tables --------------------------------------------------------------------
    def _check_tension_law(self) -> None:
        lo, hi = self.range_m
        for l in (lo, hi):
            T = [float(self.parent.top_of_car_tension(l, a)) for a in (-1.0, 0.0, 1.0)]
            if abs(T[0] + T[2] - 2 * T[1]) > 1e-9 * max(abs(t) for t in T):
                raise ParameterError(
                    "tension", self.parent.tension_name, "must be linear in l̈ for the reduced model"
                )

    @functools.cached_property
    def _tension_slope(self) -> ca.Function:
        """(T0a(l, 0), ∂T0a/∂l, ∂T0a/∂l̈) of the parent's law, exact (CasADi)."""
        l, a = ca.SX.sym("l"), ca.SX.sym("a")
        T = self.parent.top_of_car_tension(l, a)
        T = T + 0 * l  # a constant law gives a number
        return ca.Function(
            "tension_slopes",
            [l, a],
            [T, ca.jacobian(T, l), ca.jacobian(T, a)],
        )

    def _frozen(self, l: float) -> dict[str, np.ndarray]:
        """Everything the tables hold at one length, from the parent's modes there."""
        p, m = self.parent, self.m
        rho, EI = p.linear_density_kg_m, p.bending_stiffness_N_m2
        eg = p.gravity_sign * p.gravity_m_s2
        T0, dT_dl, dT_da = (float(v) for v in self._tension_slope(l, 0.0))
        D, E, A, C = (p.matrix(k) for k in "DEAC")
        F = p.matrix("F")
        K0 = p.rest_stiffness(l)
        lam, V = np.linalg.eigh(K0)
        if lam[0] <= 0:
            raise ParameterError("length_m", l, "gives a rope without tension (K not positive)")
        signs = np.sign(np.sum(V[:, :m] * self._reference, axis=0))
        V[:, :m] *= np.where(signs == 0, 1.0, signs)
        dK0 = (
            -eg / l**2 * E
            + (dT_dl / (rho * l**2) - 2 * T0 / (rho * l**3)) * D
            - 4 * EI / (rho * l**5) * F
        )
        B = V.T @ dK0 @ V[:, :m]  # v_kᵀ K0' v_j
        gap = lam[None, :m] - lam[:, None]  # λ_j − λ_k
        np.fill_diagonal(gap[:m], np.inf)
        B = B / gap  # Φ'_j = Σ_k v_k B_kj
        Phi = V[:, :m]
        dPhi = V @ B
        W = B[:m]
        Z = B.T @ B  # Φ'ᵀΦ'
        K1 = (A - E) / l + dT_da * D / (rho * l**2)
        K2 = -A + 0.25 * np.eye(self.n) - C
        PA = Phi.T @ A @ Phi
        out = {
            "lam": lam[:m],
            "G1": (2 / l) * PA + 2 * W,
            "L1": Phi.T @ K1 @ Phi + W,
            # without W' (added to the fitted series, see _rhs_table)
            "L2": Phi.T @ K2 @ Phi / l**2 + (2 / l) * (Phi.T @ A @ dPhi) - Z,
            "W": W,
            "tension": np.array([T0, dT_da]),
            "Phi": Phi,
            "dPhi": dPhi,
        }
        P = p.shift_projections
        root = np.sqrt(l)
        for name, value in (
            ("P0", P["P0"]),
            ("P1", P["P1"]),
            ("P2", P["P2"]),
            ("Q0", P["Q0"]),
            ("Q1R", P["Q1"] - P["R"]),
        ):
            out[name] = root * (Phi.T @ value)
        # the energy's (Eq. 61) blocks: ΦᵀAΦ, Φ'ᵀAΦ, Φ'ᵀΦ', and ΦᵀSΦ = Λ + l̈ S1 + (l̇/l)² S2
        out["PA"] = PA
        out["dPA"] = dPhi.T @ A @ Phi
        out["Z"] = Z
        out["S1"] = Phi.T @ (-E / l + dT_da * D / (rho * l**2)) @ Phi
        out["S2"] = Phi.T @ (C - 0.25 * np.eye(self.n)) @ Phi
        out["omega"] = np.sqrt(lam[:m])
        out["Phig"] = Phi.T @ p.pseudo_static_remainder(l)
        return out

    def _fit(
        self, names: list[str], cut: float | None = None, degrees: dict[str, int] | None = None
    ) -> tuple[ChebyshevTable, dict[str, slice]]:
        """One table of the blocks ``names``, each fitted on its own in log l (each block's
        series cut and error relative to its own largest entry), side by side; Λ always as
        finely as the basis allows, so that the right-hand side and the energy share it. With
        ``degrees`` each block has the degree it names (uncut), the table the highest."""
        frozen: dict[float, dict[str, np.ndarray]] = {}

        def at(l: float) -> dict[str, np.ndarray]:
            if l not in frozen:
                frozen[l] = self._frozen(l)
            return frozen[l]

        blocks = [
            fit_chebyshev(
                lambda ls, k=k: np.array([at(float(l))[k].ravel() for l in ls]),
                self.range_m,
                nodes=_NODES,
                cut=0.0
                if degrees is not None
                else (_ENERGY_CUT if k == "lam" else (_CUT if cut is None else cut)),
                max_degree=_MAX_DEGREE if degrees is None else degrees[k],
                log=True,
                error_of="table",
            )
            for k in names
        ]
        degree = max(b.degree for b in blocks) if degrees is None else max(degrees.values())
        offsets, columns, start = {}, [], 0
        for k, b in zip(names, blocks, strict=True):
            coef = np.zeros((degree + 1, b.coefficients.shape[1]))
            coef[: b.degree + 1] = b.coefficients
            columns.append(coef)
            offsets[k] = slice(start, start + coef.shape[1])
            start += coef.shape[1]
        error = max(b.error for b in blocks)
        return ChebyshevTable(self.range_m, np.hstack(columns), error, True), offsets

    @functools.cached_property
    def _rhs_table(self) -> tuple[ChebyshevTable, dict[str, slice]]:
        return self._rhs_fit()

    def _rhs_fit(
        self, degrees: dict[str, int] | None = None
    ) -> tuple[ChebyshevTable, dict[str, slice]]:
        damped = bool(self.parent.damping_ratio)
        names = list(_shapes(self.m, damped))
        table, offsets = self._fit(names, degrees=degrees)
        # L2 needs W' = (dW/ds) ds/dl, ds/dl = 2 / (l log(hi/lo)): dW/ds is the derivative
        # of W's fitted series, a block of its own
        dW = np.polynomial.chebyshev.chebder(table.coefficients[:, offsets["W"]])
        dW = np.vstack([dW, np.zeros((1, dW.shape[1]))])
        end = table.coefficients.shape[1]
        offsets["dW_ds"] = slice(end, end + dW.shape[1])
        coef = np.hstack([table.coefficients, dW])
        return ChebyshevTable(table.range_m, coef, table.error, True), offsets

    def _block_degrees(self) -> dict[str, int]:
        """Each right-hand-side block's degree in :attr:`_rhs_table` (its last nonzero row)."""
        table, offsets = self._rhs_table
        degrees = {}
        for name, columns in offsets.items():
            if name == "dW_ds":
                continue
            rows = np.nonzero(np.any(table.coefficients[:, columns] != 0, axis=1))[0]
            degrees[name] = int(rows.max()) if rows.size else 0
        return degrees

    def theta_derivatives(self, relative_step: float = 1e-4) -> list[np.ndarray]:
        """d/dθ of the right-hand side's table coefficients, θ = (ρ, EI, T0, m_e) of
        :data:`THETA_FIELDS`, by central differences of the whole construction at each
        block's own degree (relative step ``relative_step``): the same basis, the vectors'
        signs by the same rule, so the tables of θ ± δθ are those of one smooth family."""
        table, _ = self._rhs_table
        degrees = self._block_degrees()
        system = self.parent.system
        e = system.elevator
        out = []
        for name in THETA_FIELDS:
            value = float(getattr(e, name))
            step = relative_step * (value if value else 1.0)
            coefs = []
            for sign in (1, -1):
                moved = dataclasses.replace(e, **{name: value + sign * step})
                parent = CableModel(
                    dataclasses.replace(system, elevator=moved),
                    self.parent.n,
                    self.parent.basis,
                    tension=self.parent.tension_name,
                    damping_ratio=self.parent.damping_ratio,
                    **dict(self.parent.tension_options),
                )
                coef = ReducedModel(parent, self.m)._rhs_fit(degrees)[0].coefficients
                padded = np.zeros_like(table.coefficients)
                padded[: coef.shape[0]] = coef[: table.coefficients.shape[0]]
                coefs.append(padded)
            out.append((coefs[0] - coefs[1]) / (2 * step))
        return out

    @functools.cached_property
    def _lift_table(self) -> tuple[ChebyshevTable, dict[str, slice]]:
        return self._fit(["Phi", "dPhi"], cut=_ENERGY_CUT)

    @functools.cached_property
    def _energy_table(self) -> tuple[ChebyshevTable, dict[str, slice]]:
        return self._fit(["lam", "W", "PA", "dPA", "Z", "S1", "S2"], cut=_ENERGY_CUT)

    def energy_expression(self, x: Any, motion: Any) -> Any:
        """E of Eq. (61) [J] of the lifted state q = Φη, q̇ = Φη̇ + l̇Φ'η as an expression of
        x = (η, η̇) and motion = (l, l̇, l̈) (CasADi), in the reduced coordinates (so at rest
        it is ½ρ(|η̇|² + ηᵀΛη), which the reduced model keeps):
        |q̇|² = |η̇|² + 2l̇ η̇ᵀWη + l̇² ηᵀZη, q̇ᵀAq = η̇ᵀ(ΦᵀAΦ)η + l̇ ηᵀ(Φ'ᵀAΦ)η."""
        return self._energy_of(x, motion, self._energy_table[0].expression(motion[0]))

    def _energy_of(self, x: Any, motion: Any, v: Any) -> Any:
        """:meth:`energy_expression` with the energy table's entries ``v`` at l given."""
        m = self.m
        offsets = self._energy_table[1]
        l, l_dot, l_ddot = motion[0], motion[1], motion[2]

        def block(name: str) -> Any:
            return ca.reshape(v[offsets[name]], m, m).T

        def form(M: Any, a: Any, b: Any) -> Any:
            return ca.dot(a, ca.mtimes(M, b))

        eta, eta_dot = x[:m], x[m:]
        alpha = l_dot / l
        kinetic = (
            ca.dot(eta_dot, eta_dot)
            + 2 * l_dot * form(block("W"), eta_dot, eta)
            + l_dot**2 * form(block("Z"), eta, eta)
        )
        gyroscopic = (
            2 * alpha * (form(block("PA"), eta_dot, eta) + l_dot * form(block("dPA"), eta, eta))
        )
        potential = (
            ca.dot(v[offsets["lam"]] * eta, eta)
            + l_ddot * form(block("S1"), eta, eta)
            + alpha**2 * form(block("S2"), eta, eta)
        )
        return 0.5 * self.parent.linear_density_kg_m * (kinetic + gyroscopic + potential)

    @functools.cached_property
    def energy(self) -> ca.Function:
        """``reduced_energy(x, motion) -> E`` [J]: :meth:`energy_expression` (SX)."""
        x, motion = ca.SX.sym("x", 2 * self.m), ca.SX.sym("motion", 3)
        return ca.Function(
            "reduced_energy",
            [x, motion],
            [self.energy_expression(x, motion)],
            ["x", "motion"],
            ["E"],
        )

    @functools.cached_property
    def _energy_of_values(self) -> ca.Function:
        table = self._energy_table[0]
        x, motion = ca.SX.sym("x", 2 * self.m), ca.SX.sym("motion", 3)
        v = ca.SX.sym("v", table.coefficients.shape[1])
        return ca.Function(
            "reduced_energy_of_values", [x, motion, v], [self._energy_of(x, motion, v)]
        )

    def energy_J(self, states: np.ndarray, motion: np.ndarray) -> np.ndarray:
        """:attr:`energy` of reduced states (2m x N) under the motion (3 x N): the tables
        evaluated at once in numpy, the quadratic forms in CasADi."""
        v = self._energy_table[0].values(motion[0]).T
        energy = mapped(self._energy_of_values, states.shape[1])
        return call(energy, states, np.asarray(motion, dtype=float), v)[0].ravel()

    @property
    def table_error(self) -> float:
        """The largest relative error of the tables between their nodes."""
        return max(self._rhs_table[0].error, self._lift_table[0].error)

    @property
    def degree(self) -> int:
        return self._rhs_table[0].degree

    def tables(self, length_m: np.ndarray) -> dict[str, np.ndarray]:
        """The right-hand side's tables at each length as numbers, (N, *shape) each."""
        table, offsets = self._rhs_table
        lengths = np.atleast_1d(np.asarray(length_m, dtype=float))
        values = table.values(lengths)
        shapes = _shapes(self.m, bool(self.parent.damping_ratio))
        shapes["dW_ds"] = shapes["W"]
        out = {k: values[:, offsets[k]].reshape(-1, *shapes[k]) for k in offsets}
        lo, hi = self.range_m
        ds_dl = 2 / (lengths * np.log(hi / lo))
        out["L2"] = out["L2"] + out.pop("dW_ds") * ds_dl[:, None, None]
        return out

    def eigenvalue_expression(self, length: Any) -> Any:
        """Λ(l), the m frozen ω² [rad²/s²], from the table (CasADi)."""
        table, offsets = self._rhs_table
        return table.expression(length)[offsets["lam"]]

    def frozen_frequencies_Hz(self, length_m: float) -> np.ndarray:
        """The m frozen frequencies at ``length_m`` from the table [Hz]."""
        lam = self.tables(np.array([float(length_m)]))["lam"][0]
        return np.sqrt(np.abs(lam)) / (2 * np.pi)

    # -- the equations of motion --------------------------------------------------------
    def xdot(
        self, x: Any, motion: Any, ends: Any | None = None, coefficients: Any | None = None
    ) -> Any:
        """dx/dt of x = (η, η̇) under motion = (l, l̇, l̈) (module docstring), with the force
        of the moving ends when ``ends`` (the six END_INPUTS) is given; CasADi.
        ``coefficients``: the table's coefficients as an expression (e.g. of θ, as
        :func:`symbolic.export.reduced_export_functions` forms them) in place of its own."""
        m = self.m
        table, offsets = self._rhs_table
        v = table.expression(motion[0], coefficients)

        def get(name: str, rows: int, cols: int = 1) -> Any:
            block = v[offsets[name]]
            return block if cols == 1 else ca.reshape(block, cols, rows).T

        l, l_dot, l_ddot = motion[0], motion[1], motion[2]
        eta, eta_dot = x[:m], x[m:]
        lo, hi = self.range_m
        L2 = get("L2", m, m) + get("dW_ds", m, m) * (2 / (l * np.log(hi / lo)))
        acc = -(
            l_dot * ca.mtimes(get("G1", m, m), eta_dot)
            + get("lam", m) * eta
            + ca.mtimes(l_ddot * get("L1", m, m) + l_dot**2 * L2, eta)
        )
        if ends is not None:
            acc = acc + self._end_force(get, motion, ends)
        zeta = self.parent.damping_ratio
        if zeta:
            relative = eta_dot + l_dot * ca.mtimes(get("W", m, m), eta)
            if ends is not None:
                relative = relative - get("Phig", m) * (ends[4] - ends[1])
            acc = acc - 2 * zeta * get("omega", m) * relative
        return ca.vertcat(eta_dot, acc)

    def _end_force(self, get: Any, motion: Any, ends: Any) -> Any:
        """Φᵀf of :meth:`CableModel.end_force` from the tabulated √l ΦᵀP, ... ."""
        l, l_dot, l_ddot = motion[0], motion[1], motion[2]
        T0, slope = get("tension", 2)[0], get("tension", 2)[1]
        c = self.parent.coefficients(l, l_dot, l_ddot, T0 + slope * l_ddot)
        columns = {name: get(name, self.m, 2) for name in ("P0", "P1", "P2", "Q0", "Q1R")}
        return end_force_of(c, columns, ends)

    # -- states ------------------------------------------------------------------------
    def lift_matrices(self, length_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Φ and Φ' at each length, (N, n, m) each."""
        table, offsets = self._lift_table
        values = table.values(np.atleast_1d(length_m))
        shape = (-1, self.n, self.m)
        return values[:, offsets["Phi"]].reshape(shape), values[:, offsets["dPhi"]].reshape(shape)

    def lift_expression(self, x: Any, length: Any, length_dot: Any) -> Any:
        """The parent's state (q, q̇) of x = (η, η̇): q = Φη, q̇ = Φη̇ + l̇Φ'η (CasADi)."""
        return self._lift_of(x, length_dot, self._lift_table[0].expression(length))

    def _lift_of(self, x: Any, length_dot: Any, v: Any) -> Any:
        """:meth:`lift_expression` with the lift table's entries ``v`` at l given."""
        m, n = self.m, self.n
        offsets = self._lift_table[1]
        Phi = ca.reshape(v[offsets["Phi"]], m, n).T
        dPhi = ca.reshape(v[offsets["dPhi"]], m, n).T
        eta, eta_dot = x[:m], x[m:]
        return ca.vertcat(
            ca.mtimes(Phi, eta), ca.mtimes(Phi, eta_dot) + length_dot * ca.mtimes(dPhi, eta)
        )

    @functools.cached_property
    def lift_function(self) -> ca.Function:
        """``reduced_lift(x, l, l_dot) -> q`` (SX): the parent's (q, q̇) of :meth:`lift_expression`."""
        x, l, l_dot = ca.SX.sym("x", 2 * self.m), ca.SX.sym("l"), ca.SX.sym("l_dot")
        return ca.Function(
            "reduced_lift",
            [x, l, l_dot],
            [self.lift_expression(x, l, l_dot)],
            ["x", "l", "l_dot"],
            ["q"],
        )

    @functools.cached_property
    def _lift_of_values(self) -> ca.Function:
        table = self._lift_table[0]
        x, l_dot = ca.SX.sym("x", 2 * self.m), ca.SX.sym("l_dot")
        v = ca.SX.sym("v", table.coefficients.shape[1])
        return ca.Function("reduced_lift_of_values", [x, l_dot, v], [self._lift_of(x, l_dot, v)])

    def lift(
        self, states: np.ndarray, length_m: np.ndarray, length_dot_m_s: np.ndarray
    ) -> np.ndarray:
        """The parent's states (q, q̇) of reduced states (η, η̇) (2m x N) at the lengths
        and their rates of the same N times: 2n x N (the tables evaluated at once in
        numpy, the products in CasADi)."""
        count = states.shape[1]
        lengths = np.asarray(length_m, dtype=float).ravel()
        rates = np.asarray(length_dot_m_s, dtype=float).reshape(1, -1)
        v = self._lift_table[0].values(lengths).T
        return call(mapped(self._lift_of_values, count), states, rates, v)[0]

    def rk4_expression(self, x: Any, motion: Any, h: Any) -> Any:
        """One classical RK4 step of length h, the motion (l, l̇, l̈) at t, t + h/2 and t + h
        as the columns of ``motion`` (3 x 3), fixed ends (CasADi)."""
        return rk4_next(self.xdot, x, motion, h)

    def stable_step_s(self) -> float:
        """The largest step of classical RK4 that is stable for every kept mode over the
        tables' range [s]: RK4 is stable on the imaginary axis up to |ω h| = 2√2, and the
        highest kept frequency is at the shortest length (less a 1 % margin for the motion's
        terms, which at the trips' speeds move the frequencies by far less)."""
        omega = np.sqrt(self.tables(np.array([self.range_m[0]]))["lam"][0][-1])
        return float(0.99 * 2 * np.sqrt(2) / omega)

    def project(self, x: np.ndarray, length_m: float, length_dot_m_s: float) -> Projection:
        """The parent's state x = (q, q̇) on the kept modes: η = Φᵀq, η̇ = Φᵀq̇ − l̇ W η, and
        the energy of x and of the lifted projection at rest (Eq. 61)."""
        n = self.n
        Phi, _ = (a[0] for a in self.lift_matrices(np.array([length_m])))
        W = self.tables(np.array([length_m]))["W"][0]
        eta = Phi.T @ x[:n]
        eta_dot = Phi.T @ x[n:] - length_dot_m_s * (W @ eta)
        reduced = np.concatenate([eta, eta_dot])
        lifted = self.lift(reduced[:, None], np.array([length_m]), np.array([length_dot_m_s]))
        motion = [length_m, length_dot_m_s, 0.0]
        energy = float(self.parent.energy(x, motion))
        kept = float(self.parent.energy(lifted[:, 0], motion))
        return Projection(reduced, energy, kept)


# built reduced models by (the parent's key, m): a model equal to an earlier one (the same
# system, basis, tension law and damping) reuses its tables and compiled code
_BUILT: dict[tuple, ReducedModel] = {}
_BUILT_KEPT = 16


def default_reduced_modes(parent: CableModel) -> int:
    """m when none is given: :data:`DEFAULT_REDUCED_MODES`, at most half the parent's n
    (its converged frozen modes)."""
    return max(1, min(DEFAULT_REDUCED_MODES, parent.n // 2))


def reduced_model(parent: CableModel, modes: int | None = None) -> ReducedModel:
    """The :class:`ReducedModel` of ``parent`` with ``modes`` kept (default
    :func:`default_reduced_modes`), built once per parent (by its key) and m."""
    if modes is None:
        modes = default_reduced_modes(parent)
    key = (parent.key(), modes)
    if key not in _BUILT:
        while len(_BUILT) >= _BUILT_KEPT:
            _BUILT.pop(next(iter(_BUILT)))
        _BUILT[key] = ReducedModel(parent, modes)
    return _BUILT[key]

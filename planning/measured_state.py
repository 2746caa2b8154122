"""The rope's state at departure, measured, as the modal state of a cable model.

A measurement is the lateral displacement y (and optionally the local velocity y_t) at a
few points x along the rope, x from the sheave (x = 0) to the car (x = l, l0 at
departure). With y = l^(-1/2) Σ q_i ψ_i(x/l) (Eqs. 54-55), p points determine at most p
coordinates, so only the lowest k ≤ p natural modes of the model (the eigenvectors of K/ρ
at the measured length, car at rest: :meth:`CableModel.frozen_modes`) are estimated, by
least squares: q = V_k a with B a ≈ y, B = l^(-1/2) Ψ(ξ_p) V_k (p x k). Higher modes are
set to zero; the result says so (``modes_estimated``, ``note``). A k above p, or points
that do not tell the k modes apart (condition number of B above
:data:`MAX_CONDITION_NUMBER`, e.g. a point at a node of one of them), is refused: such an
estimate would be an arbitrary choice among states that fit equally well.

Velocities, when measured, give q̇ on the same modes: the local velocity of the model
(Eq. 56) is y_t = l^(-1/2) [Σ q̇_i ψ_i − (l̇/l)(½ w + ξ w_ξ)] with w = Σ q_i ψ_i, so with q
known Σ q̇_i ψ_i(ξ_p) = √l y_t + (l̇/l)(½ w + ξ w_ξ) is fitted by the same B. Without them
the rope is taken at rest (y_t = 0), as in the paper's disturbance (Eq. 63).

The condition number is that of B (2-norm; its columns have a common scale l^(-1/2), so it
is independent of units); the residual is the RMS of y − B a over the points. With k = p
the fit is exact and the residual is zero by construction: it then checks nothing.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.checks import check_count, check_instance, check_range
from hoistcable.symbolic.errors import ParameterError

__all__ = [
    "MAX_CONDITION_NUMBER",
    "MeasuredState",
    "RopeMeasurement",
    "estimate_modal_state",
    "measured_state_from_file",
    "modal_state",
    "read_measurement",
]

# A condition number of 1e8 loses 8 of the 16 digits of the data to the fit; measured
# displacements carry 3-4 digits at best, so above it the estimate is noise.
MAX_CONDITION_NUMBER = 1e8

# header name -> factor to SI, for each column of a measurement file
POSITION_COLUMNS = {"x_m": 1.0}
DISPLACEMENT_COLUMNS = {"y_m": 1.0, "y_mm": 1e-3}
VELOCITY_COLUMNS = {"y_t_m_s": 1.0, "y_t_mm_s": 1e-3}


@dataclass(frozen=True)
class RopeMeasurement:
    """Lateral displacements ``y_m`` [m] and optionally local velocities ``y_t_m_s`` [m/s]
    at the points ``x_m`` [m] from the sheave, sorted, each inside (0, l)."""

    x_m: np.ndarray
    y_m: np.ndarray
    y_t_m_s: np.ndarray | None = None
    source: str = ""

    @property
    def points(self) -> int:
        return int(self.x_m.size)


@dataclass(frozen=True)
class MeasuredState:
    """The estimated initial modal state x(0) = (q, q̇) of a cable model (``state``, 2n),
    with the estimate's account: the lowest ``modes_estimated`` natural modes at
    ``length_m`` were fitted (the others are zero), the condition number of the
    least-squares matrix, the RMS residuals, and the energy of the state (Eq. 61)."""

    state: np.ndarray
    system_name: str
    basis: str
    modes: int
    length_m: float
    car_speed_m_s: float
    modes_estimated: int
    points: int
    velocities_measured: bool
    condition_number: float
    residual_rms_m: float
    residual_rms_m_s: float | None
    energy_J: float
    mode_frequencies_Hz: np.ndarray
    source: str
    note: str
    model: CableModel = field(repr=False, compare=False)

    def matches(self, model: CableModel) -> bool:
        """Whether the state is in ``model``'s coordinates (same system, basis and n)."""
        return self.model.key() == model.key()

    def displacement(self, xi: np.ndarray) -> np.ndarray:
        """y(ξ l, 0) [m] of the state at ξ (for :func:`symbolic.simulation.simulate`)."""
        xi = np.asarray(xi, dtype=float)
        return self.model.field(self.state[None, : self.modes], np.array([self.length_m]), xi)[0]

    def velocity(self, xi: np.ndarray) -> np.ndarray:
        """The local velocity y_t(ξ l, 0) [m/s] of the state at ξ (Eq. 56)."""
        xi = np.asarray(xi, dtype=float)
        n, rows = self.modes, np.ones((xi.size, 1))
        return self.model.field_velocity(
            rows * self.state[:n],
            rows * self.state[n:],
            np.full(xi.size, self.length_m),
            np.full(xi.size, -self.car_speed_m_s),
            xi,
        )[1]

    def summary(self) -> dict[str, Any]:
        """The account of the estimate as plain values (for ``--json``)."""
        return {
            "system": self.system_name,
            "basis": self.basis,
            "modes": self.modes,
            "modes_estimated": self.modes_estimated,
            "points": self.points,
            "velocities_measured": self.velocities_measured,
            "condition_number": self.condition_number,
            "residual_rms_m": self.residual_rms_m,
            "residual_rms_m_s": self.residual_rms_m_s,
            "energy_J": self.energy_J,
            "mode_frequencies_Hz": [float(f) for f in self.mode_frequencies_Hz],
            "length_m": self.length_m,
            "car_speed_m_s": self.car_speed_m_s,
            "source": self.source,
            "note": self.note,
        }


def modal_state(
    model: CableModel,
    q: np.ndarray,
    q_dot: np.ndarray | None = None,
    *,
    length_m: float | None = None,
    source: str = "modal state",
) -> MeasuredState:
    """A modal state given directly in ``model``'s coordinates (q, and q̇, default zero),
    at ``length_m`` (default l0), the car at rest: nothing is estimated."""
    check_instance("model", model, CableModel)
    n = model.n
    q = np.asarray(q, dtype=float).ravel()
    q_dot = np.zeros(n) if q_dot is None else np.asarray(q_dot, dtype=float).ravel()
    for name, value in (("q", q), ("q_dot", q_dot)):
        if value.size != n or not np.all(np.isfinite(value)):
            raise ParameterError(name, f"<{value.size} values>", f"must be {n} finite numbers")
    l = _length(model, length_m)
    return _record(
        model,
        np.concatenate([q, q_dot]),
        l,
        0.0,
        modes_estimated=n,
        points=0,
        velocities_measured=True,
        condition_number=1.0,
        residual_rms_m=0.0,
        residual_rms_m_s=0.0,
        mode_frequencies_Hz=model.frozen_frequencies_Hz(l),
        source=source,
        note="modal state given: nothing estimated",
    )


def _record(
    model: CableModel, state: np.ndarray, length_m: float, speed: float, **account: Any
) -> MeasuredState:
    """The record of ``state`` in ``model`` with its energy (Eq. 61) and ``account``."""
    return MeasuredState(
        state=state,
        system_name=model.system.name,
        basis=model.basis.name,
        modes=model.n,
        length_m=length_m,
        car_speed_m_s=speed,
        energy_J=float(model.energy(state, [length_m, -speed, 0.0])),
        model=model,
        **account,
    )


def _length(model: CableModel, length_m: float | None) -> float:
    e = model.system.elevator
    if length_m is None:
        return float(e.initial_length_m)
    return check_range("length_m", length_m, e.final_length_m, e.initial_length_m, "m")


def estimate_modal_state(
    model: CableModel,
    measurement: RopeMeasurement,
    *,
    modes_estimated: int | None = None,
    length_m: float | None = None,
    car_speed_m_s: float = 0.0,
) -> MeasuredState:
    """The lowest ``modes_estimated`` (default: as many as points, at most n) natural modes
    of ``model`` fitted to ``measurement`` by least squares (module docstring), the rope
    ``length_m`` long (default l0), the car moving at ``car_speed_m_s`` (= −l̇, default at
    rest). A ParameterError for more modes than points or than n, for points outside
    (0, l), and for a condition number above :data:`MAX_CONDITION_NUMBER`."""
    check_instance("model", model, CableModel)
    check_instance("measurement", measurement, RopeMeasurement)
    n, p = model.n, measurement.points
    l = _length(model, length_m)
    v0 = check_range("car_speed_m_s", car_speed_m_s, -1e3, 1e3, "m/s")
    x = np.asarray(measurement.x_m, dtype=float)
    if p < 1 or not np.all((x > 0) & (x < l)):
        raise ParameterError(
            "measurement.x_m", x.tolist(), f"must be at least one point inside (0, {l:g}) m"
        )
    k = min(p, n) if modes_estimated is None else modes_estimated
    k = check_count(
        "modes_estimated",
        k,
        1,
        min(p, n),
        f"at most the {p} measured points and the model's n = {n}: more modes than "
        "independent measurements are not determined; estimate fewer or measure more points",
    )
    frequencies, vectors = model.frozen_modes(l)
    V = vectors[:, :k]
    xi = x / l
    psi, dpsi = model.basis.evaluate(xi, 0), model.basis.evaluate(xi, 1)
    B = psi @ V / math.sqrt(l)
    condition = float(np.linalg.cond(B))
    if not condition <= MAX_CONDITION_NUMBER:
        raise ParameterError(
            "measurement.x_m",
            x.tolist(),
            f"do not tell the lowest {k} modes apart: condition number {condition:.3g} > "
            f"{MAX_CONDITION_NUMBER:g} (a point at or near a node of a mode?)",
            "move the points or estimate fewer modes",
        )
    y = np.asarray(measurement.y_m, dtype=float)
    a = np.linalg.lstsq(B, y, rcond=None)[0]
    q = V @ a
    residual = float(np.sqrt(np.mean((y - B @ a) ** 2)))
    measured_t = measurement.y_t_m_s is not None
    # without velocities the rope is at rest in the shaft, y_t = 0 (seen from the moving
    # coordinates when the car moves)
    y_t = np.asarray(measurement.y_t_m_s, dtype=float) if measured_t else np.zeros(p)
    w, w_xi = psi @ q, dpsi @ q
    target = y_t - v0 / l * (0.5 * w + xi * w_xi) / math.sqrt(l)  # l̇/l = −v0/l
    b = np.linalg.lstsq(B, target, rcond=None)[0]
    residual_t = float(np.sqrt(np.mean((target - B @ b) ** 2))) if measured_t else None
    state = np.concatenate([q, V @ b])
    exact = " (k = p: the fit is exact and its residual checks nothing)" if k == p else ""
    note = (
        f"lowest {k} of {n} natural modes at l = {l:g} m estimated from {p} points{exact}; "
        f"the higher modes set to zero; "
        + ("velocities measured" if measured_t else "velocities not measured: rope at rest")
    )
    return _record(
        model,
        state,
        l,
        v0,
        modes_estimated=k,
        points=p,
        velocities_measured=measured_t,
        condition_number=condition,
        residual_rms_m=residual,
        residual_rms_m_s=residual_t,
        mode_frequencies_Hz=frequencies[:k],
        source=measurement.source,
        note=note,
    )


def _column(header: list[str], index: int, names: dict[str, float]) -> float | None:
    return names.get(header[index]) if index < len(header) else None


def read_measurement(
    path: str | Path, length_m: float, *, key: str = "--initial-state"
) -> RopeMeasurement:
    """A measurement from a CSV file: header ``x_m,y_m`` or ``x_m,y_m,y_t_m_s`` (``y_mm``
    and ``y_t_mm_s`` in millimetres), one point a row, x finite, inside (0, ``length_m``),
    strictly increasing; every value finite. A ParameterError of one line for a bad file,
    naming its line."""
    path = Path(path)
    allowed = (
        "must be x_m, then y_m or y_mm, then optionally y_t_m_s or y_t_mm_s (units in the names)"
    )
    try:
        with path.open(newline="", encoding="utf-8") as handle:
            rows = [(i, row) for i, row in enumerate(csv.reader(handle), 1) if any(row)]
    except (OSError, UnicodeDecodeError, csv.Error) as error:
        reason = getattr(error, "strerror", None) or str(error)
        raise ParameterError(key, str(path), f"cannot be read: {reason}") from None
    if not rows:
        raise ParameterError(key, str(path), "is empty")
    header = [h.strip() for h in rows[0][1]]
    factors = [
        _column(header, 0, POSITION_COLUMNS),
        _column(header, 1, DISPLACEMENT_COLUMNS),
        _column(header, 2, VELOCITY_COLUMNS) if len(header) == 3 else 1.0,
    ]
    if len(header) not in (2, 3) or None in factors:
        raise ParameterError(f"{key} header", ",".join(header), allowed)
    values = []
    for line, row in rows[1:]:
        if len(row) != len(header):
            raise ParameterError(
                key, str(path), f"line {line}: has {len(row)} values, the header {len(header)}"
            )
        try:
            numbers = [float(v) for v in row]
        except ValueError:
            raise ParameterError(
                key, str(path), f"line {line}: {','.join(row)!r} is not a row of numbers"
            ) from None
        if not all(math.isfinite(v) for v in numbers):
            raise ParameterError(key, str(path), f"line {line}: a value is not finite")
        if not 0 < numbers[0] < length_m:
            raise ParameterError(
                key,
                str(path),
                f"line {line}: x_m = {numbers[0]:g} must be inside (0, {length_m:g}) m "
                "(from the sheave, x = 0, to the car at departure)",
            )
        if values and numbers[0] <= values[-1][0]:
            what = "repeats" if numbers[0] == values[-1][0] else "is below"
            raise ParameterError(
                key,
                str(path),
                f"line {line}: x_m = {numbers[0]:g} {what} the previous point: "
                "x must increase strictly (sorted, no duplicates)",
            )
        values.append(numbers)
    if not values:
        raise ParameterError(key, str(path), "has a header but no points")
    data = np.array(values)
    return RopeMeasurement(
        x_m=data[:, 0] * factors[0],
        y_m=data[:, 1] * factors[1],
        y_t_m_s=data[:, 2] * factors[2] if len(header) == 3 else None,
        source=str(path),
    )


def measured_state_from_file(
    model: CableModel,
    path: str | Path,
    *,
    modes_estimated: int | None = None,
    key: str = "--initial-state",
) -> MeasuredState:
    """The state at departure (l0, car at rest) estimated from the CSV file ``path``
    (:func:`read_measurement`, :func:`estimate_modal_state`)."""
    measurement = read_measurement(path, model.system.elevator.initial_length_m, key=key)
    try:
        return estimate_modal_state(model, measurement, modes_estimated=modes_estimated)
    except ParameterError as error:  # named as the command line names them
        names = {"modes_estimated": "--estimate-modes", "measurement.x_m": f"{key} x_m"}
        if error.key not in names:
            raise
        raise ParameterError(names[error.key], error.value, error.allowed, error.hint) from None

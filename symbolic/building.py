"""The building that sways the hoist rope: its floors, first mode and sway input.

``[building]`` in a case file (all SI; floor f stands at z = (f − 1) × floor height):

    height_m, floor_height_m, lowest_served_floor, highest_served_floor,
    machine_room_height_m (default height_m: the drive sheave's level),
    period_s (first-mode period; default 0.025 H s, the rule of thumb for tall buildings),
    mode_shape (a key of MODE_SHAPES), top_amplitude_m (sway at the machine room),
    damping_ratio (the rope's modal damping ζ).

Default ζ = 0.01 (:data:`DEFAULT_DAMPING_RATIO`). It is an assumption, not a measurement
of these ropes: the lateral damping of a steel hoist rope is small and is identified from
free-vibration tests of the installed ropes (the rope-sway literature does so); 1 % is of
the order EN 1991-1-4 Annex F gives for steel structures (logarithmic decrement 0.05,
ζ = δ/2π ≈ 0.8 %). The steady amplitude near resonance scales like 1/ζ: give a measured
value with ``--damping`` where there is one. ζ = 0 reproduces the paper's undamped model.

The sway at the machine room is a :class:`Harmonics` (u_top(t) = Re Σ a_j e^(iω_j t)):
one harmonic, a record read from CSV (:func:`read_record`), or a seeded narrow-band random
sway (:func:`narrow_band_sway`).
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.parameters import Elevator, _Checked, _param

__all__ = [
    "DEFAULT_DAMPING_RATIO",
    "MODE_SHAPES",
    "RECORD_UNITS",
    "Building",
    "Harmonics",
    "building_from_mapping",
    "default_building_table",
    "harmonic_sway",
    "load_building",
    "narrow_band_sway",
    "read_record",
]

DEFAULT_DAMPING_RATIO = 0.01
PERIOD_PER_HEIGHT_S_M = 0.025  # T ≈ 0.025 H s for a height H in m


def _cantilever(s: np.ndarray) -> np.ndarray:
    """First bending mode of a uniform cantilever clamped at the ground, φ(1) = 1."""
    b = 1.8751040687119611  # β H, the first root of cos β cosh β = −1
    sigma = (np.cosh(b) + np.cos(b)) / (np.sinh(b) + np.sin(b))

    def shape(v: np.ndarray) -> np.ndarray:
        return np.cosh(b * v) - np.cos(b * v) - sigma * (np.sinh(b * v) - np.sin(b * v))

    return shape(s) / shape(np.array(1.0))


# name -> φ(z/H), the building's first-mode shape with φ(0) = 0 and φ(1) = 1
MODE_SHAPES: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "linear": lambda s: np.asarray(s, dtype=float),
    "cantilever": _cantilever,
    "shear": lambda s: np.sin(0.5 * np.pi * np.asarray(s, dtype=float)),
}


@dataclass(frozen=True, kw_only=True)
class Building(_Checked):
    """A building's height, served floors, first mode and the rope's damping (SI)."""

    height_m: float = _param("m", doc="H, height of the building")
    floor_height_m: float = _param("m", doc="storey height")
    lowest_served_floor: int = _param("", "count", default=1)
    highest_served_floor: int = _param("", "count")
    top_amplitude_m: float = _param("m", doc="sway amplitude at the machine room")
    damping_ratio: float = _param("", "nonnegative", default=DEFAULT_DAMPING_RATIO)
    mode_shape: str = "linear"
    period_s: float | None = field(default=None)
    machine_room_height_m: float | None = field(default=None)

    def _check_relations(self) -> None:
        for name in ("period_s", "machine_room_height_m"):
            value = getattr(self, name)
            if value is None:
                continue
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ParameterError(name, value, "must be a finite number > 0")
            if not (math.isfinite(value) and value > 0):
                raise ParameterError(name, value, "must be a finite number > 0")
            object.__setattr__(self, name, float(value))
        if self.period_s is None:
            object.__setattr__(self, "period_s", PERIOD_PER_HEIGHT_S_M * self.height_m)
        if self.machine_room_height_m is None:
            object.__setattr__(self, "machine_room_height_m", self.height_m)
        if self.mode_shape not in MODE_SHAPES:
            raise ParameterError(
                "mode_shape", self.mode_shape, "must be one of " + ", ".join(sorted(MODE_SHAPES))
            )
        if self.damping_ratio >= 1:
            raise ParameterError("damping_ratio", self.damping_ratio, "must be in [0, 1)")
        if self.machine_room_height_m > self.height_m:
            raise ParameterError(
                "machine_room_height_m",
                self.machine_room_height_m,
                f"must be <= height_m = {self.height_m} [m]",
            )
        if self.highest_served_floor < self.lowest_served_floor:
            raise ParameterError(
                "highest_served_floor",
                self.highest_served_floor,
                f"must be >= lowest_served_floor = {self.lowest_served_floor}",
            )
        top = self.floor_level_m(self.highest_served_floor)
        if top >= self.machine_room_height_m:
            raise ParameterError(
                "highest_served_floor",
                self.highest_served_floor,
                f"stands at {top:g} m, must be below the machine room at "
                f"{self.machine_room_height_m:g} m",
            )

    @property
    def frequency_Hz(self) -> float:
        """The first-mode frequency 1 / period."""
        return 1.0 / self.period_s

    @property
    def floors(self) -> np.ndarray:
        """The served floors' numbers."""
        return np.arange(self.lowest_served_floor, self.highest_served_floor + 1)

    def floor_level_m(self, floor: Any) -> Any:
        """z of a floor's car position [m]."""
        return (np.asarray(floor) - 1) * self.floor_height_m

    def rope_length_m(self, floor: Any) -> Any:
        """l: the rope from the sheave at the machine room down to the car at ``floor``."""
        return self.machine_room_height_m - self.floor_level_m(floor)

    def shape(self, height_m: Any) -> np.ndarray:
        """φ(z/H) of the first mode at heights z."""
        return MODE_SHAPES[self.mode_shape](np.asarray(height_m, dtype=float) / self.height_m)

    def shape_expression(self, height: Any) -> Any:
        """φ(z/H) as a CasADi expression of the height (or numbers): the Chebyshev
        interpolant of degree 24 of the mode shape on [0, H] (exact for ``linear``, within
        1e-13 for the others, all smooth)."""
        degree = 24
        s = np.cos(np.pi * (np.arange(degree + 1) + 0.5) / (degree + 1))
        coef = np.polynomial.chebyshev.chebfit(s, self.shape(self.height_m * (s + 1) / 2), degree)
        x = 2 * height / self.height_m - 1
        T, total = [1, x], coef[0] + coef[1] * x
        for k in range(2, degree + 1):
            T.append(2 * x * T[-1] - T[-2])
            total = total + coef[k] * T[-1]
        return total

    def car_ratio(self, floor: Any) -> np.ndarray:
        """u_car / u_top = φ(z_car) / φ(z_top) at a floor."""
        return self.shape(self.floor_level_m(floor)) / self.shape(self.machine_room_height_m)

    def scaled(self, length_ratio: float, time_ratio: float) -> Building:
        """The laboratory counterpart: lengths times ``length_ratio`` (l0m/l0p), the period
        times ``time_ratio`` (Eq. 7); floors, shape and ζ carried over."""
        return self.with_options(
            height_m=self.height_m * length_ratio,
            floor_height_m=self.floor_height_m * length_ratio,
            machine_room_height_m=self.machine_room_height_m * length_ratio,
            top_amplitude_m=self.top_amplitude_m * length_ratio,
            period_s=self.period_s * time_ratio,
        )


def building_from_mapping(data: Any) -> Building:
    """The ``[building]`` table of a case file as a :class:`Building` (one-line errors with
    the key ``building.NAME``)."""
    from hoistcable.symbolic.config import build

    return build(Building, data, "building.")


def _builtin_building_table() -> dict[str, Any]:
    import tomllib
    from importlib import resources

    text = (
        resources.files("hoistcable.symbolic").joinpath("data", "building.toml").read_text("utf-8")
    )
    return tomllib.loads(text)


def default_building_table(elevator: Elevator) -> dict[str, Any]:
    """The ``[building]`` assumed for a prototype whose case gives none (``building.toml``):
    the car starts at the lowest served floor with the machine room l0 above it, and the
    travel is divided into whole storeys of about the assumed storey height."""
    table = _builtin_building_table()
    storeys = max(1, round(elevator.travel_m / table["floor_height_m"]))
    lowest = table["lowest_served_floor"]
    return {
        **table,
        "height_m": elevator.initial_length_m + (lowest - 1) * elevator.travel_m / storeys,
        "floor_height_m": elevator.travel_m / storeys,
        "highest_served_floor": lowest + storeys,
    }


def load_building(path: str | Path | None = None) -> Building:
    """The building of a case file (:attr:`Case.building`), the paper's when no file is
    given."""
    from hoistcable.symbolic.config import load_case

    return load_case(path).building


@dataclass(frozen=True)
class Harmonics:
    """Sway at the machine room, u_top(t) = Re Σ_j a_j e^(i 2π f_j t) [m]; ``period_s``
    is the time over which the sum repeats (None for a single harmonic)."""

    frequency_Hz: np.ndarray
    amplitude_m: np.ndarray
    period_s: float | None = None
    source: str = "harmonic"

    def __post_init__(self) -> None:
        f = np.atleast_1d(np.asarray(self.frequency_Hz, dtype=float))
        a = np.atleast_1d(np.asarray(self.amplitude_m, dtype=complex))
        if f.shape != a.shape or f.size == 0 or not np.all(np.isfinite(f)) or np.any(f <= 0):
            raise ParameterError("sway", f"{f.size} harmonics", "need frequencies > 0 [Hz]")
        if f.size > 1:
            cycles = f * (self.period_s or 0.0)
            if self.period_s is None or np.any(np.abs(cycles - np.rint(cycles)) > 1e-6):
                raise ParameterError(
                    "sway", f"{f.size} harmonics", "need a period_s with whole cycles of each"
                )
        object.__setattr__(self, "frequency_Hz", f)
        object.__setattr__(self, "amplitude_m", a)

    @property
    def dominant_frequency_Hz(self) -> float:
        """The frequency of the largest harmonic."""
        return float(self.frequency_Hz[np.argmax(np.abs(self.amplitude_m))])

    @property
    def peak_m(self) -> float:
        """The largest |u_top| over a repetition (sampled, see :meth:`samples`)."""
        return float(np.abs(self.samples(self.amplitude_m[:, None])).max())

    def signal_m(self, time_s: np.ndarray) -> np.ndarray:
        """u_top(t)."""
        phase = np.exp(2j * np.pi * np.outer(time_s, self.frequency_Hz))
        return (phase @ self.amplitude_m).real

    def samples(self, amplitudes: np.ndarray, per_period: int = 16) -> np.ndarray:
        """Re Σ_j A_jm e^(iω_j t) for each column m of ``amplitudes`` (harmonics x m) at
        ``per_period`` samples or more per period of the highest harmonic over one
        repetition (an inverse FFT; (samples, m)). The largest sample of a harmonic is
        within 1 − cos(π/per_period) of its amplitude (1.9 % at 16)."""
        A = np.atleast_2d(np.asarray(amplitudes, dtype=complex))
        if self.frequency_Hz.size == 1:
            t = np.arange(per_period) / (per_period * self.frequency_Hz[0])
            return (np.exp(2j * np.pi * self.frequency_Hz[0] * t)[:, None] * A[0]).real
        bins = np.rint(self.frequency_Hz * self.period_s).astype(int)
        size = 1 << int(np.ceil(np.log2(per_period * bins.max())))
        spectrum = np.zeros((size // 2 + 1, A.shape[1]), dtype=complex)
        np.add.at(spectrum, bins, A * (size / 2))
        return np.fft.irfft(spectrum, n=size, axis=0)


def harmonic_sway(building: Building) -> Harmonics:
    """The building swaying in its first mode at the top amplitude."""
    return Harmonics(np.array([building.frequency_Hz]), np.array([building.top_amplitude_m]))


def narrow_band_sway(
    building: Building, *, seed: int, harmonics: int = 64, bandwidth: float = 0.02
) -> Harmonics:
    """A seeded random sway: ``harmonics`` equally spaced components within ±4 × bandwidth
    of the building's frequency f_b, with amplitudes from the spectrum of a single mode of
    damping ``bandwidth`` under white noise, |H(f)|² = 1 / ((1 − r²)² + (2 ζ_b r)²),
    r = f/f_b, and uniform random phases; scaled so that its RMS is that of the harmonic
    sway of the top amplitude (a/√2). The frequencies are multiples of Δf: it repeats
    after 1/Δf."""
    if not (isinstance(harmonics, int) and harmonics >= 2):
        raise ParameterError("harmonics", harmonics, "must be a whole number >= 2")
    if not (0 < bandwidth < 0.25):
        raise ParameterError("bandwidth", bandwidth, "must be in (0, 0.25)")
    fb = building.frequency_Hz
    df = 8 * bandwidth * fb / harmonics
    f = df * (np.rint(fb * (1 - 4 * bandwidth) / df) + np.arange(harmonics))  # whole cycles
    r = f / fb
    spectrum = 1.0 / ((1 - r**2) ** 2 + (2 * bandwidth * r) ** 2)
    phases = np.random.default_rng(seed).uniform(0.0, 2 * np.pi, harmonics)
    a = np.sqrt(spectrum) * np.exp(1j * phases)
    a *= building.top_amplitude_m / np.sqrt(np.sum(np.abs(a) ** 2))  # RMS = a_top / √2
    return Harmonics(f, a, 1.0 / df, f"narrow-band random, seed {seed}")


# column name -> (kind, factor to SI)
RECORD_UNITS: dict[str, tuple[str, float]] = {
    "displacement_m": ("displacement", 1.0),
    "displacement_mm": ("displacement", 1e-3),
    "displacement_cm": ("displacement", 1e-2),
    "acceleration_m_s2": ("acceleration", 1.0),
    "acceleration_gal": ("acceleration", 1e-2),
    "acceleration_g": ("acceleration", 9.80665),
}
TIME_UNITS = {"time_s": 1.0, "time_ms": 1e-3}
MAX_RECORD_HARMONICS = 400


def _tukey(size: int, fraction: float) -> np.ndarray:
    """A window flat in the middle with cosine tapers over ``fraction`` of its length."""
    w = np.ones(size)
    edge = max(int(fraction * size / 2), 1)
    ramp = 0.5 * (1 - np.cos(np.pi * np.arange(edge) / edge))
    w[:edge], w[size - edge :] = ramp, ramp[::-1]
    return w


def read_record(path: str | Path, *, key: str = "--record") -> Harmonics:
    """A CSV record of the machine room's sway as harmonics.

    Header: a time column (``time_s`` or ``time_ms``) and one of :data:`RECORD_UNITS`.
    Times must be finite and strictly increasing, values finite, at least 16 rows. The
    record is resampled linearly to its median step, its mean removed, transformed by FFT.
    An acceleration has its linear trend removed and 5 % cosine tapers at both ends, loses
    the components below a tenth of its peak frequency (baseline drift), and becomes a
    displacement by dividing each component by −ω². The record is taken as periodic over
    its length; the largest components that hold 99.9 % of its variance are kept (at most
    400)."""
    path = Path(path)
    try:
        with path.open(newline="", encoding="utf-8") as handle:
            rows = list(csv.reader(handle))
    except OSError as error:
        raise ParameterError(key, str(path), f"cannot be read: {error.strerror}") from None
    if not rows:
        raise ParameterError(key, str(path), "is empty")
    header = [h.strip() for h in rows[0]]
    times = [h for h in header if h in TIME_UNITS]
    values = [h for h in header if h in RECORD_UNITS]
    if len(header) != 2 or len(times) != 1 or len(values) != 1:
        allowed = "a header of two columns: " + " or ".join(TIME_UNITS) + " and one of "
        raise ParameterError(f"{key} header", ",".join(header), allowed + ", ".join(RECORD_UNITS))
    try:
        data = np.array([[float(v) for v in row] for row in rows[1:] if row], dtype=float)
    except ValueError as error:
        raise ParameterError(key, str(path), f"has a value that is not a number: {error}") from None
    if data.ndim != 2 or data.shape[0] < 16 or data.shape[1] != 2:
        raise ParameterError(key, str(path), "needs at least 16 rows of two numbers")
    if not np.all(np.isfinite(data)):
        row = int(np.argmax(~np.all(np.isfinite(data), axis=1))) + 2
        raise ParameterError(key, str(path), f"has a value that is not finite (line {row})")
    column = header.index(times[0])
    t = data[:, column] * TIME_UNITS[times[0]]
    u = data[:, 1 - column]
    kind, factor = RECORD_UNITS[values[0]]
    steps = np.diff(t)
    if np.any(steps <= 0):
        row = int(np.argmax(steps <= 0)) + 3
        raise ParameterError(key, str(path), f"time must increase strictly (line {row})")
    dt = float(np.median(steps))
    grid = t[0] + dt * np.arange(int(np.floor((t[-1] - t[0]) / dt + 1e-6)) + 1)
    signal = np.interp(grid, t, u) * factor
    freqs = np.fft.rfftfreq(grid.size, dt)
    if kind == "acceleration":
        signal = signal - np.polyval(np.polyfit(grid, signal, 1), grid)
        window = _tukey(grid.size, 0.1)
        signal = signal * window / window.mean()  # the window's coherent gain restored
    signal = signal - signal.mean()
    spectrum = np.fft.rfft(signal) * 2 / grid.size
    spectrum[0] = 0.0
    if kind == "acceleration":
        # high-pass below a tenth of the acceleration's peak frequency (baseline drift
        # would grow like 1/ω² in the displacement), then divide by −ω²
        cut = 0.1 * freqs[np.argmax(np.abs(spectrum))]
        spectrum[freqs < cut] = 0.0
        spectrum[1:] /= -((2 * np.pi * freqs[1:]) ** 2)
    power = np.abs(spectrum) ** 2
    if power.sum() == 0:
        raise ParameterError(key, str(path), "has no sway (constant after its mean is removed)")
    order = np.argsort(power)[::-1]
    kept = int(np.searchsorted(np.cumsum(power[order]) / power.sum(), 0.999)) + 1
    keep = np.sort(order[: min(kept, MAX_RECORD_HARMONICS)])
    # the sample times start at 0 in the harmonics' clock
    return Harmonics(freqs[keep], spectrum[keep], grid.size * dt, f"record {path.name}")

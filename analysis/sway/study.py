"""Building sway studies at parking floors: the resonance map, the steady state under
harmonic (or recorded, or random) sway, safe parking floors and the laboratory counterpart.

Every input (period, amplitude, clearance, record) is the prototype building's. With
``target="model"`` they are carried to the scaled model by the scaling laws (lengths by
l0m/l0p, times by Eq. 7: :class:`symbolic.scaling.Similarity`) and the study runs on the
model's band, in the model's units; the laboratory counterpart is reported for both.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from hoistcable.symbolic.building import Building, Harmonics, harmonic_sway, read_record
from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.parameters import Case
from hoistcable.symbolic.scaling import Similarity
from hoistcable.symbolic.sway import FloorResponse, RopeSway, floor_response

__all__ = [
    "SwayStudy",
    "format_sway",
    "lab_counterpart",
    "plot_sway",
    "resonance_map",
    "sway_study",
]

DEFAULT_MODES = 22  # layered basis: frequencies to 1e-7 at every length of the paper's trip
DEFAULT_BAND = 0.1  # ±10 % of the building's frequency
DEFAULT_CLEARANCE_M = 0.2  # rope to shaft wall; an assumption, give the shaft's own


@dataclass(frozen=True)
class ResonanceMap:
    """The rope's first natural frequencies at every served floor and the floors where one
    lies within ±band (relative) of the building's frequency."""

    floors: np.ndarray
    rope_length_m: np.ndarray
    frequencies_Hz: np.ndarray  # (floors, modes)
    building_frequency_Hz: float
    band: float
    resonant_floors: list[int]

    @property
    def band_Hz(self) -> tuple[float, float]:
        f = self.building_frequency_Hz
        return (f * (1 - self.band), f * (1 + self.band))


def resonance_map(
    model: CableModel,
    building: Building,
    building_frequency_Hz: float,
    band: float,
    frequencies: int = 3,
) -> ResonanceMap:
    """:class:`ResonanceMap` from :meth:`CableModel.frozen_frequencies_Hz` at each floor."""
    if not (np.isfinite(band) and 0 < band < 1):
        raise ParameterError("--band", band, "must be a relative half-width in (0, 1)")
    floors = building.floors
    lengths = building.rope_length_m(floors).astype(float)
    table = np.array([model.frozen_frequencies_Hz(l)[:frequencies] for l in lengths])
    lo, hi = building_frequency_Hz * (1 - band), building_frequency_Hz * (1 + band)
    hit = np.any((table >= lo) & (table <= hi), axis=1)
    return ResonanceMap(
        floors, lengths, table, building_frequency_Hz, band, [int(f) for f in floors[hit]]
    )


def lab_counterpart(
    case: Case, building: Building, sway: Harmonics, band: float, clearance_m: float
) -> dict:
    """The scaled model's shaking that reproduces the building's case: the period and
    frequency band by the time scale of Eq. (7), amplitudes and clearance by l0m/l0p."""
    s = Similarity.between(case.prototype, case.model)
    f = sway.dominant_frequency_Hz / s.time_ratio
    return {
        "length_ratio": s.length_ratio,
        "time_ratio": s.time_ratio,
        "period_s": 1.0 / f,
        "frequency_Hz": f,
        "band_Hz": [f * (1 - band), f * (1 + band)],
        "top_amplitude_m": sway.peak_m * s.length_ratio,
        "clearance_m": clearance_m * s.length_ratio,
        "floor_height_m": building.floor_height_m * s.length_ratio,
    }


@dataclass(frozen=True)
class SwayStudy:
    """Resonance map, steady state per floor and recommendations of one case."""

    target: str
    building: Building
    sway: Harmonics
    damping_ratio: float
    clearance_m: float
    map: ResonanceMap
    floors: list[FloorResponse]
    lab: dict
    modes: int
    basis: str
    frequencies: int
    warnings: list[str] = field(default_factory=list)
    wind: dict = field(default_factory=dict)

    @property
    def safe_floors(self) -> list[int]:
        """Floors where the rope's sway relative to the shaft stays below the clearance."""
        return [r.floor for r in self.floors if r.relative_amplitude_m < self.clearance_m]

    @property
    def floors_to_avoid(self) -> list[int]:
        return [r.floor for r in self.floors if r.relative_amplitude_m >= self.clearance_m]

    def summary(self) -> dict:
        b = self.building
        return {
            "target": self.target,
            "sway": self.sway.source,
            "building_frequency_Hz": self.map.building_frequency_Hz,
            "building_period_s": 1.0 / self.map.building_frequency_Hz,
            "band_Hz": list(self.map.band_Hz),
            "top_amplitude_m": self.sway.peak_m,
            "mode_shape": b.mode_shape,
            "damping_ratio": self.damping_ratio,
            "clearance_m": self.clearance_m,
            "modes": self.modes,
            "basis": self.basis,
            "floors": [r.as_dict(self.frequencies) for r in self.floors],
            "resonant_floors": self.map.resonant_floors,
            "safe_floors": self.safe_floors,
            "floors_to_avoid": self.floors_to_avoid,
            "lab_counterpart": self.lab,
            "wind": self.wind,
            "warnings": self.warnings,
        }


WIND_SAMPLES = 9  # frequencies across the building's band for the wind recommendation


def _zones(floors: list[int]) -> list[list[int]]:
    """Runs of consecutive floors as [first, last]."""
    out: list[list[int]] = []
    for f in floors:
        if out and f == out[-1][1] + 1:
            out[-1][1] = f
        else:
            out.append([f, f])
    return out


def wind_recommendation(
    rope: RopeSway,
    building: Building,
    sway: Harmonics,
    band: float,
    damping_ratio: float,
    clearance_m: float,
) -> dict:
    """Where to park the car under wind: the wind sways the building in its first mode,
    at a frequency known only within ±band; a floor is recommended when the rope's steady
    sway relative to the shaft stays below the clearance at every one of
    :data:`WIND_SAMPLES` frequencies across the band (amplitude the sway's peak), the
    floors ranked by that worst amplitude. The zones to avoid are the runs of the others."""
    f0 = sway.dominant_frequency_Hz
    frequencies = f0 * np.linspace(1 - band, 1 + band, WIND_SAMPLES)
    worst = {
        int(floor): float(
            rope.relative_amplitudes(
                building, int(floor), frequencies, sway.peak_m, damping_ratio
            ).max()
        )
        for floor in building.floors
    }
    park = sorted((f for f, a in worst.items() if a < clearance_m), key=worst.get)
    avoid = sorted(f for f, a in worst.items() if a >= clearance_m)
    return {
        "frequencies_Hz": frequencies.tolist(),
        "top_amplitude_m": sway.peak_m,
        "clearance_m": clearance_m,
        "park_floors": park,
        "best_floor": park[0] if park else None,
        "zones_to_avoid": _zones(avoid),
        "worst_relative_amplitude_m": {str(f): a for f, a in worst.items()},
    }


def _model_against_prototype(
    case: Case, building: Building, s: Similarity, modes: int, basis: str
) -> list[float]:
    """The range over the floors of f1 of the model's band mapped back by Eq. (7) over f1
    of the prototype's rope: 1 where the model reproduces the rope's resonances."""
    ratios = []
    for target, here in (("prototype", building), ("model", building.scaled(s.length_ratio, 1))):
        model = CableModel(case.target(target), modes, basis)
        lengths = here.rope_length_m(here.floors)
        ratios.append(np.array([model.frozen_frequencies_Hz(l)[0] for l in lengths]))
    mapped = ratios[1] * s.time_ratio / ratios[0]
    return [float(mapped.min()), float(mapped.max())]


def _scaled_sway(sway: Harmonics, s: Similarity) -> Harmonics:
    period = None if sway.period_s is None else sway.period_s * s.time_ratio
    return Harmonics(
        sway.frequency_Hz / s.time_ratio, sway.amplitude_m * s.length_ratio, period, sway.source
    )


def sway_study(
    case: Case,
    *,
    target: str = "prototype",
    record: str | Path | None = None,
    sway: Harmonics | None = None,
    damping_ratio: float | None = None,
    band: float = DEFAULT_BAND,
    clearance_m: float = DEFAULT_CLEARANCE_M,
    modes: int = DEFAULT_MODES,
    basis: str = "layered",
    frequencies: int = 3,
) -> SwayStudy:
    """The study of the case's building swaying harmonically in its first mode (or by
    ``record``, a CSV read by :func:`symbolic.building.read_record`, or the given
    ``sway``)."""
    building = case.building
    if not (np.isfinite(clearance_m) and clearance_m > 0):
        raise ParameterError("--clearance", clearance_m, "must be a distance > 0 [m]")
    if not (isinstance(frequencies, int) and 3 <= frequencies <= modes):
        raise ParameterError(
            "--frequencies", frequencies, f"must be a whole number from 3 to --modes = {modes}"
        )
    zeta = building.damping_ratio if damping_ratio is None else damping_ratio
    if not (np.isfinite(zeta) and 0 <= zeta < 1):
        raise ParameterError("--damping", zeta, "must be a damping ratio in [0, 1)")
    if sway is None:
        sway = read_record(record) if record is not None else harmonic_sway(building)
    system = case.target(target)
    s = Similarity.between(case.prototype, case.model)
    lab = lab_counterpart(case, building, sway, band, clearance_m)
    here, clearance = building, clearance_m
    if target == "model":
        here = building.scaled(s.length_ratio, s.time_ratio)
        sway, clearance = _scaled_sway(sway, s), clearance_m * s.length_ratio
    model = CableModel(system, modes, basis)
    rope = RopeSway(model)
    fmap = resonance_map(model, here, sway.dominant_frequency_Hz, band, frequencies)
    floors = [
        floor_response(rope, here, int(f), sway, damping_ratio=zeta, frequencies=frequencies)
        for f in here.floors
    ]
    lab["first_frequency_ratio"] = _model_against_prototype(case, building, s, modes, basis)
    wind = wind_recommendation(rope, here, sway, band, zeta, clearance)
    e = system.elevator
    warnings = []
    lengths = fmap.rope_length_m
    if lengths.max() > e.initial_length_m * 1.001 or lengths.min() < e.final_length_m * 0.999:
        warnings.append(
            f"the rope lengths at the served floors, {lengths.min():.4g}-{lengths.max():.4g} m, "
            f"leave the elevator's travel {e.final_length_m:g}-{e.initial_length_m:g} m for "
            "which the basis was built"
        )
    return SwayStudy(
        target,
        here,
        sway,
        zeta,
        clearance,
        fmap,
        floors,
        lab,
        modes,
        basis,
        frequencies,
        warnings,
        wind,
    )


def format_sway(study: SwayStudy) -> str:
    """The study as text: one line per floor, then the recommendations."""
    m = study.map
    lo, hi = m.band_Hz
    lines = [
        f"{study.target}: building {m.building_frequency_Hz:.4g} Hz "
        f"(period {1 / m.building_frequency_Hz:.4g} s, band {lo:.4g}-{hi:.4g} Hz), "
        f"{study.sway.source}, ζ = {study.damping_ratio:g}, "
        f"n = {study.modes} {study.basis}",
        f"{'floor':>5} {'l [m]':>8} {'f1 [Hz]':>8} {'f2 [Hz]':>8} {'f3 [Hz]':>8} "
        f"{'|y| [m]':>10} {'at x [m]':>8} {'rel [m]':>10} {'ampl.':>8}",
    ]
    for r in study.floors:
        f = r.natural_frequencies_Hz
        mark = " resonant" if r.floor in m.resonant_floors else ""
        lines.append(
            f"{r.floor:>5} {r.rope_length_m:>8.4g} {f[0]:>8.4g} {f[1]:>8.4g} {f[2]:>8.4g} "
            f"{r.steady_amplitude_m:>10.4g} {r.position_m:>8.4g} {r.relative_amplitude_m:>10.4g} "
            f"{r.amplification:>8.4g}{mark}"
        )

    def listed(floors: list[int]) -> str:
        return ", ".join(map(str, floors)) if floors else "none"

    lab = study.lab
    lines += [
        f"resonant floors (a rope mode within the band): {listed(m.resonant_floors)}",
        f"safe parking floors (sway relative to the shaft < {study.clearance_m:g} m): "
        f"{listed(study.safe_floors)}",
        f"floors to avoid: {listed(study.floors_to_avoid)}",
        _wind_text(study.wind),
        f"laboratory counterpart: shake the model at {lab['frequency_Hz']:.4g} Hz "
        f"(period {lab['period_s']:.4g} s, band {lab['band_Hz'][0]:.4g}-{lab['band_Hz'][1]:.4g}"
        f" Hz) with {lab['top_amplitude_m']:.4g} m at the band guide; clearance "
        f"{lab['clearance_m']:.4g} m; its first rope frequency, mapped back, is "
        f"{lab['first_frequency_ratio'][0]:.4g}-{lab['first_frequency_ratio'][1]:.4g} "
        "times the prototype's over the floors",
    ]
    lines += [f"warning: {w}" for w in study.warnings]
    return "\n".join(lines)


def _wind_text(wind: dict) -> str:
    f = wind["frequencies_Hz"]
    zones = ", ".join(f"{a}-{b}" if a != b else f"{a}" for a, b in wind["zones_to_avoid"])
    best = wind["park_floors"][:5]
    return (
        f"under wind (the building anywhere in {f[0]:.4g}-{f[-1]:.4g} Hz): park at floors "
        f"{', '.join(map(str, best)) if best else 'none'}"
        f"{' (best first, of ' + str(len(wind['park_floors'])) + ' safe)' if best else ''}; "
        f"zones to avoid: {zones or 'none'}"
    )


def plot_sway(study: SwayStudy | dict):
    """(a) the resonance map, floors against the rope's frequencies with the building's
    band; (b) the steady amplitude against floor with the clearance line. From a study or
    its :meth:`SwayStudy.summary`."""
    import matplotlib.pyplot as plt

    from hoistcable.analysis.plots import log_axis

    data = study.summary() if isinstance(study, SwayStudy) else study
    rows = data["floors"]
    floors = [r["floor"] for r in rows]
    table = np.array([r["natural_frequencies_Hz"] for r in rows])
    fig, (a, b) = plt.subplots(1, 2, figsize=(11.0, 5.5), sharey=True)
    for k in range(table.shape[1]):
        a.plot(table[:, k], floors, ".-", ms=3, label=f"mode {k + 1}")
    a.axvspan(*data["band_Hz"], color="tab:red", alpha=0.2, label="building's band")
    a.axvline(data["building_frequency_Hz"], color="tab:red", lw=1)
    log_axis(a, "x")
    a.set_xlabel("natural frequency of the rope [Hz]")
    a.set_ylabel("floor of the car")
    a.set_title(f"(a) resonance map, {data['target']}")
    a.legend(fontsize=8)
    b.plot([r["steady_amplitude_m"] for r in rows], floors, ".-", label="|y| largest")
    b.plot([r["relative_amplitude_m"] for r in rows], floors, ".-", label="relative to shaft")
    clearance = data["clearance_m"]
    b.axvline(clearance, color="k", ls="--", label=f"clearance {clearance:.3g} m")
    log_axis(b, "x")
    b.set_xlabel("steady sway amplitude of the rope [m]")
    b.set_title(f"(b) steady state, ζ = {data['damping_ratio']:g}")
    b.legend(fontsize=8)
    for axis in (a, b):
        axis.grid(True, alpha=0.3)
    return fig

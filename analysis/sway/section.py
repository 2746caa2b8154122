"""The building-sway section of the report: :func:`sway_account` computes everything the
section shows as plain JSON data, :func:`sway_html` draws its figures and writes its HTML
from that data alone (so a saved account can be rendered again)."""

from __future__ import annotations

import dataclasses
import html
from pathlib import Path
from typing import Any

from hoistcable.analysis.report.page import table
from hoistcable.analysis.sway.study import (
    DEFAULT_BAND,
    DEFAULT_CLEARANCE_M,
    DEFAULT_MODES,
    plot_sway,
    sway_study,
)
from hoistcable.analysis.sway.trips import SLOWER_SPEEDS, plot_trips, trip_study
from hoistcable.symbolic.parameters import Case

__all__ = ["sway_account", "sway_figures", "sway_fragment", "sway_html"]


def sway_account(
    case: Case,
    *,
    building_period_s: float | None = None,
    target: str = "prototype",
    band: float = DEFAULT_BAND,
    clearance_m: float = DEFAULT_CLEARANCE_M,
    modes: int = DEFAULT_MODES,
    basis: str = "layered",
    trip: bool = True,
    optimal: bool = False,
    slower: tuple[float, ...] = SLOWER_SPEEDS,
    intervals: int = 600,
) -> dict[str, Any]:
    """The resonance map, the steady state at every floor, the safe floors, the wind
    recommendation and the laboratory counterpart (``study``, as ``hoistcable sway
    --json``) and, with ``trip``, the trips through the resonance band (``trips``, as
    ``--trip``; ``optimal`` adds the optimal profile, an IPOPT solve), all in the case's
    building; ``building_period_s`` overrides its period."""
    if building_period_s is not None:
        building = case.building.with_options(period_s=building_period_s)
        case = dataclasses.replace(case, building=building)
    study = sway_study(
        case,
        target=target,
        band=band,
        clearance_m=clearance_m,
        modes=modes,
        basis=basis,
    )
    trips = None
    if trip:
        trips = trip_study(case, study, optimal=optimal, slower=slower, intervals=intervals)
    return {
        "building_given": case.given("building"),
        "study": study.summary(),
        "trips": None if trips is None else trips.summary(),
    }


def _floors(floors: list[int]) -> str:
    return html.escape(", ".join(map(str, floors))) if floors else "none"


def sway_figures(data: dict[str, Any]) -> dict[str, Any]:
    """The section's figures from :func:`sway_account`'s ``data``, by file name: the
    resonance map (``sway_map.png``) and, with trips, the trips (``sway_trips.png``)."""
    figures = {"sway_map.png": plot_sway(data["study"])}
    if data.get("trips"):
        figures["sway_trips.png"] = plot_trips(data["trips"])
    return figures


def sway_html(data: dict[str, Any], figure_dir: str | Path, *, force: bool = False) -> str:
    """The section's HTML from :func:`sway_account`'s ``data``, its figures
    (:func:`sway_figures`) written to ``figure_dir`` and linked as ``<figure_dir's
    name>/...``, for a page in figure_dir's parent."""
    from hoistcable.analysis.plots import save_figure

    folder = Path(figure_dir)
    for name, figure in sway_figures(data).items():
        save_figure(figure, folder / name, force=force)
    return sway_fragment(data, folder.name)


def sway_fragment(data: dict[str, Any], figures: str = "figures") -> str:
    """The section's HTML from :func:`sway_account`'s ``data``, with the figures of
    :func:`sway_figures` linked in the folder ``figures`` beside the page."""
    folder = html.escape(figures)
    s = data["study"]
    lo, hi = s["band_Hz"]
    source = (
        "The case's [building]"
        if data.get("building_given", True)
        else "No [building] in the case: the building assumed for its prototype (the machine "
        "room l0 above the lowest floor, storeys of about 3 m; symbolic/data/building.toml)"
    )
    parts = [
        f"<p>{html.escape(source)}: {s['building_frequency_Hz']:.4g} Hz (period {s['building_period_s']:.4g}"
        f" s, band {lo:.4g}-{hi:.4g} Hz), {html.escape(s['mode_shape'])} first mode, "
        f"{s['top_amplitude_m']:.4g} m at the machine room, rope damping ζ = "
        f"{s['damping_ratio']:g}, {html.escape(s['target'])}, n = {s['modes']} "
        f"{html.escape(s['basis'])}.</p>",
        f'<img src="{folder}/sway_map.png" alt="resonance map and steady state against floor">',
    ]
    rows = [
        [
            r["floor"],
            r["rope_length_m"],
            *r["natural_frequencies_Hz"][:3],
            r["steady_amplitude_m"],
            r["relative_amplitude_m"],
            r["amplification"],
        ]
        for r in s["floors"]
    ]
    parts.append(
        table(
            ["floor", "l [m]", "f1 [Hz]", "f2 [Hz]", "f3 [Hz]", "|y| [m]", "rel. [m]", "ampl."],
            rows,
            "sway",
        )
    )
    wind = s["wind"]
    zones = ", ".join(f"{a}-{b}" if a != b else f"{a}" for a, b in wind["zones_to_avoid"])
    parts.append(
        f"<p>Resonant floors (a rope mode within the band): {_floors(s['resonant_floors'])}. "
        f"Safe parking floors (sway relative to the shaft below {s['clearance_m']:.3g} m): "
        f"{_floors(s['safe_floors'])}; floors to avoid: {_floors(s['floors_to_avoid'])}. "
        f"Under wind (the building anywhere in its band): park at "
        f"{_floors(wind['park_floors'][:5])} (best first); zones to avoid: "
        f"{html.escape(zones) or 'none'}.</p>"
    )
    lab = s["lab_counterpart"]
    parts.append(
        f"<p>Laboratory counterpart: shake the model at {lab['frequency_Hz']:.4g} Hz with "
        f"{lab['top_amplitude_m']:.4g} m at the band guide (clearance {lab['clearance_m']:.4g}"
        " m).</p>"
    )
    t = data.get("trips")
    if t:
        parts.append(f'<img src="{folder}/sway_trips.png" alt="trips through resonance">')
        parts.append(
            table(
                ["profile", "T [s]", "v [m/s]", "peak rel. [m]", "at floor", "E arrival [J]"],
                [
                    [
                        r["name"],
                        r["duration_s"],
                        r["peak_velocity_m_s"],
                        r["peak_relative_displacement_m"],
                        r["peak_floor"],
                        r["arrival_energy_J"],
                    ]
                    for r in t["trips"]
                ],
                "sway",
            )
        )
        parts.append(
            f"<p>Worst over the sway's phase, departing with the rope in its parked steady "
            f"state. Least peak displacement: {html.escape(t['least_peak'])}; least energy "
            f"at arrival: {html.escape(t['least_arrival_energy'])}.</p>"
        )
    return "\n".join(parts)

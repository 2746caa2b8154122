"""Figures of the paper, drawn with matplotlib (only ``analysis`` imports it)."""

from __future__ import annotations

import io
import math
from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.font_manager import FontProperties
from matplotlib.textpath import text_to_path
from matplotlib.ticker import FuncFormatter, Locator, LogLocator, MaxNLocator, NullFormatter

from hoistcable.planning.limits import check_instance
from hoistcable.planning.profile import PiecewiseProfile
from hoistcable.symbolic.files import check_writable, write_bytes_atomic

__all__ = [
    "LegibleLogLocator",
    "log_axis",
    "plot_comparison",
    "plot_profiles",
    "plot_simulation",
    "plot_tensions",
    "save_figure",
]


def save_figure(fig: plt.Figure, path: str | Path, *, force: bool = False) -> Path:
    """Save a figure as PNG, whole or not at all; an existing file needs ``force``."""
    check_instance("fig", fig, plt.Figure)
    check_writable(path, force=force)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=120, bbox_inches="tight")
    plt.close(fig)
    return write_bytes_atomic(path, buffer.getvalue(), force=force)


def _plain(value: float, _position: object = None) -> str:
    """A tick label as a plain number: 0.2, 50, 1e-5."""
    mantissa, e, exponent = f"{value:.6g}".partition("e")
    return f"{mantissa}e{int(exponent)}" if e else mantissa


class LegibleLogLocator(Locator):
    """Major ticks of a logarithmic axis whose plain-number labels (0.2, 1, 50) leave a
    gap of one character height between neighbours at the axis's drawn length: the densest of
    {1..9}, {1, 2, 5}, {1, 3}, {1} x 10^k, then every 2nd, 5th, 10th, ... decade that
    fits. A view narrower than two such ticks gets evenly spaced ones instead."""

    DECADE_SUBS = ((1, 2, 3, 4, 5, 6, 7, 8, 9), (1, 2, 5), (1, 3), (1,))
    DEFAULT_LENGTH_PT = 300.0  # without an axis: about a panel's width

    def __call__(self) -> np.ndarray:
        vmin, vmax = self.axis.get_view_interval()
        return self.tick_values(vmin, vmax)

    def _layout(self) -> tuple[float, str, FontProperties]:
        """The axis's drawn length [pt], 'x' or 'y', and the font of its tick labels."""
        name = getattr(self.axis, "axis_name", "x")
        font = FontProperties(size=matplotlib.rcParams[f"{name}tick.labelsize"])
        if self.axis is None or self.axis.axes is None:
            return self.DEFAULT_LENGTH_PT, name, font
        box = self.axis.axes.bbox
        pixels = box.width if name == "x" else box.height
        return pixels * 72.0 / self.axis.figure.dpi, name, font

    def _fits(self, ticks: np.ndarray, lo: float, hi: float) -> bool:
        length, name, font = self._layout()
        position = (np.log10(ticks) - math.log10(lo)) / (math.log10(hi) - math.log10(lo))
        sizes = []
        for value in ticks:
            width, height, _ = text_to_path.get_text_width_height_descent(
                _plain(value), font, ismath=False
            )
            sizes.append(width if name == "x" else height)
        sizes = np.array(sizes)
        gap = font.get_size_in_points()
        needed = 0.5 * (sizes[1:] + sizes[:-1]) + gap
        return bool(np.all(np.diff(position) * length >= needed))

    def tick_values(self, vmin: float, vmax: float) -> np.ndarray:
        lo, hi = sorted((float(vmin), float(vmax)))
        if not (lo > 0 and math.isfinite(hi) and hi > lo):
            return LogLocator().tick_values(vmin, vmax)
        first, last = math.floor(math.log10(lo)), math.ceil(math.log10(hi))
        decades = np.arange(first, last + 1)

        def inside(values: np.ndarray) -> np.ndarray:
            return values[(values >= lo * (1 - 1e-9)) & (values <= hi * (1 + 1e-9))]

        candidates = [
            inside(np.array([s * 10.0**k for k in decades for s in subs]))
            for subs in self.DECADE_SUBS
        ]
        stride = 2
        while stride < decades.size:
            candidates.append(inside(10.0 ** decades[decades % stride == 0]))
            stride = stride * 5 // 2 if str(stride)[0] == "2" else stride * 2
        for ticks in candidates:
            if ticks.size >= 2 and self._fits(ticks, lo, hi):
                return ticks
        for bins in (6, 4, 3, 2, 1):  # too narrow for two of them: evenly spaced ticks
            steps = [1, 2, 2.5, 5, 10]
            ticks = inside(MaxNLocator(nbins=bins, steps=steps).tick_values(lo, hi))
            if ticks.size >= 2 and self._fits(ticks, lo, hi):
                return ticks
        return next((t for t in reversed(candidates) if t.size), np.array([lo]))


def log_axis(ax: plt.Axes, which: str = "x") -> None:
    """Make the ``which`` ('x' or 'y') axis of ``ax`` logarithmic with plain-number labels
    that do not overlap (:class:`LegibleLogLocator`) and unlabelled minor ticks."""
    if which not in ("x", "y"):
        raise ValueError(f"which must be 'x' or 'y', got {which!r}")
    (ax.set_xscale if which == "x" else ax.set_yscale)("log")
    axis = ax.xaxis if which == "x" else ax.yaxis
    axis.set_major_locator(LegibleLogLocator())
    axis.set_major_formatter(FuncFormatter(_plain))
    axis.set_minor_locator(LogLocator(subs="auto"))
    axis.set_minor_formatter(NullFormatter())


def plot_profiles(profiles: Mapping[str, PiecewiseProfile], title: str = "") -> plt.Figure:
    """Position, velocity, acceleration and jerk over time (Figs. 4 and 5), overlaid."""
    fig, axes = plt.subplots(4, 1, figsize=(7.0, 8.5), sharex=True)
    end = max(p.end_time_s for p in profiles.values())
    t = np.linspace(0.0, end, 4001)
    labels = ("position p [m]", "velocity v [m/s]", "acceleration a [m/s²]", "jerk j [m/s³]")
    for name, profile in profiles.items():
        s = profile.sample(t)
        for ax, y in zip(
            axes, (s.position_m, s.velocity_m_s, s.acceleration_m_s2, s.jerk_m_s3), strict=True
        ):
            ax.plot(t, y, label=name, lw=1.4)
    for ax, label in zip(axes, labels, strict=True):
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("time t [s]")
    axes[0].legend(loc="lower right", fontsize="small")
    if title:
        axes[0].set_title(title)
    fig.align_ylabels(axes)
    return fig


def plot_tensions(studies: Mapping[str, object]) -> plt.Figure:
    """Tension at the top of the car over the movement (Fig. 3): one panel per study, the
    constant-velocity tension dashed."""
    fig, axes = plt.subplots(len(studies), 1, figsize=(7.0, 3.2 * len(studies)), squeeze=False)
    for ax, (label, study) in zip(axes[:, 0], studies.items(), strict=True):
        ax.plot(study.time_s, study.top_of_car_N, lw=1.5, label="T0a, under the profile")
        ax.plot(
            study.time_s,
            study.top_of_car_constant_velocity_N,
            "--",
            lw=1.0,
            label="T0v, constant velocity",
        )
        ax.set_title(label)
        ax.set_xlabel("time t [s]")
        ax.set_ylabel("tension at the top of the car [N]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small")
    fig.tight_layout()
    return fig


def plot_comparison(comparison) -> plt.Figure:
    """Fig. 6: the prototype's particle displacement, velocity and energy (solid) and the
    model's prediction at prototype scale (dashed)."""
    from hoistcable.analysis.studies.comparison import Comparison

    check_instance("comparison", comparison, Comparison)
    p, m = comparison.prototype, comparison.predicted
    fig, axes = plt.subplots(3, 1, figsize=(7.0, 8.0), sharex=True)
    pairs = (
        (p.particle_displacement_m, m["particle_displacement_m"], "displacement y [m]"),
        (
            p.particle_material_velocity_m_s,
            m["particle_material_velocity_m_s"],
            "velocity Dy/Dt [m/s]",
        ),
        (p.energy_J, m["energy_J"], "energy E [J]"),
    )
    for ax, (actual, predicted, label) in zip(axes, pairs, strict=True):
        ax.plot(p.time_s, actual, "-", lw=1.0, label="prototype")
        ax.plot(m["time_s"], predicted, "--", lw=1.0, label="predicted by the model")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize="small", loc="upper right")
    axes[0].set_title(
        f"Fig. 6: particle {p.particle_offset_m:g} m above the car, n = {p.modes}, "
        f"ε = {comparison.energy_error_percent:.2f} %"
    )
    axes[-1].set_xlabel("prototype time t [s]")
    return fig


def plot_simulation(result, title: str = "") -> plt.Figure:
    """Particle displacement, material velocity and energy over time."""
    fig, axes = plt.subplots(3, 1, figsize=(7.0, 7.0), sharex=True)
    for ax, y, label in zip(
        axes,
        (result.particle_displacement_m, result.particle_material_velocity_m_s, result.energy_J),
        ("displacement y [m]", "velocity Dy/Dt [m/s]", "energy E [J]"),
        strict=True,
    ):
        ax.plot(result.time_s, y, lw=1.0)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("time t [s]")
    if title:
        axes[0].set_title(title)
    return fig

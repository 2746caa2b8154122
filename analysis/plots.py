"""Figures of the paper, drawn with matplotlib (only ``analysis`` imports it)."""

from __future__ import annotations

import io
from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from hoistcable.planning.limits import check_instance
from hoistcable.planning.profile import PiecewiseProfile
from hoistcable.symbolic.files import check_writable, write_bytes_atomic

__all__ = ["plot_comparison", "plot_profiles", "plot_simulation", "plot_tensions", "save_figure"]


def save_figure(fig: plt.Figure, path: str | Path, *, force: bool = False) -> Path:
    """Save a figure as PNG, whole or not at all; an existing file needs ``force``."""
    check_instance("fig", fig, plt.Figure)
    check_writable(path, force=force)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=120, bbox_inches="tight")
    plt.close(fig)
    return write_bytes_atomic(path, buffer.getvalue(), force=force)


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
    from hoistcable.analysis.comparison import Comparison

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

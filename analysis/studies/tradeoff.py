"""Flight time against residual vibration: ``hoistcable tradeoff``, a view of the study's
front (:meth:`analysis.studies.study.Study.front`, the report's front section): the quintic over β,
ruckig over its jerk limit, and at each flight time the comfortable and the structured
optimum (with ``full``, the free one), every point's residual energy E(T) by the one
yardstick (:func:`planning.yardstick.residual_energy`) on the settings' basis and n, so that
the fronts compare and the numbers are the report's for the same settings."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from hoistcable.analysis.studies.study import Study, StudySettings
from hoistcable.planning.limits import check_instance
from hoistcable.symbolic.parameters import Case

__all__ = ["plot_tradeoff", "tradeoff"]


def tradeoff(
    case: Case,
    settings: StudySettings | None = None,
    *,
    progress: Callable[[str], None] = lambda s: None,
) -> dict[str, Any]:
    """The prototype's front under ``settings`` (default :class:`StudySettings`', the
    report's): its points (kind, parameter, flight time, residual energy, the cruise's
    peak-to-peak acceleration, a note) and the basis and n of the E(T) and of the optima.
    A flight time IPOPT cannot solve for is reported with its status (energy None), not
    dropped. The optima run in parallel on ``settings.workers`` processes."""
    check_instance("case", case, Case)
    if settings is not None:
        check_instance("settings", settings, StudySettings)
    return Study(case, settings, progress=progress).front(alone=True)


def plot_tradeoff(points: list[dict[str, Any]]):
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.5, 4.0))
    labels = {
        "quintic": "quintic over β",
        "ruckig": "ruckig over the jerk limit",
        "optimal": "optimal (IPOPT), final energy",
        "comfortable optimum": "comfortable optimum, final energy",
        "structured optimum": "structured optimum (seven regions)",
    }
    markers = {
        "quintic": "o-",
        "ruckig": "s-",
        "optimal": "^-",
        "comfortable optimum": "v-",
        "structured optimum": "D-",
    }
    for kind, marker in markers.items():
        pts = sorted(
            (p for p in points if p["kind"] == kind and p["residual_energy_J"] is not None),
            key=lambda p: p["flight_time_s"],
        )
        if pts:
            ax.plot(
                [p["flight_time_s"] for p in pts],
                [p["residual_energy_J"] for p in pts],
                marker,
                label=labels[kind],
            )
    ax.set_xlabel("flight time T [s]")
    ax.set_ylabel("residual energy E(T) [J]")
    ax.set_title("Flight time against residual vibration")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return fig

"""Log axes keep their tick labels apart: the labels' boxes, as matplotlib's renderer lays
them out, never overlap (the resonance map of ``sway --plot`` and of the report)."""

import itertools

import matplotlib.pyplot as plt
import numpy as np
import pytest

from hoistcable.analysis.plots import log_axis
from hoistcable.analysis.sway.section import sway_figures
from hoistcable.analysis.sway.study import plot_sway


def _sway_data(f_low_Hz, f_high_Hz, amplitude_low_m, amplitude_high_m, floors=40):
    """A study summary as plot_sway reads it: three rope modes whose frequencies run from
    f_low (mode 1, lowest floor) to f_high (mode 3, top floor), amplitudes likewise."""
    rise = np.geomspace(1.0, f_high_Hz / (3 * f_low_Hz), floors)
    amplitude = np.geomspace(amplitude_high_m, amplitude_low_m, floors)
    rows = [
        {
            "floor": i + 1,
            "natural_frequencies_Hz": [f_low_Hz * k * rise[i] for k in (1, 2, 3)],
            "steady_amplitude_m": amplitude[i],
            "relative_amplitude_m": 0.5 * amplitude[i],
        }
        for i in range(floors)
    ]
    band = (1.05 * f_low_Hz, 1.25 * f_low_Hz)
    return {
        "floors": rows,
        "band_Hz": list(band),
        "building_frequency_Hz": 1.15 * f_low_Hz,
        "target": "prototype",
        "clearance_m": 0.8 * amplitude_high_m,
        "damping_ratio": 0.01,
    }


def _labels(fig):
    """The boxes of every drawn, non-empty tick label of every log axis, by axis, at the
    120 dpi of save_figure."""
    fig.set_dpi(120)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    out = {}
    for k, ax in enumerate(fig.axes):
        for name, axis in (("x", ax.xaxis), ("y", ax.yaxis)):
            if axis.get_scale() != "log":
                continue
            lo, hi = sorted(axis.get_view_interval())
            boxes = []
            for tick in [*axis.get_major_ticks(), *axis.get_minor_ticks()]:
                label = tick.label1
                at = tick.get_loc()
                if label.get_visible() and label.get_text() and lo <= at <= hi:
                    boxes.append((label.get_text(), label.get_window_extent(renderer)))
            out[f"axes {k} {name}"] = boxes
    return out


def _assert_legible(fig):
    labels = _labels(fig)
    assert labels, "no log axis"
    for name, boxes in labels.items():
        assert len(boxes) >= 2, f"{name}: {[t for t, _ in boxes]}"  # something to read
        for (text_a, a), (text_b, b) in itertools.combinations(boxes, 2):
            assert not a.overlaps(b), f"{name}: {text_a!r} overlaps {text_b!r}"
    plt.close(fig)


@pytest.mark.parametrize(
    ("f_low", "f_high", "a_low", "a_high"),
    [
        (0.5, 5.0, 0.02, 0.2),  # one decade of frequency and of amplitude
        (0.05, 50.0, 1e-4, 0.1),  # three decades of each
        (0.2, 7.0, 6e-4, 0.15),  # the paper's prototype: 1.5 and 2.4 decades
    ],
)
def test_resonance_map_labels_do_not_overlap(f_low, f_high, a_low, a_high):
    data = _sway_data(f_low, f_high, a_low, a_high)
    _assert_legible(plot_sway(data))
    # the report's sway figure is drawn from its saved account the same way
    _assert_legible(sway_figures({"study": data, "trips": None})["sway_map.png"])


@pytest.mark.parametrize(
    ("lo", "hi", "which", "width_in"),
    [
        (0.21, 0.26, "x", 5.0),  # narrower than a factor 2: no decade ticks of 1, 2, 5
        (0.15, 0.95, "x", 5.0),
        (1e-3, 1e9, "x", 5.0),  # twelve decades
        (1e-5, 3e-1, "x", 2.0),  # a narrow panel
        (1e-2, 1e4, "y", 4.0),
    ],
)
def test_log_axis_labels_do_not_overlap(lo, hi, which, width_in):
    fig, ax = plt.subplots(figsize=(width_in, width_in * 0.75))
    values = np.geomspace(lo, hi, 50)
    ax.plot(values, values)
    log_axis(ax, which)
    (ax.set_xlim if which == "x" else ax.set_ylim)(lo, hi)
    _assert_legible(fig)

"""The report's building-sway section (account and HTML) and the wind recommendation."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from hoistcable.analysis.sway.section import sway_account, sway_html
from hoistcable.analysis.sway.study import WIND_SAMPLES, sway_study
from hoistcable.symbolic import paper_case
from hoistcable.symbolic.building import Harmonics
from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.sway import RopeSway, floor_response

CASE = paper_case()
TUNED = CASE.building.with_options(period_s=2.5)  # f1 of the rope meets 0.4 Hz at floor 20
IN_TUNED = dataclasses.replace(CASE, building=TUNED)


def test_wind_recommendation_holds_over_the_band():
    study = sway_study(IN_TUNED, modes=14)
    wind = study.wind
    worst = {int(k): v for k, v in wind["worst_relative_amplitude_m"].items()}
    # the band's samples include the building's own frequency (odd count): the worst over
    # the band is at least the study's steady state at every floor
    assert WIND_SAMPLES % 2 == 1
    for r in study.floors:
        assert worst[r.floor] >= r.relative_amplitude_m * (1 - 1e-12)
    # independently, floor by floor at the band's edges with floor_response
    rope = RopeSway(CableModel(CASE.prototype, 14, "layered"))
    for floor in (5, 20, 40):
        edges = [
            floor_response(rope, TUNED, floor, Harmonics([f], [TUNED.top_amplitude_m]))
            for f in (wind["frequencies_Hz"][0], wind["frequencies_Hz"][-1])
        ]
        assert worst[floor] >= max(e.relative_amplitude_m for e in edges) * (1 - 1e-12)
    # parking floors are safe over the whole band, ranked, and exclude every resonant floor
    park = wind["park_floors"]
    assert all(worst[f] < study.clearance_m for f in park)
    assert [worst[f] for f in park] == sorted(worst[f] for f in park)
    assert not set(park) & set(study.map.resonant_floors)
    avoided = {f for a, b in wind["zones_to_avoid"] for f in range(a, b + 1)}
    assert avoided | set(park) == set(range(1, 52)) and 20 in avoided


def test_account_is_json_and_the_html_shows_it(tmp_path):
    data = sway_account(IN_TUNED, modes=12, slower=(0.5,), intervals=200, optimal=False)
    text = json.dumps(data, allow_nan=False)  # strict JSON, no NaN
    again = json.loads(text)
    assert len(again["study"]["floors"]) == 51
    assert [t["name"] for t in again["trips"]["trips"]] == [
        "quintic",
        "ruckig",
        "ruckig at 0.5 v_max",
    ]
    folder = tmp_path / "figures"
    folder.mkdir()
    page = sway_html(again, folder)
    assert (folder / "sway_map.png").stat().st_size > 0
    assert (folder / "sway_trips.png").stat().st_size > 0
    assert 'src="figures/sway_map.png"' in page and 'src="figures/sway_trips.png"' in page
    assert page.count("<tr>") == 1 + 51 + 1 + 3  # two tables: header + rows each
    best = again["study"]["wind"]["park_floors"][0]
    assert f"park at {best}," in page
    with pytest.raises(Exception, match="exists"):
        sway_html(again, folder)  # the figures are not overwritten without force
    assert np.isfinite(again["trips"]["trips"][0]["arrival_energy_J"])

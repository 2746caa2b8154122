"""A user's own case, not the paper's: a 300 m rise in a 336 m tower with its own
``[building]`` (its resonance band over the lowest floors), ``[model]`` and ``[lab]``
(examples/tower_330m.toml). Every section of its report agrees with the command that
computes the same thing for the same inputs, the sway verdict is the ``sway`` command's,
and the resonant floors agree with an independent finite-difference computation."""

import io
import json
import re
from contextlib import redirect_stdout
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

from hoistcable.analysis.cli.commands import main
from hoistcable.analysis.report.build import build_report
from hoistcable.analysis.sway.study import DEFAULT_BAND
from hoistcable.symbolic.config import load_case
from hoistcable.symbolic.errors import ParameterError

from .test_report import SMALL, Page

CASE_FILE = Path(__file__).parents[1] / "examples" / "tower_330m.toml"


@pytest.fixture(scope="module")
def tower():
    return load_case(CASE_FILE)


def _cli_json(*args: str) -> dict:
    out = io.StringIO()
    with redirect_stdout(out):
        assert main([*args, "--config", str(CASE_FILE), "--json"]) == 0
    return json.loads(out.getvalue())


@pytest.fixture(scope="module")
def report(tower, tmp_path_factory):
    folder = tmp_path_factory.mktemp("own") / "report"
    build_report(tower, folder, settings=SMALL)
    page = Page()
    text = (folder / "index.html").read_text()
    page.feed(text)
    return text, page, json.loads((folder / "summary.json").read_text()), folder


def fd_frequencies_Hz(elevator, length_m: float, count: int = 3, cells: int = 6000):
    """The lowest frequencies of the clamped tensioned beam -(T y')' + EI y'''' = ω² ρ y
    with T = T0 + e ρ g (l - x) (Eq. 53 at rest), by central differences on a uniform grid
    (the clamped ends by ghost points y_-1 = y_1): independent of the Galerkin bases. Its
    error is O(h²) away from the boundary layers and below 1e-4 here (measured against
    twice the cells)."""
    e = elevator
    h = length_m / cells
    mid = (np.arange(cells) + 0.5) * h
    T = e.nominal_tension_N + e.gravity_sign * e.linear_density_kg_m * e.gravity_m_s2 * (
        length_m - mid
    )
    b = e.bending_stiffness_N_m2 / h**4
    diagonal = (T[:-1] + T[1:]) / h**2 + 6 * b
    diagonal[[0, -1]] += b
    bands = np.zeros((3, cells - 1))
    bands[0] = diagonal
    bands[1, :-1] = -T[1:-1] / h**2 - 4 * b
    bands[2, :-2] = b
    lam = scipy.linalg.eig_banded(
        bands, lower=True, eigvals_only=True, select="i", select_range=(0, count - 1)
    )
    return np.sqrt(lam / e.linear_density_kg_m) / (2 * np.pi)


def test_the_case_holds_its_building_lab_and_scaling(tower):
    assert not tower.is_paper
    b = tower.building
    assert (b.height_m, b.floor_height_m, b.highest_served_floor) == (336.0, 4.0, 76)
    assert tower.lab.friction_coefficient == 0.2
    assert tower.builtin_tables == frozenset()
    # l0m/l0p = 2.2/330 carries the 300 m trip to exactly the model's 2 m: Eq. (51) fits
    assert tower.model_scaling == "eq51"


def test_resonant_floors_against_finite_differences(tower):
    sway = _cli_json("sway", "--basis", "layered", "--modes", "22")
    lo, hi = sway["band_Hz"]
    f_building = 1 / tower.building.period_s
    assert (lo, hi) == pytest.approx(
        (f_building * (1 - DEFAULT_BAND), f_building * (1 + DEFAULT_BAND))
    )
    independent, ambiguous = [], []
    for row in sway["floors"]:
        fd = fd_frequencies_Hz(tower.prototype.elevator, row["rope_length_m"])
        # the Galerkin frequencies and the differences agree to 2e-4 (the differences' own
        # error is below 1e-4, the layered basis's below 1e-6)
        np.testing.assert_allclose(row["natural_frequencies_Hz"][:3], fd, rtol=2e-4)
        if np.any((lo <= fd) & (fd <= hi)):
            independent.append(row["floor"])
        if np.any(np.abs(fd / lo - 1) < 2e-4) or np.any(np.abs(fd / hi - 1) < 2e-4):
            ambiguous.append(row["floor"])
    got = set(sway["resonant_floors"]) - set(ambiguous)
    assert got == set(independent) - set(ambiguous)
    # the band covers some of the served floors, not all: the lowest, longest ropes
    assert 1 in independent and 76 not in independent


def test_a_trip_outside_the_served_floors_is_refused(tmp_path):
    text = CASE_FILE.read_text().replace("highest_served_floor = 76", "highest_served_floor = 70")
    path = tmp_path / "short.toml"
    path.write_text(text)
    with pytest.raises(
        ParameterError, match=r"prototype\.elevator\.final_length_m = 30.0: .*floor 70"
    ):
        load_case(path)


def test_without_a_building_the_assumed_one_fits_the_trip(tmp_path):
    text = CASE_FILE.read_text()
    path = tmp_path / "no_building.toml"
    path.write_text(text[: text.index("[building]")] + text[text.index("[lab]") :])
    case = load_case(path)
    b = case.building
    assert "building" in case.builtin_tables
    # 300 m in whole storeys of about 3 m: 100 storeys of 3 m; the sheave 330 m above floor 1
    assert (b.floor_height_m, b.highest_served_floor, b.machine_room_height_m) == (3.0, 101, 330.0)
    assert b.rope_length_m(101) == pytest.approx(30.0)


def test_every_section_agrees_with_its_command(tower, report):
    _, _, summary, folder = report
    # sway: the report's section is the command's study on the same basis and n
    sway = _cli_json("sway", "--basis", SMALL.basis, "--trip", "--no-optimal")
    study = summary["sway"]["study"]
    for key in ("resonant_floors", "safe_floors", "floors_to_avoid", "band_Hz"):
        assert study[key] == sway[key], key
    assert study["wind"]["park_floors"] == sway["wind"]["park_floors"]
    for mine, theirs in zip(study["floors"], sway["floors"], strict=True):
        assert mine["steady_amplitude_m"] == pytest.approx(theirs["steady_amplitude_m"], rel=1e-9)
    trips = summary["sway"]["trips"]["trips"]
    for mine, theirs in zip(trips, sway["trips"]["trips"], strict=True):
        assert mine["arrival_energy_J"] == pytest.approx(theirs["arrival_energy_J"], rel=1e-9)
        # every trip runs between the served floors
        assert 1 - 1e-9 <= min(mine["floor"]) and max(mine["floor"]) <= 76 + 1e-9
    # design: the case's model and the practical design, checks and values
    design = _cli_json("design")
    for key in ("case_model", "practical_design", "fully_scaled_design"):
        assert summary["design"][key]["checks"] == design[key]["checks"], key
    assert design["labels"]["case_model"] == "your [model]"
    # the model's one profile: the drive tables' profile is the command's, and the design's
    # motor speed is that profile's
    profile = _cli_json("profile", "--target", "model")
    written = json.loads((folder / "servo" / "model_1_profile.json").read_text())
    for key in ("position_coefficients", "breakpoints_s"):  # the same floats: one path
        np.testing.assert_allclose(written[key], profile[key], rtol=1e-12, atol=0)
    speed = next(c for c in design["case_model"]["checks"] if c["name"] == "motor_speed")
    peak = profile["metrics"]["peak_velocity_m_s"]
    assert speed["value"] == pytest.approx(tower.model.drive.motor_speed_rpm(peak), rel=1e-9)
    prototype = _cli_json("profile")
    quintic = summary["profiles"]["quintic"]
    np.testing.assert_allclose(
        quintic["position_coefficients"], prototype["position_coefficients"], rtol=1e-12
    )
    # the tensions, and the one μ the motor pulley needs (driving or braking, Eq. 35), which
    # the design check and the tension study share: on this model the braking needs more
    tension = _cli_json("tension", "--target", "model")
    assert summary["tensions"]["(b) model"] == tension["figures"]  # one computation
    no_slip = next(c for c in design["case_model"]["checks"] if c["name"] == "no_slip")
    assert tension["figures"]["required_friction_coefficient"] == no_slip["value"]
    assert tension["figures"]["peak_ratio_T8_N"] > tension["figures"]["peak_ratio_T7_N"]
    # Fig. 6 of the quintic and the frequencies
    compare = _cli_json("compare", "--basis", "clamped", "--modes", "6", "--intervals", "100")
    responses = summary["responses"]["quintic"]
    for key in ("energy_error_percent", "prototype_energy_end_J", "predicted_energy_end_J"):
        assert responses[key] == pytest.approx(compare[key], rel=1e-9), key
    frequencies = _cli_json("frequencies", "--target", "model")
    assert summary["frequencies"]["model"]["fixed_beam_Hz"] == frequencies["fixed_beam_Hz"]


def test_the_page_opens_with_the_cases_verdicts(report):
    text, page, summary, _ = report
    assert page.ids[:2] == ["verdicts", "design"]
    v = summary["verdicts"]
    sway = summary["sway"]["study"]
    assert v["sway"]["resonant_floors"] == sway["resonant_floors"]
    assert v["sway"]["floors_to_avoid"] == sway["floors_to_avoid"]
    assert v["sway"]["building_given"] is True
    assert v["lab"]["model_feasible"] == summary["design"]["case_model"]["feasible"]
    # the recommended profile is the front's least E(T) within the quintic's flight time
    front = summary["front"]["points"]
    T = v["profile"]["quintic_flight_time_s"]
    least = min(
        (
            p["residual_energy_J"]
            for p in front
            if p["residual_energy_J"] is not None and p["flight_time_s"] <= T * (1 + 1e-6)
        ),
        default=np.inf,
    )
    E = v["profile"]["quintic_residual_energy_J"]
    assert v["profile"]["residual_energy_J"] == min(least, E)
    assert v["profile"]["gain_percent"] == pytest.approx(100 * (1 - min(least, E) / E))
    # the paper's labels and printed values stay out of another case's page
    assert "Table 5" not in text and "9.2 %" not in text
    assert summary["reproduction"] is None
    section = text[text.index('<section id="reproduction">') :]
    assert "hoistcable reproduce" in section[: section.index("</section>")]
    assert not re.search(r"floor -\d", text)


def test_compare_names_the_papers_value_only_for_the_paper(capsys):
    args = ["compare", "--basis", "clamped", "--modes", "4", "--intervals", "50"]
    assert main([*args, "--config", str(CASE_FILE)]) == 0
    assert "9.2 %" not in capsys.readouterr().out
    assert main(args) == 0
    assert "the paper prints 9.2 %" in capsys.readouterr().out


def test_an_assumed_model_is_not_called_yours(tmp_path):
    text = CASE_FILE.read_text()
    path = tmp_path / "no_model.toml"
    model = text[text.index("# A model band") : text.index("[building]")]
    path.write_text(text.replace(model, ""))
    case = load_case(path)
    assert "model" in case.builtin_tables and case.model == load_case(None).model
    out = io.StringIO()
    with redirect_stdout(out):
        assert main(["design", "--config", str(path), "--json"]) == 0
    assert (
        json.loads(out.getvalue())["labels"]["case_model"] == "the paper's model (no [model] given)"
    )

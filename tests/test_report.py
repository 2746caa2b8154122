"""The report of ``hoistcable run`` on a reduced case: every section, valid images, and
summary.json agreeing with the page."""

import json
import os
import re
import shutil
import subprocess
from html.parser import HTMLParser
from pathlib import Path

import pytest

from hoistcable.analysis.report.build import ReportSettings, build_report
from hoistcable.symbolic.errors import ParameterError

# every study at a few modes; the studies past the paper on the clamped basis too, whose
# small NLPs solve in a second (the layered basis needs n >= 6 and stiff integration)
SMALL = ReportSettings(
    modes=6,
    intervals=100,
    convergence_modes=(4, 8),
    basis="clamped",
    basis_modes=6,
    basis_convergence_modes=(4, 6),
    front_betas=(0.1, 0.3),
    front_jerks_m_s3=(0.8, 1.5),
    export_modes=4,
    optimal_modes=4,
    optimal_intervals=40,
    front_durations_s=(38.0, 41.0),
    robust_modes=3,
    design_simulations=2,
    design_modes=4,
    workers=1,  # every solve in this process, where the instrument below sees it
)
SECTIONS = [
    "verdicts",
    "design",
    "tensions",
    "profiles",
    "metrics",
    "responses",
    "drive-tables",
    "front",
    "robustness",
    "frequencies",
    "reproduction",
    "convergence",
    "basis-convergence",
    "sway",
    "shaping",
    "export",
]
PROFILES = 5  # quintic, ruckig at two jerks, the comfortable and the structured optimum


class Page(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.ids, self.images, self.tables = [], [], []
        self._cell, self._row, self._table = None, None, None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if "id" in a:
            self.ids.append(a["id"])
        if tag == "img":
            self.images.append(a["src"])
        if tag == "table":
            self._table = {"class": a.get("class", ""), "rows": []}
        if tag == "tr":
            self._row = []
        if tag in ("td", "th"):
            self._cell = ""

    def handle_data(self, data):
        if self._cell is not None:
            self._cell += data

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._row is not None:
            self._row.append(self._cell)
            self._cell = None
        if tag == "tr" and self._table is not None:
            self._table["rows"].append(self._row)
        if tag == "table":
            self.tables.append(self._table)


def _recording(calls: list[tuple], name: str, function):
    """``function`` that appends the key of each call (its name and arguments) to calls."""

    def key(value):
        if hasattr(value, "serialize"):  # a CasADi Function: by its whole definition
            return value.serialize()
        return repr(value)

    def wrapper(*args, **kwargs):
        calls.append((name, *map(key, args), *sorted((k, key(v)) for k, v in kwargs.items())))
        return function(*args, **kwargs)

    return wrapper


@pytest.fixture(scope="module")
def solves():
    """Every simulation and NLP that runs in this process while the report is built, by the
    arguments it was called with: patched wherever a module of hoistcable holds them."""
    import sys

    from hoistcable.planning import optimal, structured
    from hoistcable.symbolic import simulation

    targets = {
        "simulate": simulation.simulate,
        "optimize_profile": optimal.optimize_profile,
        "optimize_structured": structured.optimize_structured,
    }
    calls: list[tuple] = []
    with pytest.MonkeyPatch.context() as mp:
        for module in [m for n, m in sys.modules.items() if n.startswith("hoistcable.")]:
            for name, function in targets.items():
                if getattr(module, name, None) is function:
                    mp.setattr(module, name, _recording(calls, name, function))
        yield calls


@pytest.fixture(scope="module")
def report(case, tmp_path_factory, solves):
    folder = tmp_path_factory.mktemp("r") / "report"
    build_report(case, folder, settings=SMALL)
    page = Page()
    page.feed((folder / "index.html").read_text())

    def no_constants(name: str):
        raise AssertionError(f"summary.json holds {name}")

    return (
        folder,
        page,
        json.loads((folder / "summary.json").read_text(), parse_constant=no_constants),
    )


def test_every_section_is_present(report):
    _, page, _ = report
    assert [s for s in SECTIONS if s not in page.ids] == []


def test_images_exist_and_are_png(report):
    folder, page, _ = report
    # Fig. 3, 4, 5, the front, shaping, the sway map and trips, Fig. 6 of each profile
    assert len(page.images) == 7 + PROFILES
    for src in page.images:
        data = (folder / src).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n", src


def test_summary_agrees_with_the_page(report):
    _, page, summary = report
    metrics = next(t for t in page.tables if t["class"] == "metrics")
    for row, expected in zip(metrics["rows"][1:], summary["metrics"], strict=True):
        assert row[0] == expected["profile"]
        assert float(row[1]) == pytest.approx(expected["flight_time_s"], rel=1e-3)  # 4 digits shown
        assert float(row[7]) == pytest.approx(expected["residual_energy_J"], rel=1e-3)
    repro = next(t for t in page.tables if "reproduction" in t["class"])
    assert len(repro["rows"]) - 1 == len(summary["reproduction"])
    for row, expected in zip(repro["rows"][1:], summary["reproduction"], strict=True):
        assert row[1] == expected["quantity"]
        assert float(row[4]) == pytest.approx(expected["value"], rel=1e-3, abs=1e-12)


def test_outputs_beside_the_page(report):
    folder, _, summary = report
    assert len(list((folder / "servo").glob("*_1ms.csv"))) == PROFILES
    assert len(list((folder / "servo").glob("*_pvt_10ms.csv"))) == PROFILES
    assert list((folder / "export_prototype").glob("*.c")) and list(
        (folder / "export_model").glob("*.c")
    )
    assert "summary.json" not in summary["files"] and "index.html" in summary["files"]


def test_drive_tables_are_linked_and_within_the_bound(report):
    folder, _, summary = report
    links = re.findall(r'href="(servo/[^"]+)"', (folder / "index.html").read_text())
    rows = summary["drive_tables"]
    assert len(links) == len(rows) == PROFILES * 6  # six controller tables a profile
    assert all((folder / link).is_file() for link in links)
    assert max(r["interpolation_error_counts"] for r in rows) <= 1.0  # the default bound


def test_no_simulation_or_nlp_runs_twice_with_the_same_arguments(report, solves):
    # the study keeps every result by its key: a repeat of the same call would be work done
    # twice (the design search's, the sections' and the reproduction's included)
    assert len(solves) > 20  # the instrument saw the report's work
    repeated = {call[:1] + call[-3:] for call in solves if solves.count(call) > 1}
    assert not repeated, (
        f"{len(solves) - len(set(solves))} repeated calls, e.g. {sorted(repeated)[:3]}"
    )


def test_summary_lists_what_the_run_left_out(report):
    _, _, summary = report
    assert summary["left_out"] and all("--full" in line for line in summary["left_out"])


def test_existing_folder_needs_force(case, report):
    folder, _, _ = report
    with pytest.raises(ParameterError, match="--force"):
        build_report(case, folder, settings=SMALL)


def _chromium() -> str | None:
    return shutil.which("chromium") or shutil.which("chromium-browser")


def test_page_renders_in_headless_chromium(report, tmp_path):
    browser = _chromium()
    if browser is None:
        pytest.skip("no chromium on this machine (apt-get install chromium to run this test)")
    folder, _, _ = report
    shot = tmp_path / "page.png"
    flags = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        f"--user-data-dir={tmp_path / 'profile'}",
    ]
    done = subprocess.run(
        [
            browser,
            *flags,
            "--enable-logging=stderr",
            "--v=0",
            f"--screenshot={shot}",
            "--window-size=1200,4000",
            (folder / "index.html").as_uri(),
        ],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
        env={**os.environ, "HOME": str(tmp_path)},
    )
    assert shot.exists() and shot.read_bytes()[:4] == b"\x89PNG", done.stderr[-2000:]
    console = [
        line
        for line in done.stderr.splitlines()
        if "CONSOLE" in line and ("Error" in line or "error" in line)
    ]
    missing = [line for line in done.stderr.splitlines() if "ERR_FILE_NOT_FOUND" in line]
    assert not console and not missing, console + missing
    assert Path(shot).stat().st_size > 10_000


def _cli_json(*argv: str) -> dict:
    import io
    from contextlib import redirect_stderr, redirect_stdout

    from hoistcable.analysis.cli.commands import main

    out = io.StringIO()
    with redirect_stdout(out), redirect_stderr(io.StringIO()):
        assert main([*argv, "--json"]) == 0
    return json.loads(out.getvalue())


def test_report_numbers_are_the_commands(report):
    # the same inputs through the individual commands give the page's numbers: Fig. 6 of
    # the quintic (compare) to CVODES's reproducibility, the frequencies (frequencies) exactly
    _, _, summary = report
    compare = _cli_json("compare", "--basis", "clamped", "--modes", "6", "--intervals", "100")
    quintic = summary["responses"]["quintic (Table 5)"]
    for key in ("energy_error_percent", "prototype_energy_end_J", "predicted_energy_end_J"):
        assert quintic[key] == pytest.approx(compare[key], rel=1e-9), key
    frequencies = _cli_json("frequencies", "--target", "model")
    assert summary["frequencies"]["model"]["fixed_beam_Hz"] == frequencies["fixed_beam_Hz"]


@pytest.mark.slow
def test_optima_fanned_out_are_those_solved_here(case):
    # the same NLP on a worker process and here: the same IPOPT iterations, the same profile
    import dataclasses

    from hoistcable.analysis.studies.study import Study

    request = [("optimum", {"duration_s": 39.0})]
    fanned = Study(case, dataclasses.replace(SMALL, workers=2))
    fanned.prefetch(request)
    here = Study(case, SMALL)
    a, b = fanned.optimum(duration_s=39.0), here.optimum(duration_s=39.0)
    assert len(fanned.computed) == 1  # asked for after the prefetch, it is not solved again
    assert a.iterations == b.iterations
    assert a.profile.coefficients == pytest.approx(b.profile.coefficients, rel=1e-9, abs=1e-12)

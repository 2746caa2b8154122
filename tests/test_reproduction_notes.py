"""The reproduction table for a case other than the paper's: it says it is not the paper's,
leaves out the notes (which explain the paper's own numbers), and the Fig. 6 comparison
comes through the caller's hook."""

import json

import pytest

from hoistcable.analysis.cli.commands import main
from hoistcable.analysis.reproduction.table import (
    NOT_PAPER_CASE,
    all_rows,
    build_table,
    format_markdown,
    format_text,
    shared_notes,
)
from hoistcable.analysis.studies.comparison import compare_model_with_prototype
from hoistcable.symbolic.config import _builtin_case_table, case_from_mapping, load_case

# A taller prototype (l0p 171 -> 181 m, so a 160 m travel), a heavier car (756 -> 800 kg)
# and a larger model pulley (65 -> 66 mm).
CHANGES = {
    "base": "paper",
    "prototype": {"elevator": {"initial_length_m": 181.0, "car_mass_kg": 800.0}},
    "model": {"drive": {"pulley_diameter_m": 0.066}},
}
CONFIG = """base = "paper"
[prototype.elevator]
initial_length_m = 181.0
car_mass_kg = 800.0
[model.drive]
pulley_diameter_m = 0.066
"""


@pytest.fixture(scope="module")
def taller():
    return case_from_mapping(CHANGES, name="taller")


@pytest.fixture(scope="module")
def cheap(taller):
    # A coarse comparison (4 modes, 100 intervals) stands in for n = 30 and 60: the notes
    # must show whatever the hook gives, so its accuracy does not matter here.
    return compare_model_with_prototype(taller, modes=4, intervals=100)


@pytest.fixture(scope="module")
def notes(taller, cheap):
    rows = build_table(taller, comparison=lambda modes: cheap)
    return {r.quantity: r.note for r in rows}, rows


def test_notes_are_left_out_for_another_case(notes, case):
    # a note explains a printed value from the paper's own inputs (Π9p = 756/(171 x 1.005),
    # T0p = m_ep g with the g that 7414 N implies): written with another case's numbers it
    # would claim what the paper did not do, so the rows of another case carry none
    _, rows = notes
    assert rows and all(r.note == "" for r in rows)
    assert "Notes" not in format_text(rows)
    own = build_table(case, [r for r in all_rows() if r.source == "Eq. (9)"])
    pi9 = next(r for r in own if r.quantity == "Π9p = m_e/(l0 ρ)")
    assert f"756/(171 x 1.005) = {756 / (171 * 1.005):.3f}" in pi9.note


def test_epsilon_row_uses_the_hook(taller, cheap, notes):
    _, rows = notes
    row = next(r for r in rows if r.source == "Sec. 7, Eq. (64)")
    assert row.value == cheap.energy_error_percent


def test_a_note_shared_by_rows_is_printed_once(case):
    # Table 5's C4 of regions 1 and 7 share one note: the text lists each note once, with
    # the numbers of the rows it explains
    results = build_table(case, [r for r in all_rows() if r.source == "Table 5"])
    shared = [n for n, rows in shared_notes(results).items() if len(rows) > 1]
    assert shared
    text = format_text(results)
    for note in {r.note for r in results if r.note}:
        assert text.count(note) == 1


def test_comparison_hook_is_called_once_per_modes(case):
    calls = []
    coarse = compare_model_with_prototype(case, modes=4, intervals=100)

    def source(modes):
        calls.append(modes)
        return coarse

    epsilon = [r for r in all_rows() if r.source == "Sec. 7, Eq. (64)"]
    (result,) = build_table(case, epsilon, comparison=source)
    # the row's value (n = 30) and its note (n = 30 and 60) ask twice for n = 30: one call
    assert sorted(calls) == [30, 60]
    assert result.value == coarse.energy_error_percent


def test_table_says_the_case_is_not_the_papers(notes, case):
    _, rows = notes
    assert not any(r.paper_case for r in rows)
    assert all(r.as_dict()["paper_case"] is False for r in rows)
    assert format_text(rows).startswith(NOT_PAPER_CASE)
    assert format_markdown(rows).startswith(NOT_PAPER_CASE)
    paper = build_table(case, [r for r in all_rows() if r.source == "Eq. (9)"])
    assert all(r.paper_case for r in paper)
    assert NOT_PAPER_CASE not in format_text(paper) + format_markdown(paper)
    assert format_markdown(paper).startswith("| source |")


def test_a_name_alone_keeps_the_papers_case(tmp_path):
    # a config that changes nothing is the paper's case under another name
    path = tmp_path / "same.toml"
    path.write_text('base = "paper"\n')
    rows = [r for r in all_rows() if r.source == "Eq. (9)"]
    assert all(r.paper_case for r in build_table(load_case(path), rows))


def test_reproduce_json_says_the_case_is_not_the_papers(tmp_path, capsys, monkeypatch, cheap):
    # the coarse comparison stands in for the command's n = 30 and 60 (the labels are
    # under test here, not ε)
    from hoistcable.analysis.reproduction import table as reproduction

    monkeypatch.setattr(reproduction, "compare_model_with_prototype", lambda c, modes: cheap)
    path = tmp_path / "taller.toml"
    path.write_text(CONFIG)
    assert main(["reproduce", "--json", "--config", str(path)]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert rows and all(r["paper_case"] is False for r in rows)
    epsilon = next(r for r in rows if r["source"] == "Sec. 7, Eq. (64)")
    assert epsilon["value"] == cheap.energy_error_percent
    assert main(["reproduce", "--config", str(path)]) == 0
    assert capsys.readouterr().out.startswith(NOT_PAPER_CASE)


def _without(table: str, tmp_path) -> str:
    """The paper's case written out in full, without ``[table]``."""
    lines = []
    for target, tables in _builtin_case_table("paper").items():
        for name, values in tables.items():
            if f"{target}.{name}" == table:
                continue
            lines.append(f"[{target}.{name}]")
            lines += [f"{key} = {value!r}" for key, value in values.items()]
    path = tmp_path / "own.toml"
    path.write_text("\n".join(lines) + "\n")
    return str(path)


@pytest.mark.parametrize("table", ["model.drive", "model.band", "model.band_loop"])
def test_a_missing_table_is_one_line_naming_it(table, tmp_path, capsys):
    assert main(["reproduce", "--config", _without(table, tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert err[0].startswith(f"hoistcable: error: {table} = ") and f"[{table}]" in err[0]


def test_paper_case_notes_check_their_claims(case):
    # The claims of the notes are computed: ρm l0m g = 0.0392 x 2.51 x 9.81 = 0.96523 N,
    # which the paper prints truncated as 0.96; F_e = F_g = 6.2 N gives all twelve printed
    # figures of Sec. 5.2 (tests/test_tension.py checks five of them one by one).
    wanted = {
        "model band weight at the start, ρm l0m g",
        "total elongation Δl_t of the loop",
        "prototype peak jerk (the industry limit is 1.5)",
    }
    rows = [r for r in all_rows() if r.quantity in wanted]
    notes = {r.quantity: r.note for r in build_table(case, rows)}
    weight = 0.0392 * 2.51 * 9.81
    assert notes["model band weight at the start, ρm l0m g"] == (
        f"ρm l0m g = {weight:.4f} N, printed 0.96: the paper truncates (0.97 rounded)."
    )
    assert (
        "gives 12 of the 12 printed figures of Sec. 5.2"
        in notes["total elongation Δl_t of the loop"]
    )
    # the quintic's peak jerk 1.5 a² (1 − β)/(β v) = 1.5 x 0.75² x 5 / 5 = 0.84375 m/s^3
    # (printed to four digits, 0.8437 or 0.8438 by the last bit), 1 − 0.84375/1.5 = 44 % under
    jerk = notes["prototype peak jerk (the industry limit is 1.5)"]
    assert "= 0.843" in jerk and "is 44 % under the paper's 1.5 m/s^3" in jerk

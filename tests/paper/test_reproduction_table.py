"""The reproduction table: printed values agree to their printed precision or carry a note,
and every value comes from a computation on the case."""

import dataclasses

import pytest

from analysis.reproduction import all_rows, build_table, evaluate
from symbolic.parameters import Case, System


def perturbed(case: Case) -> Case:
    """The case with every numeric parameter changed by a different small factor."""
    counter = iter(range(1000))

    def change(obj):
        updates = {}
        for f in dataclasses.fields(obj):
            value = getattr(obj, f.name)
            if dataclasses.is_dataclass(value):
                updates[f.name] = change(value)
            elif f.metadata.get("rule") in ("positive", "nonnegative"):
                updates[f.name] = value * (1 + 0.004 * (next(counter) % 9 + 1))
        return dataclasses.replace(obj, **updates)

    return Case(name="perturbed", prototype=change(case.prototype), model=change(case.model))


ROWS = all_rows()


def test_rows_are_unique_and_complete():
    keys = [(r.source, r.quantity) for r in ROWS]
    assert len(keys) == len(set(keys))
    for row in ROWS:
        float(row.paper)  # the printed value parses
        assert row.unit


@pytest.mark.parametrize("row", ROWS, ids=lambda r: f"{r.source}: {r.quantity}")
def test_row_agrees_or_explains(case, row):
    result = evaluate(row, case)
    if not result.within_precision:
        assert len(result.note) > 40, f"{row.quantity}: differs {result.rel_diff:+.2%} with no note"


@pytest.mark.parametrize("row", ROWS, ids=lambda r: f"{r.source}: {r.quantity}")
def test_row_value_is_computed_from_the_case(case, row):
    assert isinstance(case.prototype, System)
    here = evaluate(row, case).value
    there = evaluate(row, perturbed(case)).value
    assert here != there, f"{row.quantity}: the value does not depend on the parameters"


def test_json_keys(case):
    keys = set(build_table(case)[0].as_dict())
    assert {"source", "quantity", "unit", "paper", "value", "rel_diff", "note"} <= keys


def test_printed_tolerance():
    row = ROWS[0]
    assert dataclasses.replace(row, paper="0.2").printed_tolerance == pytest.approx(0.05)
    assert dataclasses.replace(row, paper="6.4e-9").printed_tolerance == pytest.approx(5e-11)
    assert dataclasses.replace(row, paper="175").printed_tolerance == pytest.approx(0.5)

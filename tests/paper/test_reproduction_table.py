"""The reproduction table: printed values agree to their printed precision or carry a note,
and every value comes from a computation on the case."""

import dataclasses
import functools

import pytest

from hoistcable.analysis.reproduction.table import (
    all_rows,
    build_table,
    evaluate,
    printed_tolerance,
)
from hoistcable.analysis.studies.comparison import compare_model_with_prototype
from hoistcable.symbolic.config import paper_case
from hoistcable.symbolic.parameters import Case, System


@functools.cache
def paper_comparison(modes: int):
    """The paper case's Fig. 6 comparison, computed once for the rows of this module."""
    return compare_model_with_prototype(paper_case(), modes=modes)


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
    result = evaluate(row, case, comparison=paper_comparison)
    if not result.within_precision:
        assert len(result.note) > 40, f"{row.quantity}: differs {result.rel_diff:+.2%} with no note"


@pytest.mark.parametrize("row", ROWS, ids=lambda r: f"{r.source}: {r.quantity}")
def test_row_value_is_computed_from_the_case(case, row):
    assert isinstance(case.prototype, System)
    here = evaluate(row, case, comparison=paper_comparison).value
    there = evaluate(row, perturbed(case)).value
    if row.paper_value == 0:
        # A printed zero that the equations make exactly zero (C3 = 0 by Eq. 45, the start
        # at rest, ...) cannot move with the parameters: it must stay exactly zero.
        assert here == 0.0 and there == 0.0, f"{row.quantity}: {here}, {there}"
    else:
        assert here != there, f"{row.quantity}: the value does not depend on the parameters"


def test_json_keys(case):
    keys = set(build_table(case)[0].as_dict())
    assert {"source", "quantity", "unit", "paper", "value", "rel_diff", "note"} <= keys


def test_printed_tolerance():
    assert printed_tolerance("0.2") == pytest.approx(0.05)
    assert printed_tolerance("6.4e-9") == pytest.approx(5e-11)
    assert printed_tolerance("175") == pytest.approx(0.5)
    assert printed_tolerance("9099") == pytest.approx(0.5)
    assert printed_tolerance("-119430") == pytest.approx(5.0)

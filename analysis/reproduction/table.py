"""The reproduction table: every number the paper prints, beside the project's own value.

A row holds the paper's value as printed and a function that computes the project's value
from the :class:`Inputs` of the table (the case, and the Fig. 6 comparison through a hook
that a caller who already has it can fill) when the table is built, never a typed-in
result. The printed precision (half a unit of the last printed digit) decides whether the
two agree; a row that does not agree carries a note that explains why, backed by a
computation where one exists. Every number in a note is computed from the case or is a
value the paper prints, named as the paper's.

The rows are of the paper's case: for another case (``--config``) the table says so, and a
row compares the paper's printed value with that case's, where differences are expected.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from decimal import Decimal

from hoistcable.analysis.studies.comparison import Comparison, compare_model_with_prototype
from hoistcable.symbolic.parameters import Case

__all__ = [
    "NOT_PAPER_CASE",
    "Inputs",
    "Row",
    "RowResult",
    "build_table",
    "format_markdown",
    "format_text",
    "inputs_for",
    "is_paper_case",
    "printed_tolerance",
    "register",
    "shared_notes",
]

ComparisonSource = Callable[[int], Comparison]

NOT_PAPER_CASE = (
    "This is not the paper's case: the rows compare the paper's printed values with this "
    "case, so differences are expected. The notes, which explain each printed value from "
    "the paper's own inputs, are left out: 'hoistcable reproduce' without --config gives "
    "them."
)


def is_paper_case(case: Case) -> bool:
    """Whether ``case`` holds the paper's prototype and model (its name aside)."""
    return case.is_paper


@dataclass(frozen=True)
class Inputs:
    """What the rows compute from: the case, and the Fig. 6 comparison of its model with its
    prototype at a number of modes (memoised for one table)."""

    case: Case
    comparison: ComparisonSource


def inputs_for(case: Case, comparison: ComparisonSource | None = None) -> Inputs:
    """The inputs of a table for ``case``; ``comparison(modes)`` defaults to
    :func:`~analysis.studies.comparison.compare_model_with_prototype` of the case, and each number of
    modes is computed at most once."""
    if comparison is None:

        def comparison(modes: int) -> Comparison:
            return compare_model_with_prototype(case, modes=modes)

    return Inputs(case, functools.cache(comparison))


Compute = Callable[[Inputs], float]
Note = str | Callable[[Inputs], str]


def printed_tolerance(text: str) -> float:
    """Half a unit of the last significant printed digit: '0.2' → 0.05, '6.4e-9' → 5e-11,
    '175' → 0.5. A whole number of five or more digits that ends in zeros ('119430') is
    taken as rounded to its last nonzero digit (± 5), as tables print large coefficients."""
    exponent = Decimal(text).as_tuple().exponent
    assert isinstance(exponent, int)
    digits = text.lstrip("+-")
    if exponent == 0 and len(digits) >= 5 and digits.endswith("0"):
        exponent = len(digits) - len(digits.rstrip("0"))
    return 0.5 * 10.0**exponent


@dataclass(frozen=True)
class Row:
    """One printed number of the paper and how the project computes it."""

    source: str
    quantity: str
    unit: str
    paper: str
    compute: Compute
    note: Note = ""

    @property
    def paper_value(self) -> float:
        return float(self.paper)

    @property
    def printed_tolerance(self) -> float:
        return printed_tolerance(self.paper)


@dataclass(frozen=True)
class RowResult:
    """A row evaluated for one case."""

    source: str
    quantity: str
    unit: str
    paper: float
    paper_text: str
    value: float
    rel_diff: float
    within_precision: bool
    note: str
    paper_case: bool = True

    def as_dict(self) -> dict[str, object]:
        """Plain data; a relative difference to a printed zero is null (JSON has no inf).
        ``paper_case`` is false when the row's value is of a case other than the paper's."""
        return {
            "source": self.source,
            "quantity": self.quantity,
            "unit": self.unit,
            "paper": self.paper,
            "value": self.value,
            "rel_diff": self.rel_diff if math.isfinite(self.rel_diff) else None,
            "within_precision": self.within_precision,
            "note": self.note,
            "paper_case": self.paper_case,
        }


_SECTIONS: list[Callable[[], Iterable[Row]]] = []


def register(section: Callable[[], Iterable[Row]]) -> Callable[[], Iterable[Row]]:
    """Add a function that yields rows to the table (a decorator)."""
    _SECTIONS.append(section)
    return section


def all_rows() -> list[Row]:
    """Every registered row, in the order of the paper."""
    import hoistcable.analysis.reproduction.rows  # noqa: F401  (registers the rows)

    return [row for section in _SECTIONS for row in section()]


def _evaluate(row: Row, inputs: Inputs, paper: bool) -> RowResult:
    value = float(row.compute(inputs))
    printed = row.paper_value
    rel_diff = (value - printed) / abs(printed) if printed != 0 else math.inf
    within = abs(value - printed) <= row.printed_tolerance * (1 + 1e-9)
    # a note explains the paper's printed value from the paper's inputs: of another case
    # it would say something false
    note = "" if not paper else row.note(inputs) if callable(row.note) else row.note
    return RowResult(
        row.source,
        row.quantity,
        row.unit,
        printed,
        row.paper,
        value,
        rel_diff,
        within,
        note,
        paper,
    )


def evaluate(row: Row, case: Case, *, comparison: ComparisonSource | None = None) -> RowResult:
    """One row for ``case`` (``comparison`` as in :func:`build_table`)."""
    return _evaluate(row, inputs_for(case, comparison), is_paper_case(case))


def build_table(
    case: Case,
    rows: Iterable[Row] | None = None,
    *,
    comparison: ComparisonSource | None = None,
) -> list[RowResult]:
    """Evaluate every row (or the given ones) for ``case``.

    ``comparison(modes)`` gives the Fig. 6 comparison (:class:`~analysis.studies.comparison.Comparison`)
    at ``modes`` modes for the rows that need one; by default it is computed by
    :func:`~analysis.studies.comparison.compare_model_with_prototype`, once per number of modes. A
    caller that already has the comparisons passes them here so that they are not computed
    again.
    """
    inputs = inputs_for(case, comparison)
    paper = is_paper_case(case)
    return [_evaluate(row, inputs, paper) for row in (all_rows() if rows is None else rows)]


def _value_text(result: RowResult) -> str:
    return f"{result.value:.4g}" if abs(result.value) < 1e4 else f"{result.value:.6g}"


def _is_paper(results: list[RowResult]) -> bool:
    return all(r.paper_case for r in results)


def _status(result: RowResult) -> str:
    return "ok" if result.within_precision else "differs"


def format_text(results: list[RowResult]) -> str:
    """A plain-text table for the terminal, notes below it."""
    header = ("source", "quantity", "unit", "paper", "project", "rel. diff", "")
    lines = [
        (
            r.source,
            r.quantity,
            r.unit,
            r.paper_text,
            _value_text(r),
            f"{r.rel_diff:+.2%}",
            _status(r),
        )
        for r in results
    ]
    widths = [max(len(str(x[i])) for x in [header, *lines]) for i in range(len(header))]
    out = [
        "  ".join(str(c).ljust(w) for c, w in zip(row, widths, strict=True)).rstrip()
        for row in [header, *lines]
    ]
    out.insert(1, "  ".join("-" * w for w in widths))
    if not _is_paper(results):
        out.insert(0, NOT_PAPER_CASE + "\n")
    agree = sum(r.within_precision for r in results)
    out.append(f"\n{agree} of {len(results)} printed values reproduced to the printed precision.")
    notes = shared_notes(results)
    if notes:
        out.append("\nNotes (by row):")
        out.extend(f"[{_rows_text(rows)}] {note}" for note, rows in notes.items())
    return "\n".join(out)


def shared_notes(results: list[RowResult]) -> dict[str, list[int]]:
    """Each distinct note once, with the rows (numbered from 1) it explains."""
    notes: dict[str, list[int]] = {}
    for i, r in enumerate(results, 1):
        if r.note:
            notes.setdefault(r.note, []).append(i)
    return notes


def _rows_text(rows: list[int]) -> str:
    """1, 2, 3, 5 -> '1-3, 5'."""
    runs: list[list[int]] = []
    for i in rows:
        if runs and i == runs[-1][-1] + 1:
            runs[-1].append(i)
        else:
            runs.append([i])
    return ", ".join(f"{r[0]}-{r[-1]}" if len(r) > 1 else f"{r[0]}" for r in runs)


def format_markdown(results: list[RowResult]) -> str:
    """A Markdown table with a note column (after a line that says so when the case is not
    the paper's)."""
    out = [] if _is_paper(results) else [NOT_PAPER_CASE, ""]
    out += [
        "| source | quantity | unit | paper | project | rel. diff | note |",
        "|---|---|---|---:|---:|---:|---|",
    ]
    for r in results:
        note = r.note.replace("|", "\\|") if r.note else ""
        flag = "" if r.within_precision else "**differs** "
        out.append(
            f"| {r.source} | {r.quantity} | {r.unit} | {r.paper_text} | {_value_text(r)} "
            f"| {r.rel_diff:+.2%} | {flag}{note} |"
        )
    return "\n".join(out)

"""The reproduction table: every number the paper prints, beside the project's own value.

A row holds the paper's value as printed and a function that computes the project's value
from a :class:`~symbolic.parameters.Case` when the table is built, never a typed-in
result. The printed precision (half a unit of the last printed digit) decides whether the
two agree; a row that does not agree carries a note that explains why, backed by a
computation where one exists.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from decimal import Decimal

from hoistcable.symbolic.parameters import Case

__all__ = [
    "Row",
    "RowResult",
    "build_table",
    "format_markdown",
    "format_text",
    "printed_tolerance",
    "register",
]

Compute = Callable[[Case], float]
Note = str | Callable[[Case], str]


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

    def as_dict(self) -> dict[str, object]:
        """Plain data; a relative difference to a printed zero is null (JSON has no inf)."""
        return {
            "source": self.source,
            "quantity": self.quantity,
            "unit": self.unit,
            "paper": self.paper,
            "value": self.value,
            "rel_diff": self.rel_diff if math.isfinite(self.rel_diff) else None,
            "within_precision": self.within_precision,
            "note": self.note,
        }


_SECTIONS: list[Callable[[], Iterable[Row]]] = []


def register(section: Callable[[], Iterable[Row]]) -> Callable[[], Iterable[Row]]:
    """Add a function that yields rows to the table (a decorator)."""
    _SECTIONS.append(section)
    return section


def all_rows() -> list[Row]:
    """Every registered row, in the order of the paper."""
    import hoistcable.analysis.reproduction_rows  # noqa: F401  (registers the rows)

    return [row for section in _SECTIONS for row in section()]


def evaluate(row: Row, case: Case) -> RowResult:
    value = float(row.compute(case))
    paper = row.paper_value
    rel_diff = (value - paper) / abs(paper) if paper != 0 else math.inf
    within = abs(value - paper) <= row.printed_tolerance * (1 + 1e-9)
    note = row.note(case) if callable(row.note) else row.note
    return RowResult(
        row.source, row.quantity, row.unit, paper, row.paper, value, rel_diff, within, note
    )


def build_table(case: Case, rows: Iterable[Row] | None = None) -> list[RowResult]:
    """Evaluate every row (or the given ones) for ``case``."""
    return [evaluate(row, case) for row in (all_rows() if rows is None else rows)]


def _value_text(result: RowResult) -> str:
    return f"{result.value:.4g}" if abs(result.value) < 1e4 else f"{result.value:.6g}"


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
    agree = sum(r.within_precision for r in results)
    out.append(f"\n{agree} of {len(results)} printed values reproduced to the printed precision.")
    notes = [(i, r) for i, r in enumerate(results, 1) if r.note]
    if notes:
        out.append("\nNotes:")
        out.extend(f"[{i}] {r.source}, {r.quantity}: {r.note}" for i, r in notes)
    return "\n".join(out)


def format_markdown(results: list[RowResult]) -> str:
    """A Markdown table with a note column."""
    out = [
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

"""The HTML of the report: number formatting, tables, the page around the sections."""

from __future__ import annotations

import html
import math
from collections.abc import Sequence
from typing import Any

__all__ = ["CSS", "drive_tables_html", "fmt", "page", "table"]


def fmt(value: Any, digits: int = 4) -> str:
    if value is None:
        return "–"
    if isinstance(value, float):
        if math.isinf(value):
            return "inf"
        return f"{value:.{digits}g}"
    return html.escape(str(value))


def table(header: list[str], rows: list[list[Any]], cls: str = "") -> str:
    head = "".join(f"<th>{html.escape(h)}</th>" for h in header)

    def cell(c: Any) -> str:
        text = (
            isinstance(c, str)
            and not c.replace(".", "")
            .replace("-", "")
            .replace("+", "")
            .replace("%", "")
            .strip()
            .isdigit()
        )
        return f'<td class="t">{fmt(c)}</td>' if text else f"<td>{fmt(c)}</td>"

    body = "".join("<tr>" + "".join(cell(c) for c in row) + "</tr>" for row in rows)
    return f'<table class="{cls}"><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>'


def drive_tables_html(rows: list[dict[str, Any]]) -> str:
    """The controller tables written to servo/, linked, with the drive's interpolation error."""
    head = "".join(
        f"<th>{h}</th>"
        for h in (
            "profile",
            "format",
            "file",
            "cycle [s]",
            "interpolation",
            "error [counts]",
            "error [m/s]",
        )
    )
    body = []
    for r in rows:
        if r["file"] is None:
            cells = [html.escape(r["profile"]), html.escape(r["format"]), "not written"]
            cells += ["", "", html.escape(r["note"]), ""]
        else:
            link = f'<a href="servo/{html.escape(r["file"])}">{html.escape(r["file"])}</a>'
            cycle = "region" if r["cycle_s"] is None else fmt(r["cycle_s"])
            cells = [
                html.escape(r["profile"]),
                html.escape(r["format"]),
                link,
                cycle,
                html.escape(r["interpolation"]),
                fmt(r["interpolation_error_counts"], 3),
                fmt(r["interpolation_error_m_s"], 3),
            ]
        body.append("<tr>" + "".join(f"<td>{c}</td>" for c in cells) + "</tr>")
    intro = (
        "<p>Each table in the format its controller loads, at the longest cycle at which the "
        "drive's own interpolation between the points stays within 1 encoder count of the "
        "profile (<code>servo-table --cycle auto</code>).</p>"
    )
    rows_html = "".join(body)
    return f'{intro}<table class="drive"><thead><tr>{head}</tr></thead><tbody>{rows_html}</tbody></table>'


CSS = """
body { font-family: system-ui, sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; color: #222; }
h1 { font-size: 1.6em; } h2 { border-bottom: 1px solid #ccc; padding-bottom: .2em; margin-top: 2em; }
table { border-collapse: collapse; margin: 1em 0; font-size: .9em; }
th, td { border: 1px solid #ddd; padding: .25em .5em; text-align: right; vertical-align: top; }
th { background: #f3f3f3; } td:first-child, th:first-child { text-align: left; }
table.notes td:last-child { text-align: left; max-width: 32em; font-size: .85em; }
td.t { text-align: left; }
img { max-width: 100%; border: 1px solid #eee; } .bad { color: #a00; } nav a { margin-right: 1em; }
"""


def page(case_name: str, sections: Sequence[Any], preface: str = "") -> str:
    """The whole page: a title, a preface, a navigation bar and one element per section
    (anything with ``id``, ``title`` and ``html``)."""
    nav = "".join(
        f'<a href="#{s.id}">{html.escape(s.title.split(":")[0].split(" (")[0])}</a>'
        for s in sections
    )
    body = "".join(
        f'<section id="{s.id}"><h2>{html.escape(s.title)}</h2>{s.html}</section>' for s in sections
    )
    name = html.escape(case_name)
    return (
        f'<!DOCTYPE html><html lang="en"><head><meta charset="utf-8">'
        f"<title>hoistcable report: {name}</title><style>{CSS}</style></head><body>"
        f"<h1>hoistcable report: case '{name}'</h1>{preface}<nav>{nav}</nav>{body}</body></html>"
    )

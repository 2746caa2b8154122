"""The monitor's input streams: CSV files, or standard input line by line, each a series of
samples in time; merged in time order as they arrive.

Columns (a header line first, SI units):

- building sensor: ``time_s`` and ``acceleration_m_s2`` or ``displacement_m``;
- car: ``time_s`` and ``height_m`` (the car's floor level above the lowest served landing)
  or ``floor``; optionally the commanded ``velocity_m_s`` and ``acceleration_m_s2`` (upwards
  positive), which the monitor takes in place of differences of the positions, and the
  trip's ``destination_floor``, from which it predicts the sway if the trip is completed;
- rope sensor: ``time_s`` and ``displacement_m`` (the rope relative to the shaft wall);
- the car's load: ``time_s`` and ``load_kg``.

A line that cannot be read (too few fields, a value that is not a finite number) is not an
error that stops the monitor: it arrives as a sample without values, and the monitor voids
its estimate with that reason. A header without the columns is an error.
"""

from __future__ import annotations

import heapq
import math
import sys
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

from hoistcable.symbolic.errors import ParameterError

__all__ = ["Sample", "Stream", "merged", "open_stream"]

# stream kind -> (the columns it needs, one of each group; optional columns)
COLUMNS = {
    "building": ((("time_s",), ("acceleration_m_s2", "displacement_m")), ()),
    "car": (
        (("time_s",), ("height_m", "floor")),
        ("velocity_m_s", "acceleration_m_s2", "destination_floor"),
    ),
    "rope": ((("time_s",), ("displacement_m",)), ()),
    "load": ((("time_s",), ("load_kg",)), ()),
}


@dataclass(frozen=True)
class Sample:
    """One line of a stream: its time, the stream's index, its values by column (None when
    the line could not be read) and its line number."""

    time_s: float
    stream: int
    values: dict[str, float] | None
    line: int
    problem: str = ""


@dataclass(frozen=True)
class Stream:
    """A named input: its kind (a key of :data:`COLUMNS`), the option it came from, its
    columns and its lines."""

    kind: str
    key: str
    name: str
    columns: tuple[str, ...]
    lines: Iterator[str]

    @property
    def is_sensor(self) -> bool:
        """A building or rope sensor's stream (a row each sample), not the car's or load's."""
        return self.kind in ("building", "rope")

    @property
    def measured(self) -> str:
        """The building sensor's or car's column that carries the value."""
        groups, _ = COLUMNS[self.kind]
        return next(c for c in groups[1] if c in self.columns)

    def samples(self, index: int) -> Iterator[Sample]:
        """The stream's samples; an unreadable line as a sample without values."""
        wanted = list(self.columns)
        last = -math.inf  # an unreadable line keeps its place after the last readable one
        for number, line in enumerate(self.lines, start=2):
            text = line.strip()
            if not text or text.startswith("#"):
                continue
            fields = [f.strip() for f in text.split(",")]
            values: dict[str, float] = {}
            problem = ""
            if len(fields) != len(wanted):
                problem = f"{len(fields)} fields where the header has {len(wanted)}"
            else:
                for name, field in zip(wanted, fields, strict=True):
                    try:
                        value = float(field)
                    except ValueError:
                        value = math.nan
                    if not math.isfinite(value):
                        problem = f"{name} = {field!r} is not a finite number"
                        break
                    values[name] = value
            if problem:
                yield Sample(last, index, None, number, problem)
            else:
                last = values["time_s"]
                yield Sample(last, index, values, number)


def open_stream(source: str, kind: str, key: str, name: str, stdin: TextIO | None = None) -> Stream:
    """The stream from a CSV file, or from standard input when ``source`` is ``-``; its
    header checked against :data:`COLUMNS`."""
    if source == "-":
        handle: Iterable[str] = stdin if stdin is not None else sys.stdin
    else:
        path = Path(source)
        try:
            handle = path.open(encoding="utf-8", newline="")
        except OSError as error:
            reason = error.strerror or type(error).__name__
            raise ParameterError(key, source, f"could not be read ({reason})") from None
    lines = iter(handle)
    header = next(lines, "")
    columns = tuple(c.strip() for c in header.strip().split(","))
    groups, optional = COLUMNS[kind]
    for group in groups:
        if not any(c in columns for c in group):
            raise ParameterError(
                key,
                source,
                f"must have a header with the column {' or '.join(group)} (it has "
                f"{', '.join(columns) or 'no header'})",
            )
    allowed = {c for group in groups for c in group} | set(optional)
    for c in columns:
        if c not in allowed:
            raise ParameterError(
                key, source, f"has the column {c!r}; the columns are {', '.join(sorted(allowed))}"
            )
    return Stream(kind, key, name, columns, lines)


def merged(streams: list[Stream]) -> Iterator[Sample]:
    """All streams' samples in time order (each stream read as far as the merge needs, so
    standard input is processed line by line); a stream's sample that goes back in time
    arrives after its predecessor, where the monitor finds it out of order. At equal times the
    car's and the load's samples come first: the sensors' rows then see the car where it is."""
    return heapq.merge(
        *(s.samples(i) for i, s in enumerate(streams)),
        key=lambda sample: (sample.time_s, streams[sample.stream].kind not in ("car", "load")),
    )

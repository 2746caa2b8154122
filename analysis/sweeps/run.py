"""A design sweep: every point of a spec (:mod:`analysis.sweeps.spec`) on dask workers
(:func:`analysis.sweeps.fanout.fan_out`), one JSON line per point written as it finishes, a CSV
table and a plot at the end.

The output folder holds ``points.jsonl`` (every record, appended), ``table.csv`` (one row
per point of the spec) and ``residual_energy.png`` (residual energy against flight time,
one line per case and kind of profile). Rerunning with the same folder computes only the
points that have no record yet; the failed ones again only with ``retry_failed``.
"""

from __future__ import annotations

import csv
import io
import json
import os
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hoistcable.analysis.sweeps.fanout import Outcome, fan_out
from hoistcable.analysis.sweeps.spec import PROFILE_KINDS, STUDIES, Point, SweepSpec, plan_profile
from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.files import write_text_atomic

__all__ = ["RECORDS", "SweepSummary", "run_point", "run_sweep", "sweep_table"]

RECORDS = "points.jsonl"
TABLE = "table.csv"
PLOT = "residual_energy.png"


def run_point(task: Mapping[str, Any]) -> dict[str, Any]:
    """Compute one point on the worker: build its case from the plain-data table, plan its
    profile (an IPOPT solve for ``optimal``), simulate its trip as the residual-energy
    yardstick does (:func:`planning.yardstick.arrival`) and read the studies off the
    response. Everything CasADi needs is built here, in this process."""
    from hoistcable.planning.yardstick import arrival
    from hoistcable.symbolic.cable import CableModel
    from hoistcable.symbolic.config import case_from_mapping

    case = case_from_mapping(task["case"], name=task.get("name", "sweep"))
    system = case.target(task["target"])
    params = task["profile"]
    outputs: dict[str, Any] = {}
    if PROFILE_KINDS[params["kind"]].planned_in_check:
        profile = plan_profile(case, task["target"], params)
    else:
        from hoistcable.planning.optimal import optimize_profile

        result = optimize_profile(
            system,
            objective=params["objective"],
            duration_s=params["duration_s"],
            modes=params["modes"],
            intervals=params["intervals"],
            max_jerk_m_s3=params["max_jerk_m_s3"],
            continuous_jerk=params["continuous_jerk"],
            energy_max_J=params["energy_max_J"],
            max_iter=params["max_iter"],
            require_success=True,
        )
        profile = result.profile
        outputs.update(
            ipopt_status=result.status,
            ipopt_iterations=result.iterations,
            ipopt_solve_time_s=result.solve_time_s,
            residual_energy_nlp_J=result.residual_energy_nlp_J,
        )
    outputs["flight_time_s"] = profile.duration_s
    if task["studies"]:
        model = CableModel(system, task["simulation"]["modes"])
        trip = arrival(model, profile, intervals=task["simulation"]["intervals"])
        (response,) = trip.responses
        for name in task["studies"]:
            outputs[STUDIES[name].column] = STUDIES[name].value(response)
    return outputs


def _record(point: Point, outcome: Outcome) -> dict[str, Any]:
    return {
        "id": point.id,
        "case": point.case_name,
        "profile": point.profile_label,
        "overrides": point.overrides,
        "target": point.target,
        "parameters": point.profile,
        "status": "ok" if outcome.ok else "failed",
        "error": outcome.error,
        "outputs": outcome.value or {},
        "wall_time_s": outcome.wall_time_s,
        "worker": outcome.worker,
        "finished_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
    }


def _read_lines(path: Path) -> list[dict[str, Any]]:
    """Every record in the file; a line cut short by a kill is skipped."""
    records = []
    if path.exists():
        for line in path.read_text("utf-8").splitlines():
            try:
                record = json.loads(line)
            except json.JSONDecodeError:
                continue
            if isinstance(record, dict) and "id" in record:
                records.append(record)
    return records


def _read_records(path: Path) -> dict[str, dict[str, Any]]:
    """The last record of every point id."""
    return {record["id"]: record for record in _read_lines(path)}


class _Appender:
    """Appends one JSON line per record, on disk (fsync) before the next one."""

    def __init__(self, path: Path) -> None:
        self.path = path
        if path.exists() and path.stat().st_size and not path.read_bytes().endswith(b"\n"):
            with path.open("ab") as handle:  # a line cut short: start the next one afresh
                handle.write(b"\n")

    def __call__(self, record: Mapping[str, Any]) -> None:
        line = json.dumps(record, allow_nan=False, default=str) + "\n"
        self.path.parent.mkdir(exist_ok=True)
        with self.path.open("a", encoding="utf-8") as handle:
            handle.write(line)
            handle.flush()
            os.fsync(handle.fileno())


def _folder(directory: Path, force: bool) -> Path:
    """The output folder: new (made with the first record, so that a sweep that cannot
    start leaves nothing), or one of an earlier sweep (resumed, or started afresh with
    ``force``); any other existing folder is refused."""
    ours = (RECORDS, TABLE, PLOT)
    if directory.exists():
        if not directory.is_dir():
            raise ParameterError("-o", str(directory), "exists and is not a folder")
        others = [p.name for p in directory.iterdir() if p.name not in ours]
        if others and not (directory / RECORDS).exists():
            raise ParameterError(
                "-o", str(directory), "is a folder that holds no sweep", "choose a new folder"
            )
        if force:
            for name in ours:
                (directory / name).unlink(missing_ok=True)
    elif not directory.parent.is_dir():
        raise ParameterError("-o", str(directory), "is in a folder that does not exist")
    return directory  # a new folder is made with the first record


def _columns(rows: list[dict[str, Any]]) -> list[str]:
    """Every key of the rows: the point, its overrides, its profile, its outputs, the run."""
    first, last = ["id", "case", "profile", "status"], ["wall_time_s", "worker", "error"]
    keys = list(dict.fromkeys(k for row in rows for k in row if k not in first + last))

    def group(key: str) -> int:
        return (
            0
            if key.startswith(("prototype.", "model."))
            else 1
            if key.startswith("profile.")
            else 2
        )

    return [*first, *sorted(keys, key=group), *last]


def sweep_table(spec: SweepSpec, records: Mapping[str, Mapping[str, Any]]) -> list[dict[str, Any]]:
    """One flat row per point of the spec that has a record, in the spec's order:
    overrides, profile parameters, outputs, status, wall time."""
    rows = []
    for point in spec.points:
        record = records.get(point.id)
        if record is None:
            continue
        row = {
            "id": point.id,
            "case": record["case"],
            "profile": record["profile"],
            "status": record["status"],
        }
        row.update(record["overrides"])
        row.update({f"profile.{k}": v for k, v in record["parameters"].items()})
        row.update(record["outputs"])
        row["wall_time_s"] = record["wall_time_s"]
        row["worker"] = record["worker"]
        row["error"] = record["error"] or ""
        rows.append(row)
    return rows


def _csv(rows: list[dict[str, Any]]) -> str:
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=_columns(rows), lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: "" if v is None else v for k, v in row.items()})
    return buffer.getvalue()


def plot_sweep(rows: list[dict[str, Any]]):
    """Residual energy at arrival against flight time: one line per case and kind of
    profile, so that each case's front is seen against the others."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.0, 4.5))
    markers = {"quintic": "o-", "ruckig": "s-", "optimal": "^-"}
    series: dict[tuple[str, str], list[tuple[float, float]]] = {}
    for row in rows:
        energy = row.get("residual_energy_J")
        if row["status"] == "ok" and energy is not None:
            series.setdefault((row["case"], row["profile.kind"]), []).append(
                (row["flight_time_s"], energy)
            )
    colours = {case: f"C{i % 10}" for i, case in enumerate(dict.fromkeys(c for c, _ in series))}
    for (case, kind), points in series.items():
        points.sort()
        ax.plot(
            *zip(*points, strict=True), markers[kind], color=colours[case], label=f"{case}: {kind}"
        )
    ax.set_xlabel("flight time T [s]")
    ax.set_ylabel("residual energy E(T) [J]")
    ax.set_title("Residual vibration against flight time, per case")
    ax.grid(True, alpha=0.3)
    if series:
        ax.legend(fontsize="small")
    return fig


@dataclass(frozen=True)
class SweepSummary:
    """What a run of the sweep did."""

    points: int
    ok: int
    failed: int
    computed: int
    reused: int
    interrupted: bool
    table: Path
    plot: Path | None


def _finish(directory: Path, spec: SweepSpec, interrupted: bool, computed: int, reused: int):
    from hoistcable.analysis.plots import save_figure

    records = _read_records(directory / RECORDS)
    rows = sweep_table(spec, records)
    directory.mkdir(exist_ok=True)
    table = write_text_atomic(directory / TABLE, _csv(rows), force=True)
    plot = None
    if "residual-energy" in spec.studies and rows:
        plot = save_figure(plot_sweep(rows), directory / PLOT, force=True)
    ok = sum(r["status"] == "ok" for r in rows)
    return SweepSummary(
        len(spec.points), ok, len(rows) - ok, computed, reused, interrupted, table, plot
    )


def run_sweep(
    spec: SweepSpec,
    output: str | Path,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    force: bool = False,
    retry_failed: bool = False,
    progress: Callable[[str], None] | None = None,
) -> SweepSummary:
    """Run the points of ``spec`` that ``output`` has no record of (all with ``force``),
    write each record as it finishes, then the table and the plot. On Ctrl-C the finished
    points are kept and the table written; the summary says it was interrupted."""
    directory = _folder(Path(output), force)
    records = _read_records(directory / RECORDS)

    def missing(point: Point) -> bool:
        record = records.get(point.id)
        return record is None or (retry_failed and record["status"] != "ok")

    todo = [p for p in spec.points if missing(p)]
    reused = len(spec.points) - len(todo)
    if progress is not None and reused:
        progress(f"sweep: {reused} of {len(spec.points)} points done before, {len(todo)} to run")
    append = _Appender(directory / RECORDS)
    written = len(_read_lines(directory / RECORDS))
    interrupted = False
    try:
        if todo:
            fan_out(
                run_point,
                [p.task for p in todo],
                workers=workers,
                scheduler=scheduler,
                progress=progress,
                label=lambda task: task["label"],
                on_outcome=lambda outcome: append(_record(todo[outcome.index], outcome)),
            )
    except KeyboardInterrupt:
        interrupted = True
    computed = len(_read_lines(directory / RECORDS)) - written  # the lines that made it
    return _finish(directory, spec, interrupted, computed, reused)

"""``hoistcable run``: one comparison report of a case, written into a folder:
``index.html`` (readable offline, figures beside it), ``summary.json`` (every figure the
page shows), the model drive's servo tables for each profile and the exported C code.

The sections (:mod:`analysis.report.sections`) read one :class:`analysis.studies.study.Study`, which
computes every result once; the folder is written after every section is done, whole or
not at all."""

from __future__ import annotations

import html
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from hoistcable.analysis.plots import save_figure
from hoistcable.analysis.report.page import page
from hoistcable.analysis.report.sections import SECTIONS, Section
from hoistcable.analysis.studies.study import Study, StudySettings
from hoistcable.analysis.sweeps.fanout import format_duration
from hoistcable.symbolic import strict_json
from hoistcable.symbolic.files import check_writable, write_folder_atomic
from hoistcable.symbolic.parameters import Case

__all__ = ["ReportSettings", "build_report", "compute_sections"]

ReportSettings = StudySettings  # the report's settings are its study's

# the share of a default run's time each section took on the reference machine (2 cores):
# the estimate of the time left weights the sections still to come by it
EXPECTED_SHARE = {
    "design": 0.09,
    "profiles": 0.04,
    "metrics": 0.09,
    "front": 0.41,
    "reproduction": 0.04,
    "convergence": 0.04,
    "basis-convergence": 0.02,
    "sway": 0.08,
    "shaping": 0.17,
    "export": 0.02,
}


def compute_sections(study: Study) -> tuple[list[Section], list[str]]:
    """Every registered section of the study (those of ``--full`` only when its settings
    say so), and the lines that say what was left out."""
    specs = [
        (name, spec)
        for name, spec in SECTIONS.items()
        if (study.settings.full or not spec.full_only) and not spec.opening
    ]
    total = sum(EXPECTED_SHARE.get(name, 0.01) for name, _ in specs)
    done = 0.0
    sections = []
    for k, (name, spec) in enumerate(specs):
        elapsed = study.elapsed_s()
        left = (
            "" if done == 0 else f", about {format_duration(elapsed * (total - done) / done)} left"
        )
        study.progress(f"[section {k + 1}/{len(specs)}, {format_duration(elapsed)}{left}] {name}")
        sections.append(spec.function(study))
        done += EXPECTED_SHARE.get(name, 0.01)
    opening = [spec.function(study, sections) for spec in SECTIONS.values() if spec.opening]
    sections = opening + sections
    left_out = []
    if not study.settings.full:
        left_out = [
            f"{name}: {spec.left_out}"
            for name, spec in SECTIONS.items()
            if spec.left_out or spec.full_only
        ]
    return sections, left_out


def build_report(
    case: Case,
    directory: str | Path = "report",
    *,
    settings: StudySettings | None = None,
    force: bool = False,
    progress: Callable[[str], None] = lambda s: None,
) -> Path:
    """Compute every section of the case's report (its own building, lab, drive and
    profiles) and write the report folder, whole or not at all."""
    check_writable(directory, force=force, folder=True)  # before the work, not after it
    study = Study(case, settings, progress=progress)
    sections, left_out = compute_sections(study)

    def build(tmp: Path) -> dict[str, Any]:
        return _write(study, sections, left_out, tmp)

    summary = write_folder_atomic(directory, build, force=force)
    progress(f"wrote {Path(directory)}/index.html in {format_duration(summary['run_time_s'])}")
    return Path(directory)


def _write(study: Study, sections: list[Section], left_out: list[str], out: Path) -> dict[str, Any]:
    """Render the computed sections into ``out``: figures, files, the page, summary.json."""
    (out / "figures").mkdir()
    for s in sections:
        for name, fig in s.figures.items():
            save_figure(fig, out / "figures" / name)
        if s.write is not None:
            s.write(out)
    preface = (
        "<p>Lateral vibration of a hoist cable of varying length and its scaled laboratory "
        "model (Zhu &amp; Teppo, J. Sound Vib. 2003), computed by hoistcable. Servo tables "
        "are in <code>servo/</code>, C code in <code>export_*/</code>, every figure in "
        "<code>summary.json</code>.</p>"
    )
    if left_out:
        items = "".join(f"<li>{html.escape(line)}</li>" for line in left_out)
        preface += f"<p>Left out of this run (<code>hoistcable run --full</code> adds them):</p><ul>{items}</ul>"
    (out / "index.html").write_text(page(study.case.name, sections, preface), encoding="utf-8")
    summary: dict[str, Any] = {
        "case": study.case.name,
        "settings": study.settings.as_dict(),
        **{_summary_key(s.id): s.data for s in sections},
        "left_out": left_out,
        "computed": len(study.computed),
        "run_time_s": study.elapsed_s(),
    }
    summary["files"] = sorted(str(p.relative_to(out)) for p in out.rglob("*") if p.is_file())
    text = strict_json.dumps(summary, indent=1, default=_json_default)
    (out / "summary.json").write_text(text, encoding="utf-8")
    return summary


def _summary_key(section_id: str) -> str:
    return section_id.replace("-", "_")


def _json_default(value: Any) -> Any:
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    return str(value)

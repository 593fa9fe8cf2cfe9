"""``physio progress``'s work: read the logs, build each patient's progress, write
``progress.html``, ``progress.md`` and ``progress.json`` (each atomically)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from ..atomic import write_text_atomic
from .progress import build_progress, progress_json
from .progress_html import progress_html
from .progress_logs import read_progress_logs
from .progress_text import progress_markdown

__all__ = ["write_progress_report"]


def write_progress_report(
    logs: list[Path], out: Path, schedule: Path | None = None
) -> dict[str, Any]:
    """Write the report of ``logs`` into ``out`` (created); ``schedule`` is a course file
    whose weeks and days are the schedule of dated (live) sessions. Returns the JSON."""
    read = read_progress_logs(logs)
    days: list[int] | None = None
    if schedule is not None:
        from ..loader.course import load_course

        days = load_course(schedule).course.session_days()
    patients = build_progress(read, days, str(schedule) if schedule is not None else None)
    data = progress_json(patients, read.files)
    out.mkdir(parents=True, exist_ok=True)
    write_text_atomic(out / "progress.json", json.dumps(data, indent=2) + "\n")
    write_text_atomic(out / "progress.md", progress_markdown(patients, read.files))
    write_text_atomic(out / "progress.html", progress_html(patients, read.files))
    return data

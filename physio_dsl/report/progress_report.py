"""``physio progress``'s work: read the logs, build each patient's progress, write
``progress.html``, ``progress.md`` and ``progress.json`` (each atomically)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from ..atomic import write_text_atomic
from ..loader.session_logs import Needs, read_session_logs
from .progress import build_progress, progress_json
from .progress_html import progress_html
from .progress_text import progress_markdown

__all__ = ["NEEDS", "exercise_titles", "write_progress_report"]

# What the report needs of a log beyond each set's number, goal, instruction and count:
# where each set is in the plan, whose sessions they are, and when (a live log's header).
NEEDS = Needs(where=True, patient=True, header=True, by="physio progress")


def exercise_titles(folder: Path) -> dict[str, str]:
    """The title of every exercise the catalogues seen from ``folder`` declare with one
    (a plan's catalogues there: the repository's, then the shipped one)."""
    from ..loader.exercises import ExerciseIndex, catalogue_files

    index = ExerciseIndex(catalogue_files(folder, None))
    declared = (index.find(i) for i in index.known())
    return {d.id: d.entry.title for d in declared if d is not None and d.entry.title}


def write_progress_report(
    logs: list[Path], out: Path, schedule: Path | None = None
) -> dict[str, Any]:
    """Write the report of ``logs`` into ``out`` (created); ``schedule`` is a course file
    whose weeks and days are the schedule of dated (live) sessions. Exercises are shown by
    their titles in the catalogues seen from the first log's folder. Returns the JSON."""
    read = read_session_logs(logs, NEEDS)
    days: list[int] | None = None
    if schedule is not None:
        from ..loader.course import load_course

        days = load_course(schedule).course.session_days()
    patients = build_progress(read, days, str(schedule) if schedule is not None else None)
    data = progress_json(patients, read.files)
    titles = exercise_titles(logs[0].parent if logs else Path.cwd())
    out.mkdir(parents=True, exist_ok=True)
    write_text_atomic(out / "progress.json", json.dumps(data, indent=2) + "\n")
    write_text_atomic(out / "progress.md", progress_markdown(patients, read.files, titles))
    write_text_atomic(out / "progress.html", progress_html(patients, read.files, titles))
    return data

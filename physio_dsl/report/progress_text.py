"""The progress report as Markdown: the same sections as the HTML, as tables."""

from __future__ import annotations

from collections.abc import Mapping

from .progress import PatientProgress
from .progress_tables import Table, patient_tables, schedule_sentence

__all__ = ["progress_markdown"]


def _row(cells: list[str]) -> str:
    return "| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |"


def _table(table: Table) -> list[str]:
    return [_row(table.head), _row(["---"] * len(table.head)), *(_row(r) for r in table.rows)]


def _patient(p: PatientProgress, titles: Mapping[str, str]) -> list[str]:
    tables = patient_tables(p, titles)
    return [
        f"## Patient {p.patient}",
        "",
        p.summary,
        "",
        "".join(schedule_sentence(p.adherence)),
        "",
        "### Trends",
        "",
        *_table(tables.trends),
        "",
        "Per exercise:",
        "",
        *_table(tables.exercise_trends),
        "",
        "### Sessions",
        "",
        *_table(tables.sessions),
        "",
        "### Exercises",
        "",
        *_table(tables.exercises),
        "",
        "### Safety events and pain",
        "",
        *(_table(tables.safety) if tables.safety.rows else ["No safety rule changed a set."]),
        "",
        *(_table(tables.pain) if tables.pain.rows else ["No pain was heard."]),
        "",
    ]


def progress_markdown(
    patients: list[PatientProgress], files: list[str], titles: Mapping[str, str]
) -> str:
    """The whole report as Markdown; ``titles``: exercise titles by id."""
    lines = [
        "# Patient progress",
        "",
        f"{len(patients)} patient(s), from: " + ", ".join(f"`{f}`" for f in files) + ".",
        "",
        "Reps and exertion are what the robot counted and heard; sets skipped by a safety "
        "rule are counted apart. Trends are least-squares lines over the sessions. The "
        "figures are in `progress.html`; every number is in `progress.json`.",
        "",
    ]
    for p in patients:
        lines += _patient(p, titles)
    return "\n".join(lines)

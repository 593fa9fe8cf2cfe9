"""``physio progress``: each patient's progress over their session logs, as HTML, Markdown
and JSON.

The command is declared here (``commands.py`` imports this module to register it); its work
is imported only when it runs.
"""

from __future__ import annotations

from pathlib import Path

import typer

from .application import app
from .console import say
from .options import logs_argument, out_folder_option


@app.command()
def progress(
    logs: list[Path] = logs_argument(),
    out: Path = out_folder_option("progress.html, progress.md and progress.json"),
    schedule: Path | None = typer.Option(
        None,
        "--schedule",
        help="A course file (kind: course) whose weeks and days are the schedule of dated "
        "sessions (live logs): missed sessions are counted against it. A course report "
        "folder brings its own.",
        metavar="COURSE",
    ),
) -> None:
    """Report each patient's progress over their sessions: reps, exertion, ROM, safety
    events, adherence to a schedule and trends, in words and figures."""
    from ..report.progress_report import write_progress_report

    data = write_progress_report(logs, out, schedule)
    for p in data["patients"]:
        say(p["summary"])
    say(f"{len(data['patients'])} patient(s) -> {out}/progress.html, progress.md, progress.json")

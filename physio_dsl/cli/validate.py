"""``physio validate``: check YAML files against the schema and their references."""

from __future__ import annotations

import sys
from pathlib import Path

import typer

from .app import app
from .console import err_console, finish, print_json


@app.command()
def validate(
    paths: list[Path] = typer.Argument(..., help="YAML files or folders (searched recursively)."),
    json_out: bool = typer.Option(False, "--json", help="Print a JSON report on stdout."),
) -> None:
    """Validate plans, patients, patterns, rewards and policy configs.

    Exit 0 when every file is valid, 1 when any is not. Each problem is one line on stderr:
    FILE:LINE:COL: LOC: MESSAGE.
    """
    from ..loader.validate import validate_paths

    report = validate_paths(paths)
    for problem in report.problems:
        print(problem.format(), file=sys.stderr)
    if json_out:
        print_json(
            {
                "ok": report.ok,
                "files": report.files,
                "problems": [p.to_json() for p in report.problems],
            }
        )
    n_bad = len({p.file for p in report.problems})
    if report.ok:
        err_console.print(f"[green]ok[/green]: {len(report.files)} file(s) valid")
    else:
        err_console.print(
            f"[red]{len(report.problems)} problem(s)[/red] in {n_bad} file(s) "
            f"({len(report.files)} checked)"
        )
    finish(0 if report.ok else 1)

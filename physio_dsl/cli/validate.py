"""``physio validate``: check YAML files against the schema and their references."""

from __future__ import annotations

import sys
from pathlib import Path

from ..loader.validate import validate_paths
from .console import finish, print_json, say


def validate(paths: list[Path], json_out: bool) -> None:
    """Validate every YAML file under ``paths``; one line per problem on stderr."""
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
        say(("ok", "green"), f": {len(report.files)} file(s) valid")
    else:
        say(
            (f"{len(report.problems)} problem(s)", "red"),
            f" in {n_bad} file(s) ({len(report.files)} checked)",
        )
    finish(0 if report.ok else 1)

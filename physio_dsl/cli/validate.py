"""``physio validate``: check YAML files against the schema and their references."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from ..loader.validate import ValidationReport, validate_paths
from .console import finish, print_json, say

__all__ = ["report_json", "validate"]


def report_json(report: ValidationReport, strict: bool = False) -> dict[str, Any]:
    """The ``physio validate --json`` document (``physio show`` prints it for a bad plan)."""
    return {
        "ok": report.passes(strict),
        "strict": strict,
        "files": report.files,
        "problems": [p.to_json() for p in report.problems],
        "warnings": [w.to_json() for w in report.warnings],
    }


def validate(paths: list[Path], json_out: bool, strict: bool = False) -> None:
    """Validate every YAML file under ``paths``; one line per problem or warning on stderr
    (in file order); with ``strict`` a warning fails the check as a problem does."""
    report = validate_paths(paths)
    for finding in report.findings():
        print(finding.format(), file=sys.stderr)
    passed = report.passes(strict)
    if json_out:
        print_json(report_json(report, strict))
    n_warn = len(report.warnings)
    warned = f"{n_warn} warning(s)"
    if not report.ok:
        n_bad = len({p.file for p in report.problems})
        also = f"; and {warned}" if n_warn else ""
        say(
            (f"{len(report.problems)} problem(s)", "red"),
            f" in {n_bad} file(s) ({len(report.files)} checked){also}",
        )
    elif not passed:
        n_files = len({w.file for w in report.warnings})
        say(
            (warned, "red"),
            f" in {n_files} file(s) ({len(report.files)} checked); --strict counts warnings "
            "as problems",
        )
    elif n_warn:
        say(("ok", "green"), f": {len(report.files)} file(s) valid, with {warned}")
    else:
        say(("ok", "green"), f": {len(report.files)} file(s) valid")
    finish(0 if passed else 1)

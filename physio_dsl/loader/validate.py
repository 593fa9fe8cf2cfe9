"""Validate files and folders of YAML documents, including their cross-file references."""

from __future__ import annotations

import os
from pathlib import Path

from ..errors import InvalidDocument, Problem
from .bundle import load_plan, load_policy_config
from .documents import display_path, document_kind, validate_source
from .lints import patient_warnings, plan_warnings
from .snapshot import snapshot
from .yaml_source import YAML_SUFFIXES, read_yaml

__all__ = ["ValidationReport", "validate_paths", "collect_yaml_files", "yaml_files_under"]


class ValidationReport:
    """Which files were checked, every problem found and every warning (in file order):
    ``warnings`` are settings of valid files a clinician would not mean (see :mod:`.lints`).

    A plain class, not a dataclass, as the loader's other records on validate's path (why:
    :class:`~.yaml_source.SourceDoc`).
    """

    def __init__(
        self,
        files: list[str] | None = None,
        problems: list[Problem] | None = None,
        warnings: list[Problem] | None = None,
    ) -> None:
        self.files: list[str] = [] if files is None else files
        self.problems: list[Problem] = [] if problems is None else problems
        self.warnings: list[Problem] = [] if warnings is None else warnings

    @property
    def ok(self) -> bool:
        """True when no problem was found (warnings aside)."""
        return not self.problems

    def passes(self, strict: bool) -> bool:
        """True when no problem was found, nor a warning with ``strict``."""
        return self.ok and not (strict and self.warnings)

    def findings(self) -> list[Problem]:
        """Problems and warnings together, in the order of the files checked; a file's own
        in the order they were found (a missing library before the ids it cannot find)."""
        order = {name: i for i, name in enumerate(self.files)}
        both = [*self.problems, *self.warnings]
        return sorted(both, key=lambda p: order.get(p.file, -1))


def collect_yaml_files(paths: list[Path]) -> tuple[list[Path], list[Problem]]:
    """Expand folders (recursively) into their ``.yaml``/``.yml`` files."""
    files: list[Path] = []
    problems: list[Problem] = []
    for path in paths:
        if path.is_dir():
            files.extend(yaml_files_under(path))
        elif path.exists():
            files.append(path)
        else:
            problems.append(Problem(str(path), 1, 1, "-", "file or folder not found"))
    return list(dict.fromkeys(files)), problems


def yaml_files_under(folder: Path) -> list[Path]:
    """The ``.yaml``/``.yml`` files anywhere under ``folder``, sorted, as
    ``folder.rglob("*")`` finds them (linked folders are not entered) but with one
    ``os.scandir`` per folder instead of pathlib's selectors (a quarter of the time)."""
    found: list[Path] = []
    for root, folders, names in os.walk(folder):
        for name in (*folders, *names):
            if name.endswith(YAML_SUFFIXES):
                path = Path(root, name)
                if path.suffix in YAML_SUFFIXES and path.is_file():
                    found.append(path)
    return sorted(found)


def validate_file(path: Path) -> list[Problem]:
    """Every problem of one file: YAML, schema, and its references; for a valid plan, its
    warnings (severity ``warning``)."""
    shown = display_path(path)
    try:
        doc = read_yaml(path, shown)
        kind = document_kind(doc)
        validate_source(doc)
        if kind == "plan":
            bundle = load_plan(path)
            return plan_warnings(bundle.plan, doc)
        if kind == "patient":
            return patient_warnings(doc)
        elif kind == "policy":
            load_policy_config(path)
        elif kind == "course":
            from .course import load_course

            load_course(path)
        elif kind == "sweep":
            from .sweep import load_sweep

            load_sweep(path)
    except InvalidDocument as exc:
        return exc.problems
    return []


def validate_paths(paths: list[Path]) -> ValidationReport:
    """Validate every YAML file under ``paths``; a problem is reported once."""
    files, problems = collect_yaml_files(paths)
    report = ValidationReport(files=[display_path(f) for f in files], problems=problems)
    seen: set[Problem] = set(problems)
    with snapshot():  # the files name one another: read each, search each folder, once
        for path in files:
            for problem in validate_file(path):
                if problem not in seen:
                    seen.add(problem)
                    found = report.warnings if problem.severity == "warning" else report.problems
                    found.append(problem)
    return report

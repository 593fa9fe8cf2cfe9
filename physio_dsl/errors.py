"""Errors and problem reports shared by every part of physio.

A :class:`Problem` is one user-facing complaint about one place in one file; it renders as
``FILE:LINE:COL: LOC: MESSAGE`` so editors and CI logs can jump to it.
"""

from __future__ import annotations

import sys
from typing import NamedTuple

__all__ = ["PhysioError", "Problem", "InvalidDocument", "note", "warn"]


class Problem(NamedTuple):
    """One problem found in a file, with the place it points at (1-based line and column).

    A ``warning`` is a valid file's setting a clinician would not mean (``physio validate``
    exits 0 unless ``--strict``); anything else is an ``error``. A named tuple, not a
    dataclass, as the loader's records (why: :class:`~physio_dsl.loader.yaml_source.SourceDoc`).
    """

    file: str
    line: int
    col: int
    loc: str
    message: str
    severity: str = "error"

    def format(self) -> str:
        """Render as ``FILE:LINE:COL: LOC: MESSAGE`` (LOC is ``-`` for the whole document),
        a warning as ``FILE:LINE:COL: warning: LOC: MESSAGE``."""
        tag = "warning: " if self.severity == "warning" else ""
        return f"{self.file}:{self.line}:{self.col}: {tag}{self.loc or '-'}: {self.message}"

    def to_json(self) -> dict[str, object]:
        """Return a JSON-ready dict with the same fields."""
        return dict(self._asdict())


class PhysioError(Exception):
    """An error caused by the user's input, reported without a traceback."""


class InvalidDocument(PhysioError):
    """Raised when one or more files failed validation."""

    def __init__(self, problems: list[Problem] | None = None) -> None:
        self.problems: list[Problem] = [] if problems is None else problems
        super().__init__(self.problems)

    def __str__(self) -> str:
        return "\n".join(p.format() for p in self.problems)


def note(message: str) -> None:
    """Tell the user what a command is doing while it goes on: one ``physio: MESSAGE`` line
    on stderr (stdout stays the command's output)."""
    print(f"physio: {message}", file=sys.stderr, flush=True)


def warn(message: str) -> None:
    """A note about something that went other than asked (a fallback, a refused cache):
    one ``physio: warning: MESSAGE`` line on stderr."""
    note(f"warning: {message}")

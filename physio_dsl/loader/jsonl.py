"""JSON Lines files read line by line, every broken file or line a positioned problem.

The session logs (``physio sim`` records, ``physio run``'s ``sets.jsonl.gz``, a live
``session.jsonl``) are JSON Lines; :mod:`.session_logs` reads their lines here.
"""

from __future__ import annotations

import gzip
import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from ..errors import InvalidDocument, Problem

__all__ = ["jsonl_objects"]


def _problem(display: str, line: int, message: str, column: int = 1) -> InvalidDocument:
    return InvalidDocument([Problem(display, line, column, "-", message)])


def jsonl_objects(path: Path, display: str) -> Iterator[tuple[int, dict[str, Any]]]:
    """(line number, object) of every non-blank line of ``path`` (gzipped when its name ends
    in ``.gz``), read as it is consumed.

    Raises:
        InvalidDocument: the file cannot be read, or a line is not UTF-8, not JSON (a
            truncated last line said so) or not an object; named ``display``, at its line.
    """
    opener: Any = gzip.open if path.name.endswith(".gz") else open
    n = 0
    try:
        with opener(path, "rb") as fh:
            for n, raw in enumerate(fh, start=1):
                obj = _object(raw, display, n)
                if obj is not None:
                    yield n, obj
    except (OSError, EOFError) as exc:  # EOFError: a cut gzip stream
        why = getattr(exc, "strerror", None) or exc
        raise _problem(display, max(n, 1), f"cannot read: {why}") from None


def _object(raw: bytes, display: str, n: int) -> dict[str, Any] | None:
    """Line ``n``'s object, or None for a blank line."""
    try:
        line = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise _problem(display, n, "not UTF-8 text") from None
    if not line.strip():
        return None
    whole = line.endswith("\n")
    try:
        obj = json.loads(line[:-1] if whole else line)  # columns within the line
    except json.JSONDecodeError as exc:
        why = "" if whole else " (a truncated last line)"
        raise _problem(display, n, f"not valid JSON{why}: {exc.msg}", exc.colno) from None
    if not isinstance(obj, dict):
        raise _problem(display, n, "each line must be a JSON object")
    return obj

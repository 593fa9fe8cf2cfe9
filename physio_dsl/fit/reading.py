"""Reading logged sessions for ``physio fit``: the product's own records or a minimal CSV.

Accepted files:

- ``physio sim`` JSON Lines (``.jsonl``), the ``physio run`` logs ``sets.jsonl.gz``,
  ``sets.csv`` (headers with units in brackets, e.g. ``instructed_reps (reps)``) and
  ``sets.parquet``, and a ``physio serve`` session's ``session.jsonl`` (or its log
  folder): a simulated session's lines are sim records, a live one's hold only what the
  robot counted and heard (``observed_reps``, ``reported_pe``), one session per patient;
- the minimal CSV for data recorded elsewhere, with the header
  ``session, set, exercise, instructed_reps, achieved_reps, pe`` (optional ``goal_reps``,
  and ``patient`` / ``pattern`` labels, which are carried into the output but never used).

From the product's records the fit reads only what a robot could record: the instruction,
the reps it counted (``observed_reps``, else ``achieved_reps``) and the score it heard
(``reported_pe``, null when not asked; else ``pe_score`` where ``pe_asked``). The hidden
``baseline_reps`` is never read.

Every problem names the file, the line (CSV, JSONL) or row (Parquet), the column and what
is wrong, as ``FILE:LINE:COL: COLUMN: MESSAGE``.
"""

from __future__ import annotations

import csv
import io
import math
import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import InvalidDocument, PhysioError, Problem
from ..loader import display_path
from ..loader.jsonl import jsonl_objects

__all__ = ["MINIMAL_COLUMNS", "SetRow", "Session", "read_logs"]

MINIMAL_COLUMNS = ("session", "set", "exercise", "instructed_reps", "achieved_reps", "pe")
PRODUCT_REQUIRED = ("episode", "set", "goal_reps", "instructed_reps")
LIVE_REQUIRED = ("set", "goal_reps", "instructed_reps", "observed_reps", "reported_pe")
_UNIT_SUFFIX = re.compile(r"\s*\([^()]*\)\s*$")
MAX_PROBLEMS = 20


@dataclass(frozen=True)
class SetRow:
    """One logged set: what the robot asked, counted and heard."""

    set: int
    goal: int
    instructed: int
    achieved: int
    pe: float | None  # None: not asked or not understood


@dataclass
class Session:
    """One logged session: its sets in set order and where it came from."""

    key: str
    file: str
    sets: list[SetRow] = field(default_factory=list)
    recorded_patient: str | None = None
    recorded_pattern: str | None = None
    first_line: int = 1

    @property
    def n_sets(self) -> int:
        """Number of sets of the session (the last set number logged)."""
        return max(s.set for s in self.sets)


class _Row:
    """A row of a file under reading, with the place it came from."""

    def __init__(self, file: str, line: int, values: dict[str, Any], cols: dict[str, int]):
        self.file, self.line, self.values, self.cols = file, line, values, cols

    def problem(self, column: str, message: str) -> Problem:
        return Problem(self.file, self.line, self.cols.get(column, 1), column, message)


def _clean_header(name: str) -> str:
    return _UNIT_SUFFIX.sub("", name.lstrip("\ufeff")).strip()


def _csv_rows(path: Path, display: str) -> Iterator[_Row]:
    try:
        text = path.read_bytes().decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InvalidDocument(
            [Problem(display, 1, 1, "-", f"not a UTF-8 text file ({exc.reason})")]
        ) from None
    reader = csv.reader(io.StringIO(text, newline=""))
    try:
        header = next(reader)
    except StopIteration:
        raise InvalidDocument([Problem(display, 1, 1, "-", "the file is empty")]) from None
    except csv.Error as exc:
        raise InvalidDocument([Problem(display, 1, 1, "-", f"not a CSV file: {exc}")]) from None
    names = [_clean_header(h) for h in header]
    cols = {n: i + 1 for i, n in enumerate(names)}
    while True:
        try:
            cells = next(reader)
        except StopIteration:
            return
        except csv.Error as exc:
            raise InvalidDocument(
                [Problem(display, reader.line_num, 1, "-", f"not a CSV row: {exc}")]
            ) from None
        if not any(c.strip() for c in cells):
            continue
        if len(cells) != len(names):
            raise InvalidDocument(
                [
                    Problem(
                        display,
                        reader.line_num,
                        1,
                        "-",
                        f"{len(cells)} cells where the header has {len(names)} columns",
                    )
                ]
            )
        values: dict[str, Any] = {
            n: (c if c.strip() != "" else None) for n, c in zip(names, cells, strict=True)
        }
        yield _Row(display, reader.line_num, values, cols)


def _jsonl_rows(path: Path, display: str) -> Iterator[_Row]:
    for n, obj in jsonl_objects(path, display):
        yield _Row(display, n, obj, {})


def _parquet_rows(path: Path, display: str) -> Iterator[_Row]:
    try:
        import pyarrow.parquet as pq
    except ImportError:
        raise PhysioError(
            f"{display}: reading Parquet needs pyarrow: pip install 'physio-dsl[report]'"
        ) from None
    try:
        table = pq.read_table(path)
    except Exception as exc:  # pyarrow raises several kinds for a broken file
        raise InvalidDocument([Problem(display, 1, 1, "-", f"not a Parquet file: {exc}")]) from None
    names = [_clean_header(n) for n in table.column_names]
    cols = {n: i + 1 for i, n in enumerate(names)}
    data = {n: table.column(i).to_pylist() for i, n in enumerate(names)}
    for r in range(table.num_rows):
        yield _Row(display, r + 1, {n: data[n][r] for n in names}, cols)


def _rows(path: Path, display: str) -> Iterator[_Row]:
    name = path.name.lower()
    if name.endswith(".parquet"):
        return _parquet_rows(path, display)
    if name.endswith((".jsonl", ".jsonl.gz", ".json", ".ndjson", ".gz")):
        return _jsonl_rows(path, display)
    if name.endswith(".csv"):
        return _csv_rows(path, display)
    raise InvalidDocument(
        [
            Problem(
                display,
                1,
                1,
                "-",
                "unknown log format: expected .jsonl, .jsonl.gz, .csv or .parquet",
            )
        ]
    )


def _number(row: _Row, column: str, *, integer: bool, required: bool = True) -> float | None:
    value = row.values.get(column)
    if value is None or (isinstance(value, float) and math.isnan(value)):
        if required:
            raise InvalidDocument([row.problem(column, "empty cell: a value is needed")])
        return None
    if isinstance(value, bool):
        raise InvalidDocument([row.problem(column, f"expected a number, got {value!r}")])
    if isinstance(value, str):
        try:
            num = float(value.strip())
        except ValueError:
            raise InvalidDocument(
                [row.problem(column, f"expected a number, got {value.strip()!r}")]
            ) from None
    elif isinstance(value, int | float):
        num = float(value)
    else:
        raise InvalidDocument([row.problem(column, f"expected a number, got {value!r}")])
    if not math.isfinite(num):
        raise InvalidDocument([row.problem(column, f"expected a finite number, got {value!r}")])
    if integer:
        if num != int(num):
            raise InvalidDocument([row.problem(column, f"expected a whole number, got {value!r}")])
        if num < 0:
            raise InvalidDocument([row.problem(column, f"must not be negative, got {value!r}")])
    return num


def _text(row: _Row, column: str) -> str | None:
    value = row.values.get(column)
    return None if value is None else str(value)


def _pe(row: _Row, column: str) -> float | None:
    pe = _number(row, column, integer=False, required=False)
    if pe is not None and not 0.0 <= pe <= 10.0:
        raise InvalidDocument(
            [row.problem(column, f"perceived exertion {pe:g} is outside the Borg CR10 scale 0-10")]
        )
    return pe


def _missing(row: _Row, needed: tuple[str, ...], what: str) -> None:
    missing = [c for c in needed if c not in row.values]
    if missing:
        raise InvalidDocument(
            [
                Problem(
                    row.file,
                    row.line,
                    1,
                    missing[0],
                    f"missing column(s) {', '.join(missing)} ({what})",
                )
            ]
        )


def _read_file(path: Path, sessions: dict[str, Session]) -> int:
    if path.is_dir() and (path / "session.jsonl").is_file():  # a physio serve --log folder
        path = path / "session.jsonl"
    display = display_path(path)
    if not path.is_file():
        raise InvalidDocument([Problem(display, 1, 1, "-", "no such file")])
    n = 0
    kind = ""
    for row in _rows(path, display):
        if not kind:
            if "patient_id" in row.values and "episode" not in row.values:
                kind = "live"
                _missing(row, LIVE_REQUIRED, "a live session's record (physio serve)")
            elif "session" in row.values and "episode" not in row.values:
                kind = "minimal"
                _missing(row, MINIMAL_COLUMNS, "the minimal CSV: " + ", ".join(MINIMAL_COLUMNS))
            elif "episode" in row.values:
                kind = "product"
                needed = PRODUCT_REQUIRED + (
                    ("observed_reps",) if "achieved_reps" not in row.values else ()
                )
                _missing(row, needed, "a physio sim / run record")
                if "reported_pe" not in row.values and "pe_score" not in row.values:
                    _missing(row, ("reported_pe",), "a physio sim / run record")
            else:
                raise InvalidDocument(
                    [
                        Problem(
                            display,
                            row.line,
                            1,
                            "session",
                            "missing column 'session' (the minimal CSV: "
                            + ", ".join(MINIMAL_COLUMNS)
                            + ") or 'episode' (a physio sim / run record)",
                        )
                    ]
                )
        set_no = _number(row, "set", integer=True)
        assert set_no is not None
        if set_no < 1:
            raise InvalidDocument([row.problem("set", "set numbers start at 1")])
        instructed = _number(row, "instructed_reps", integer=True)
        assert instructed is not None
        if kind == "minimal":
            key = f"{display}#{_text(row, 'session') or ''}"
            if row.values.get("session") is None:
                raise InvalidDocument(
                    [row.problem("session", "empty cell: a session id is needed")]
                )
            if row.values.get("exercise") is None:
                raise InvalidDocument(
                    [row.problem("exercise", "empty cell: an exercise is needed")]
                )
            achieved = _number(row, "achieved_reps", integer=True)
            pe = _pe(row, "pe")
            goal_cell = (
                _number(row, "goal_reps", integer=True) if "goal_reps" in row.values else None
            )
            goal: float | None = goal_cell if goal_cell is not None else instructed
        elif kind == "live":  # what the robot counted and heard: all a live log holds
            key = f"{display}#{_text(row, 'patient_id') or ''}"
            achieved = _number(row, "observed_reps", integer=True)
            pe = _pe(row, "reported_pe")
            goal = _number(row, "goal_reps", integer=True)
        else:
            episode = _number(row, "episode", integer=True)
            policy = _text(row, "policy")
            key = f"{display}#{policy + ':' if policy else ''}{int(episode or 0)}"
            reps_col = "observed_reps" if "observed_reps" in row.values else "achieved_reps"
            achieved = _number(row, reps_col, integer=True)
            if "reported_pe" in row.values:
                pe = _pe(row, "reported_pe")
            else:
                pe = _pe(row, "pe_score")
                if "pe_asked" in row.values and str(row.values["pe_asked"]).lower() in (
                    "false",
                    "0",
                ):
                    pe = None
            goal = _number(row, "goal_reps", integer=True)
        assert achieved is not None and goal is not None
        session = sessions.get(key)
        if session is None:
            session = sessions[key] = Session(key=key, file=display, first_line=row.line)
            session.recorded_patient = _text(row, "patient") or _text(row, "patient_id")
            session.recorded_pattern = _text(row, "pattern")
        if any(s.set == set_no for s in session.sets):
            raise InvalidDocument(
                [row.problem("set", f"set {int(set_no)} of session {key} appears twice")]
            )
        n += 1
        if instructed == 0:
            continue  # a set skipped by a safety rule: nothing was played
        session.sets.append(SetRow(int(set_no), int(goal), int(instructed), int(achieved), pe))
    if n == 0:
        raise InvalidDocument([Problem(display, 1, 1, "-", "no sets in the file")])
    return n


def read_logs(paths: list[Path]) -> list[Session]:
    """Every session of ``paths`` (sets in set order); a bad file raises InvalidDocument."""
    sessions: dict[str, Session] = {}
    for path in paths:
        _read_file(path, sessions)
    out = [s for s in sessions.values() if s.sets]
    for s in out:
        s.sets.sort(key=lambda r: r.set)
    return out

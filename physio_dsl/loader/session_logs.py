"""Reading session logs: the one reader of every log format, for ``physio fit`` and ``physio
progress`` alike.

Accepted inputs, each recognised by its content (a file's name decides only between CSV,
Parquet and JSON Lines):

- ``physio sim`` JSON Lines and the ``physio run`` logs ``sets.jsonl.gz``, ``sets.csv``
  (headers with units in brackets, e.g. ``instructed_reps (reps)``) and ``sets.parquet``:
  records with an ``episode``; each episode of each policy is one session of its ``patient``
  (the profile id), undated;
- a ``physio serve`` log folder (``session.json`` + ``session.jsonl``, and ``events.jsonl``
  when present), its ``session.jsonl`` or its ``session.json``: lines with a ``patient_id``
  and no ``episode``, one session per patient id, dated by the header's ``created`` time
  (else the first set's ``started_at``). A live line holds only what the robot instructed,
  counted and heard; a line of ``--simulate`` is a sim record as well, read the same way;
- a ``physio course --sets`` report folder (``sessions.csv`` + ``sets.jsonl``): course ``c``
  is patient ``<course name>/<c>``; ``sessions.csv`` has every scheduled session, attended
  or missed, so the course's schedule comes with it;
- the minimal CSV for data recorded elsewhere, with the header ``session, set, exercise,
  instructed_reps, achieved_reps, pe`` (optional ``goal_reps``, ``block``, ``patient`` and
  ``pattern``).

What is read of a set is what a robot could record: where it is in the plan (set, block,
exercise, goal), the reps instructed (0: skipped by a safety rule) and counted
(``observed_reps``, else ``achieved_reps``), the score heard (``reported_pe``, null when not
asked; else ``pe_score`` where ``pe_asked``; the minimal CSV's ``pe``), the safety rule
(``shield``), the pain heard and the range of motion (``rom``, degrees) where the line has
them. Nothing the patient model made up (baseline, true PE, reward) is read. What each
command needs beyond that (:class:`Needs`) is checked as it is read.

Every problem names the file, the line (CSV, JSONL) or row (Parquet), the column and what
is wrong, as ``FILE:LINE:COL: COLUMN: MESSAGE``.
"""

from __future__ import annotations

import csv
import datetime as dt
import io
import itertools
import json
import math
import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import InvalidDocument, PhysioError, Problem
from ..schema.borg import on_borg_scale
from ..schema.safety import PAIN_LEVELS
from .documents import display_path
from .jsonl import jsonl_objects

__all__ = [
    "MINIMAL_COLUMNS",
    "LoggedSet",
    "LoggedSession",
    "Needs",
    "ScheduledSession",
    "SessionLogs",
    "log_file",
    "read_session_logs",
]

# A live session's folder, as physio serve writes it (runtime/journal.py) and this reads it.
LIVE_HEADER = "session.json"
LIVE_LOG = "session.jsonl"
LIVE_EVENTS = "events.jsonl"
LIVE_FORMAT = "physio-session/2"
COURSE_SESSIONS = "sessions.csv"
COURSE_SETS = "sets.jsonl"
COURSE_COLUMNS = ("course", "session", "day", "attended")
MINIMAL_COLUMNS = ("session", "set", "exercise", "instructed_reps", "achieved_reps", "pe")
_UNIT_SUFFIX = re.compile(r"\s*\([^()]*\)\s*$")
_JSONL_NAMES = (".jsonl", ".jsonl.gz", ".json", ".ndjson", ".gz")


@dataclass(frozen=True)
class Needs:
    """What a command needs of the logs beyond each set's number, goal, instruction and count.

    A set or session without what is needed is refused, naming the file, line and column.
    """

    where: bool = False  # each set's block and exercise (where it is in the plan)
    pe: bool = False  # a column of the score heard on every set (its cells may be empty)
    patient: bool = False  # each session's patient
    header: bool = False  # a live log's header (date, patient) and events (a quit)
    by: str = "this command"  # who needs it, for the messages: "physio progress"


@dataclass(frozen=True)
class LoggedSet:
    """One logged set: where it is in the plan, what was instructed, counted and heard."""

    set: int
    block: int  # 0: the log does not say (a minimal CSV without the column)
    exercise: str  # "": the log does not say
    goal: int
    instructed: int  # 0: skipped by a safety rule
    counted: int
    pe: float | None  # None: not asked, or not understood
    rom: float | None  # degrees; None: not logged
    shield: str | None
    pain: str | None  # "mentioned" or "strong"; None: none heard
    body_part: str | None
    line: int

    @property
    def skipped(self) -> bool:
        """Whether a safety rule skipped the set (nothing was played)."""
        return self.instructed == 0


@dataclass
class LoggedSession:
    """One logged session, its sets in set order and where it was read from."""

    key: str  # unique among the logs read: FILE#<what names the session in it>
    file: str
    origin: str  # "live", "simulated", "course" or "recorded" (a minimal CSV)
    label: str
    patient: str | None  # None: the log names none (a minimal CSV without patient)
    pattern: str | None = None  # the daily pattern a simulated record names
    first_line: int = 1
    date: dt.date | None = None
    day: int | None = None  # a course's day number (0: its first Monday)
    order: tuple[Any, ...] = ()
    sets: list[LoggedSet] = field(default_factory=list)
    quit_early: bool = False  # a live session that was quit before its last set


@dataclass(frozen=True)
class ScheduledSession:
    """One session a course's schedule declares: attended or missed."""

    patient: str
    day: int
    attended: bool
    session: int  # 1-based number in the schedule


@dataclass
class SessionLogs:
    """Everything read: the sessions in reading order, and the schedules that came with them."""

    sessions: list[LoggedSession] = field(default_factory=list)
    schedules: dict[str, list[ScheduledSession]] = field(default_factory=dict)
    files: list[str] = field(default_factory=list)

    def by_patient(self) -> dict[str, list[LoggedSession]]:
        """The sessions of each patient named, in time order."""
        out: dict[str, list[LoggedSession]] = {}
        for s in self.sessions:
            if s.patient is not None:
                out.setdefault(s.patient, []).append(s)
        for sessions in out.values():
            sessions.sort(key=lambda s: s.order)
        return out


class _Row:
    """A row of a file under reading, with the place it came from."""

    def __init__(self, file: str, line: int, values: dict[str, Any], cols: dict[str, int]):
        self.file, self.line, self.values, self.cols = file, line, values, cols

    def problem(self, column: str, message: str) -> InvalidDocument:
        return InvalidDocument(
            [Problem(self.file, self.line, self.cols.get(column, 1), column, message)]
        )


def _problem(file: str, line: int, column: str, message: str) -> InvalidDocument:
    return InvalidDocument([Problem(file, line, 1, column, message)])


# --- rows of a CSV, Parquet or JSON Lines file ---------------------------------------------


def _clean_header(name: str) -> str:
    return _UNIT_SUFFIX.sub("", name.lstrip("\ufeff")).strip()


def _csv_rows(path: Path, display: str) -> Iterator[_Row]:
    try:
        text = path.read_bytes().decode("utf-8-sig")
    except OSError as exc:
        raise _problem(display, 1, "-", f"cannot read the file: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise _problem(display, 1, "-", f"not a UTF-8 text file ({exc.reason})") from None
    reader = csv.reader(io.StringIO(text, newline=""))
    try:
        header = next(reader)
    except StopIteration:
        raise _problem(display, 1, "-", "the file is empty") from None
    except csv.Error as exc:
        raise _problem(display, 1, "-", f"not a CSV file: {exc}") from None
    names = [_clean_header(h) for h in header]
    cols = {n: i + 1 for i, n in enumerate(names)}
    while True:
        try:
            cells = next(reader)
        except StopIteration:
            return
        except csv.Error as exc:
            raise _problem(display, reader.line_num, "-", f"not a CSV row: {exc}") from None
        if not any(c.strip() for c in cells):
            continue
        if len(cells) != len(names):
            raise _problem(
                display,
                reader.line_num,
                "-",
                f"{len(cells)} cells where the header has {len(names)} columns",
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
        raise _problem(display, 1, "-", f"not a Parquet file: {exc}") from None
    names = [_clean_header(n) for n in table.column_names]
    cols = {n: i + 1 for i, n in enumerate(names)}
    data = {n: table.column(i).to_pylist() for i, n in enumerate(names)}
    for r in range(table.num_rows):
        yield _Row(display, r + 1, {n: data[n][r] for n in names}, cols)


def _starts_as_jsonl(path: Path) -> bool:
    """Whether the first non-blank line of a file of another name is a JSON object."""
    try:
        with path.open("rb") as fh:
            for raw in fh:
                if raw.strip():
                    return isinstance(json.loads(raw.decode("utf-8")), dict)
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        return False
    return False


def _rows(path: Path, display: str) -> Iterator[_Row]:
    name = path.name.lower()
    if name.endswith(".parquet"):
        return _parquet_rows(path, display)
    if name.endswith(".csv"):
        return _csv_rows(path, display)
    if name.endswith(_JSONL_NAMES) or _starts_as_jsonl(path):
        return _jsonl_rows(path, display)
    raise _problem(
        display, 1, "-", "unknown log format: expected .jsonl, .jsonl.gz, .csv or .parquet"
    )


# --- cells -----------------------------------------------------------------------------------


def _number(
    row: _Row, column: str, *, whole: bool, required: bool = True, expected: str = "a number"
) -> float | None:
    value = row.values.get(column)
    if value is None or (isinstance(value, float) and math.isnan(value)):
        if required:
            raise row.problem(column, "empty cell: a value is needed")
        return None
    if isinstance(value, bool):
        raise row.problem(column, f"expected {expected}, got {value!r}")
    if isinstance(value, str):
        try:
            num = float(value.strip())
        except ValueError:
            raise row.problem(column, f"expected {expected}, got {value.strip()!r}") from None
    elif isinstance(value, int | float):
        num = float(value)
    else:
        raise row.problem(column, f"expected {expected}, got {value!r}")
    if not math.isfinite(num):
        raise row.problem(column, f"expected a finite number, got {value!r}")
    if whole:
        if num != int(num):
            raise row.problem(column, f"expected a whole number, got {value!r}")
        if num < 0:
            raise row.problem(column, f"must not be negative, got {value!r}")
    return num


def _whole(row: _Row, column: str) -> int:
    value = _number(row, column, whole=True)
    assert value is not None
    return int(value)


def _text(row: _Row, column: str) -> str | None:
    value = row.values.get(column)
    return None if value is None or value == "" else str(value)


def _pe(row: _Row, column: str) -> float | None:
    pe = _number(row, column, whole=False, required=False)
    if pe is not None and not on_borg_scale(pe):
        # The minimal CSV's terse column is said in full.
        what = "perceived exertion " if column == "pe" else ""
        scale = "the Borg CR10 scale" if column == "pe" else "the CR10 scale"
        raise row.problem(column, f"{what}{pe:g} is outside {scale} 0-10")
    return pe


def _rom(row: _Row) -> float | None:
    """The set's range of motion in degrees (the ``rom`` column), where the row logs one."""
    return _number(row, "rom", whole=False, required=False, expected="degrees (a number)")


def _heard(row: _Row, kind: str) -> float | None:
    """The score the robot heard: ``reported_pe``, else ``pe_score`` where it asked."""
    if kind == "minimal":
        return _pe(row, "pe")
    if "reported_pe" in row.values:
        return _pe(row, "reported_pe")
    if "pe_score" not in row.values:
        return None
    pe = _pe(row, "pe_score")
    asked = row.values.get("pe_asked")
    return None if asked is not None and str(asked).lower() in ("false", "0") else pe


# --- one set ---------------------------------------------------------------------------------

_WHAT = {
    "product": "a physio sim / run record",
    "live": "a live session's record (physio serve)",
    "minimal": "the minimal CSV: " + ", ".join(MINIMAL_COLUMNS),
    "course": "a course's set record (physio course --sets)",
}


def _kind(row: _Row) -> str:
    """The row's format, from its columns; a row of none is refused."""
    if "episode" in row.values:
        return "product"
    if "patient_id" in row.values:
        return "live"
    if "session" in row.values:
        return "minimal"
    if row.cols:  # a table (CSV, Parquet): the minimal CSV or a physio run log
        raise row.problem(
            "session",
            "missing column 'session' (the minimal CSV: "
            + ", ".join(MINIMAL_COLUMNS)
            + ") or 'episode' (a physio sim / run record)",
        )
    raise row.problem(
        "-",
        "unknown log format: expected a physio serve session.jsonl (patient_id), a physio "
        "sim record (episode) or a physio course report folder",
    )


def _counted_column(kind: str, values: dict[str, Any]) -> str:
    """The column of the reps counted: ``observed_reps``; the minimal CSV's, or an older
    record's without it, ``achieved_reps`` (what was achieved stands for what was counted)."""
    if kind == "minimal" or ("observed_reps" not in values and "achieved_reps" in values):
        return "achieved_reps"
    return "observed_reps"


def _require(row: _Row, kind: str, needs: Needs) -> None:
    """Refuse ``row`` when it lacks a column its format or the reader needs."""
    v = row.values
    pe = "pe" if kind == "minimal" else "reported_pe"
    has_pe = pe in v or (kind != "minimal" and "pe_score" in v)
    own = [  # what the format itself has, in its order
        *(("episode",) if kind == "product" else ()),
        *(("session",) if kind == "minimal" else ()),
        "set",
        *(("exercise",) if kind == "minimal" else ()),
        *(("goal_reps",) if kind != "minimal" else ()),
        "instructed_reps",
        _counted_column(kind, v),
        *((pe,) if kind == "minimal" and not has_pe else ()),
    ]
    extra = [  # what the reader needs beyond it
        *(("block",) if needs.where else ()),
        *(("exercise",) if needs.where and kind != "minimal" else ()),
        *((pe,) if needs.pe and kind != "minimal" and not has_pe else ()),
    ]
    order = ("episode", "session", "set", "block", "exercise", "goal_reps", "instructed_reps")
    needed = sorted(own + extra, key=lambda c: order.index(c) if c in order else len(order))
    missing = [c for c in needed if c not in v]
    if missing:
        also = [c for c in missing if c in extra]
        why = f"; {needs.by} also needs {', '.join(also)}" if also else ""
        raise row.problem(
            missing[0], f"missing column(s) {', '.join(missing)} ({_WHAT[kind]}{why})"
        )


def _set(row: _Row, kind: str, needs: Needs) -> LoggedSet:
    _require(row, kind, needs)
    set_no = _whole(row, "set")
    if set_no < 1:
        raise row.problem("set", "set numbers start at 1")
    block = _number(row, "block", whole=True, required=needs.where)
    if block is not None and block < 1:
        raise row.problem("block", "block numbers start at 1")
    instructed = _whole(row, "instructed_reps")
    exercise = row.values.get("exercise")
    if "exercise" in row.values and (not isinstance(exercise, str) or not exercise.strip()):
        raise row.problem("exercise", f"expected an exercise name, got {exercise!r}")
    goal = _number(row, "goal_reps", whole=True, required=kind != "minimal")
    pain = _text(row, "pain")
    if pain is not None and pain not in PAIN_LEVELS:
        raise row.problem("pain", f"expected none, mentioned or strong, got {pain!r}")
    return LoggedSet(
        set=set_no,
        block=int(block or 0),
        exercise=exercise or "",
        goal=int(goal) if goal is not None else instructed,  # the minimal CSV's default
        instructed=instructed,
        counted=_whole(row, _counted_column(kind, row.values)),
        pe=_heard(row, kind),
        rom=_rom(row),
        shield=_text(row, "shield"),
        pain=None if pain in (None, "none") else pain,
        body_part=_text(row, "body_part"),
        line=row.line,
    )


def _add_set(session: LoggedSession, entry: LoggedSet, row: _Row) -> None:
    if any(s.set == entry.set for s in session.sets):
        raise row.problem("set", f"set {entry.set} of session {session.key} appears twice")
    session.sets.append(entry)


# --- files and folders -----------------------------------------------------------------------


def _header(folder: Path) -> dict[str, Any]:
    path = folder / LIVE_HEADER
    display = display_path(path)
    try:
        header = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise _problem(display, 1, "-", f"not a session header: {exc}") from None
    if not isinstance(header, dict) or header.get("format") != LIVE_FORMAT:
        got = header.get("format") if isinstance(header, dict) else None
        raise _problem(
            display, 1, "format", f"unknown session log format {got!r} (expected {LIVE_FORMAT})"
        )
    return header


def _date(text: Any) -> dt.date | None:
    if not isinstance(text, str):
        return None
    try:
        return dt.datetime.fromisoformat(text.replace("Z", "+00:00")).date()
    except ValueError:
        return None


def _quit_early(folder: Path) -> bool:
    """Whether the live session's events record an applied ``quit`` (a quit after the
    session ended is refused, so an applied one ended it early)."""
    path = folder / LIVE_EVENTS
    if not path.is_file():
        return False
    return any(
        obj.get("type") == "quit" and obj.get("outcome") == "applied"
        for _, obj in jsonl_objects(path, display_path(path))
    )


def _read_live(
    log: Path,
    folder: Path | None,
    first: _Row | None,
    rows: Iterator[_Row],
    needs: Needs,
    out: SessionLogs,
) -> None:
    """A live log's sessions (``first`` and the ``rows`` after it), one per patient id; with
    ``needs.header`` the header's date and patient, and the events' quit (a line of another
    patient is then refused)."""
    display = display_path(log)
    header = _header(folder) if needs.header and folder is not None else {}
    if first is None and not header:
        raise _problem(display, 1, "-", "no sets in the log")
    values = first.values if first is not None else {}
    date = _date(header.get("created")) or _date(values.get("started_at"))
    quit_early = needs.header and folder is not None and _quit_early(folder)
    name = folder.name if folder is not None else log.name
    sessions: dict[str, LoggedSession] = {}

    def session_of(patient: str, line: int) -> LoggedSession:
        session = sessions.get(patient)
        if session is None:
            session = sessions[patient] = LoggedSession(
                key=f"{display}#{patient}",
                file=display,
                origin="live",
                label=date.isoformat() if date else name,
                patient=patient,
                first_line=line,
                date=date,
                order=(date or dt.date.max, 0, str(header.get("created") or "") + display, 0),
                quit_early=quit_early,
            )
            out.sessions.append(session)
        return session

    own = header.get("patient_id")
    if first is None:  # a session quit (or cut off) before its first set: a header, no line
        if not isinstance(own, str) or not own:
            raise _problem(display, 1, "patient_id", "no patient id in the log")
        session_of(own, 1)
        return
    default = own or values.get("patient_id")  # a line without its own: the session's
    for row in itertools.chain([first], rows):
        entry = _set(row, "live", needs)
        patient = _text(row, "patient_id") or default
        if not isinstance(patient, str):
            raise row.problem("patient_id", "no patient id in the log")
        if own and patient != own:
            raise row.problem("patient_id", f"patient {patient!r}, not {own!r} (the header's)")
        _add_set(session_of(patient, row.line), entry, row)


def _read_records(first: _Row, rows: Iterator[_Row], needs: Needs, out: SessionLogs) -> None:
    """Simulated records (an ``episode`` each) or the minimal CSV (a ``session`` each):
    ``first`` and the ``rows`` after it."""
    sessions: dict[str, LoggedSession] = {}
    kind = _kind(first)
    for row in itertools.chain([first], rows):
        entry = _set(row, kind, needs)
        if kind == "minimal":
            name = _text(row, "session")
            if name is None:
                raise row.problem("session", "empty cell: a session id is needed")
            label, origin = f"session {name}", "recorded"
            order: tuple[Any, ...] = (dt.date.max, 1, row.file, len(sessions))
        else:
            episode = _whole(row, "episode")
            policy = _text(row, "policy")
            name = f"{policy + ':' if policy else ''}{episode}"
            label = f"episode {episode}" + (f" ({policy})" if policy else "")
            origin, order = "simulated", (dt.date.max, 1, f"{row.file}#{policy or ''}", episode)
        key = f"{row.file}#{name}"
        session = sessions.get(key)
        if session is None:
            patient = _text(row, "patient") or _text(row, "patient_id")
            if needs.patient and patient is None:
                if "patient" not in row.values and "patient_id" not in row.values:
                    raise row.problem(
                        "patient",
                        f"missing column 'patient' ({needs.by} needs each session's patient)",
                    )
                column = "patient_id" if "patient_id" in row.values else "patient"
                raise row.problem(column, f"expected a patient id, got {patient!r}")
            session = sessions[key] = LoggedSession(
                key=key,
                file=row.file,
                origin=origin,
                label=label,
                patient=patient,
                pattern=_text(row, "pattern"),
                first_line=row.line,
                order=order,
            )
            out.sessions.append(session)
        _add_set(session, entry, row)


def _read_course(folder: Path, needs: Needs, out: SessionLogs) -> None:
    sessions_csv = folder / COURSE_SESSIONS
    sets_path = folder / COURSE_SETS
    display = display_path(sets_path)
    if not sets_path.is_file():
        raise _problem(
            display, 1, "-", "no such file: write the course's sets with physio course --sets"
        )
    name = folder.name
    summary_path = folder / "summary.json"
    if summary_path.is_file():
        try:
            name = str(json.loads(summary_path.read_text(encoding="utf-8")).get("course", name))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError, AttributeError) as exc:
            raise _problem(
                display_path(summary_path), 1, "-", f"not a course summary: {exc}"
            ) from None
    by_key: dict[tuple[int, int], LoggedSession] = {}
    for i, row in enumerate(_csv_rows(sessions_csv, display_path(sessions_csv))):
        missing = [c for c in COURSE_COLUMNS if c not in row.cols] if i == 0 else []
        if missing:  # the header, seen with the first row (every row shares its columns)
            raise _problem(row.file, 1, missing[0], f"missing column(s) {', '.join(missing)}")
        course, number, day = (_whole(row, c) for c in ("course", "session", "day"))
        attended = row.values["attended"]
        if attended not in ("True", "False"):
            raise row.problem("attended", f"expected True or False, got {attended!r}")
        patient = f"{name}/{course}"
        out.schedules.setdefault(patient, []).append(
            ScheduledSession(patient, day, attended == "True", number)
        )
        if attended == "True":
            by_key[(course, number)] = LoggedSession(
                key=f"{display}#{course}:{number}",
                file=display,
                origin="course",
                label=f"session {number} (day {day})",
                patient=patient,
                day=day,
                order=(dt.date.max, 2, "", number),
            )
    for row in _jsonl_rows(sets_path, display):
        missing = [c for c in ("course", "session") if c not in row.values]
        if missing:
            raise row.problem(missing[0], "missing column (a course's set record)")
        key = (_whole(row, "course"), _whole(row, "session"))
        session = by_key.get(key)
        if session is None:
            raise row.problem(
                "session",
                f"course {key[0]} session {key[1]} is not an attended session of {COURSE_SESSIONS}",
            )
        entry = _set(row, "course", needs)
        if not session.sets:
            session.first_line, session.pattern = row.line, _text(row, "pattern")
        _add_set(session, entry, row)
    out.sessions.extend(by_key.values())


def _is_live_folder(path: Path) -> bool:
    """Whether the folder ``path`` is a physio serve session's (its log or its header)."""
    return (path / LIVE_LOG).is_file() or (path / LIVE_HEADER).is_file()


def log_file(path: Path) -> Path:
    """The file of an input that holds its sets: a live folder's (or header's)
    ``session.jsonl``, a course folder's ``sets.jsonl``, else the input itself."""
    if path.is_dir():
        if _is_live_folder(path):
            return path / LIVE_LOG
        if (path / COURSE_SESSIONS).is_file():
            return path / COURSE_SETS
    elif path.name == LIVE_HEADER:
        return path.parent / LIVE_LOG
    return path


def _read_one(path: Path, needs: Needs, out: SessionLogs) -> None:
    display = display_path(path)
    if path.is_dir():
        if _is_live_folder(path):
            log = path / LIVE_LOG
            rows = _jsonl_rows(log, display_path(log)) if log.is_file() else iter(())
            return _read_live(log, path, next(rows, None), rows, needs, out)
        if (path / COURSE_SESSIONS).is_file():
            return _read_course(path, needs, out)
        raise _problem(
            display,
            1,
            "-",
            f"not a session log folder: no {LIVE_LOG} (physio serve) or {COURSE_SESSIONS} "
            "(physio course)",
        )
    if not path.is_file():
        raise _problem(display, 1, "-", "no such file or folder")
    if path.name == LIVE_HEADER:
        return _read_one(path.parent, needs, out)
    rows = _rows(path, display)
    first = next(rows, None)  # the rest is read as it is consumed
    if first is None:
        raise _problem(display, 1, "-", "no sets in the file")
    if _kind(first) == "live":
        folder = path.parent if (path.parent / LIVE_HEADER).is_file() else None
        return _read_live(path, folder, first, rows, needs, out)
    return _read_records(first, rows, needs, out)


def read_session_logs(paths: list[Path], needs: Needs) -> SessionLogs:
    """Every session of ``paths`` (files or folders), its sets in set order, a log named
    twice read once; a bad input, or one without what ``needs`` asks, raises
    :class:`InvalidDocument` naming the file, line and column."""
    out = SessionLogs()
    seen: set[Path] = set()
    for path in paths:
        log = log_file(path).resolve()
        if log in seen:  # a log named twice (its folder and its file) counts once
            continue
        seen.add(log)
        _read_one(path, needs, out)
        out.files.append(display_path(path))
    for s in out.sessions:
        s.sets.sort(key=lambda r: r.set)
    for sched in out.schedules.values():
        sched.sort(key=lambda s: s.session)
    return out

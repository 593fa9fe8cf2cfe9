"""Reading session logs for ``physio progress``: live, simulated and course logs, per patient.

Accepted inputs, each recognised by its content (not its name):

- a ``physio serve`` log folder (``session.json`` + ``session.jsonl``, and ``events.jsonl``
  when present) or its ``session.jsonl``: one session of the header's ``patient_id``, dated
  by the header's ``created`` time (else the first set's ``started_at``). A live line holds
  only what the robot instructed, counted and heard; a line of ``--simulate`` is a sim
  record as well, and is read the same way;
- a ``physio sim --out X.jsonl`` file: every ``episode`` is one session of its ``patient``
  (the profile id), undated, in episode order;
- a ``physio course --sets`` report folder (``sessions.csv`` + ``sets.jsonl``): course ``c``
  is patient ``<course name>/<c>``; ``sessions.csv`` has every scheduled session, attended
  or missed, so the course's schedule comes with it.

What is read of a set: where it is in the plan (set, block, exercise, goal), the reps
instructed (0: skipped by a safety rule) and counted, the score heard, the safety rule
(``shield``), the pain heard, and the range of motion where the line has one (``rom``, in
degrees; empty or absent: none measured). Nothing the patient
model made up (baseline, true PE, reward) is read. Every problem names the file and line.
"""

from __future__ import annotations

import csv
import datetime as dt
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import InvalidDocument, Problem
from ..loader import display_path
from ..loader.jsonl import jsonl_objects

__all__ = [
    "LoggedSet",
    "LoggedSession",
    "ScheduledSession",
    "ProgressLogs",
    "read_progress_logs",
]

LIVE_HEADER = "session.json"
LIVE_LOG = "session.jsonl"
LIVE_EVENTS = "events.jsonl"
LIVE_FORMAT = "physio-session/2"
COURSE_SESSIONS = "sessions.csv"
COURSE_SETS = "sets.jsonl"
# Columns every set line must have (live, sim and course lines alike).
SET_COLUMNS = ("set", "block", "exercise", "goal_reps", "instructed_reps", "observed_reps")
COURSE_COLUMNS = ("course", "session", "day", "attended")
PAIN_LEVELS = ("none", "mentioned", "strong")


@dataclass(frozen=True)
class LoggedSet:
    """One logged set: where it is in the plan, what was instructed, counted and heard."""

    set: int
    block: int
    exercise: str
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
    """One session of one patient, its sets in set order and where it was read from."""

    patient: str
    file: str
    origin: str  # "live", "simulated" or "course"
    label: str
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
class ProgressLogs:
    """Everything read: sessions per patient, and the schedules that came with the logs."""

    sessions: dict[str, list[LoggedSession]] = field(default_factory=dict)
    schedules: dict[str, list[ScheduledSession]] = field(default_factory=dict)
    files: list[str] = field(default_factory=list)


def _problem(file: str, line: int, column: str, message: str, col: int = 1) -> InvalidDocument:
    return InvalidDocument([Problem(file, line, col, column, message)])


def _integer(obj: dict[str, Any], column: str, display: str, line: int, low: int = 0) -> int:
    value = obj.get(column)
    if isinstance(value, bool) or not isinstance(value, int | float) or value != int(value):
        raise _problem(display, line, column, f"expected a whole number, got {value!r}")
    if value < low:
        raise _problem(display, line, column, f"must be at least {low}, got {value!r}")
    return int(value)


def _number(obj: dict[str, Any], column: str, display: str, line: int) -> float | None:
    value = obj.get(column)
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise _problem(display, line, column, f"expected a number, got {value!r}")
    return float(value)


def _rom(obj: dict[str, Any], display: str, line: int) -> float | None:
    """The set's range of motion in degrees (the ``rom`` column), where the line logs one."""
    value = obj.get("rom")
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise _problem(display, line, "rom", f"expected degrees (a number), got {value!r}")
    return float(value)


def _set(obj: dict[str, Any], display: str, line: int) -> LoggedSet:
    missing = [c for c in SET_COLUMNS if c not in obj]
    if missing:
        raise _problem(
            display,
            line,
            missing[0],
            f"missing column(s) {', '.join(missing)}: not a set of a physio session log",
        )
    pe = _number(obj, "reported_pe", display, line)
    if pe is not None and not 0.0 <= pe <= 10.0:
        raise _problem(display, line, "reported_pe", f"{pe:g} is outside the CR10 scale 0-10")
    pain = obj.get("pain")
    if pain is not None and pain not in PAIN_LEVELS:
        raise _problem(display, line, "pain", f"expected none, mentioned or strong, got {pain!r}")
    exercise = obj.get("exercise")
    if not isinstance(exercise, str) or not exercise:
        raise _problem(display, line, "exercise", f"expected an exercise name, got {exercise!r}")
    shield = obj.get("shield")
    body_part = obj.get("body_part")
    return LoggedSet(
        set=_integer(obj, "set", display, line, low=1),
        block=_integer(obj, "block", display, line, low=1),
        exercise=exercise,
        goal=_integer(obj, "goal_reps", display, line),
        instructed=_integer(obj, "instructed_reps", display, line),
        counted=_integer(obj, "observed_reps", display, line),
        pe=pe,
        rom=_rom(obj, display, line),
        shield=str(shield) if shield else None,
        pain=None if pain in (None, "none") else str(pain),
        body_part=str(body_part) if body_part else None,
        line=line,
    )


def _add_set(session: LoggedSession, entry: LoggedSet, display: str) -> None:
    if any(s.set == entry.set for s in session.sets):
        raise _problem(
            display, entry.line, "set", f"set {entry.set} of {session.label} appears twice"
        )
    session.sets.append(entry)


def _header(folder: Path) -> tuple[dict[str, Any], str]:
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
    return header, display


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


def _read_live(log: Path, folder: Path | None, out: ProgressLogs) -> None:
    display = display_path(log)
    header: dict[str, Any] = {}
    if folder is not None and (folder / LIVE_HEADER).is_file():
        header, _ = _header(folder)
    # A session quit (or cut off) before its first set has a header and no set lines.
    rows = list(jsonl_objects(log, display)) if log.is_file() else []
    if not rows and not header:
        raise _problem(display, 1, "-", "no sets in the log")
    first_line, first = rows[0] if rows else (1, {})
    patient = header.get("patient_id") or first.get("patient_id")
    if not isinstance(patient, str) or not patient:
        raise _problem(display, first_line, "patient_id", "no patient id in the log")
    date = _date(header.get("created")) or _date(first.get("started_at"))
    name = folder.name if folder is not None else log.name
    session = LoggedSession(
        patient=patient,
        file=display,
        origin="live",
        label=f"{date.isoformat() if date else name}",
        date=date,
        order=(date or dt.date.max, 0, str(header.get("created") or "") + display, 0),
        quit_early=folder is not None and _quit_early(folder),
    )
    for line, obj in rows:
        if obj.get("patient_id", patient) != patient:
            raise _problem(
                display, line, "patient_id", f"patient {obj.get('patient_id')!r}, not {patient!r}"
            )
        _add_set(session, _set(obj, display, line), display)
    out.sessions.setdefault(patient, []).append(session)


def _read_sim(log: Path, rows: list[tuple[int, dict[str, Any]]], out: ProgressLogs) -> None:
    display = display_path(log)
    sessions: dict[tuple[str, int], LoggedSession] = {}
    for line, obj in rows:
        if "episode" not in obj:
            raise _problem(display, line, "episode", "missing column 'episode' (a sim record)")
        episode = _integer(obj, "episode", display, line)
        patient = obj.get("patient")
        if not isinstance(patient, str) or not patient:
            raise _problem(display, line, "patient", f"expected a patient id, got {patient!r}")
        policy = str(obj.get("policy") or "")
        key = (patient, episode)
        session = sessions.get(key)
        if session is None:
            session = sessions[key] = LoggedSession(
                patient=patient,
                file=display,
                origin="simulated",
                label=f"episode {episode}" + (f" ({policy})" if policy else ""),
                order=(dt.date.max, 1, f"{display}#{policy}", episode),
            )
            out.sessions.setdefault(patient, []).append(session)
        _add_set(session, _set(obj, display, line), display)


def _read_course(folder: Path, out: ProgressLogs) -> None:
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
    csv_display = display_path(sessions_csv)
    try:
        text = sessions_csv.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise _problem(csv_display, 1, "-", f"cannot read: {exc}") from None
    reader = csv.DictReader(text.splitlines())
    missing = [c for c in COURSE_COLUMNS if c not in (reader.fieldnames or [])]
    if missing:
        raise _problem(csv_display, 1, missing[0], f"missing column(s) {', '.join(missing)}")
    by_key: dict[tuple[int, int], LoggedSession] = {}
    for n, row in enumerate(reader, start=2):
        try:
            course, number, day = int(row["course"]), int(row["session"]), int(row["day"])
        except (TypeError, ValueError):
            raise _problem(
                csv_display, n, "course", "course, session and day must be whole numbers"
            ) from None
        attended = row["attended"]
        if attended not in ("True", "False"):
            raise _problem(csv_display, n, "attended", f"expected True or False, got {attended!r}")
        patient = f"{name}/{course}"
        out.schedules.setdefault(patient, []).append(
            ScheduledSession(patient, day, attended == "True", number)
        )
        if attended == "True":
            by_key[(course, number)] = LoggedSession(
                patient=patient,
                file=display,
                origin="course",
                label=f"session {number} (day {day})",
                day=day,
                order=(dt.date.max, 2, "", number),
            )
    for line, obj in jsonl_objects(sets_path, display):
        missing = [c for c in ("course", "session") if c not in obj]
        if missing:
            raise _problem(display, line, missing[0], "missing column (a course's set record)")
        key = (_integer(obj, "course", display, line), _integer(obj, "session", display, line))
        session = by_key.get(key)
        if session is None:
            raise _problem(
                display,
                line,
                "session",
                f"course {key[0]} session {key[1]} is not an attended session of {COURSE_SESSIONS}",
            )
        _add_set(session, _set(obj, display, line), display)
    for session in by_key.values():
        out.sessions.setdefault(session.patient, []).append(session)


def _read_one(path: Path, out: ProgressLogs) -> None:
    display = display_path(path)
    if path.is_dir():
        if (path / LIVE_LOG).is_file() or (path / LIVE_HEADER).is_file():
            return _read_live(path / LIVE_LOG, path, out)
        if (path / COURSE_SESSIONS).is_file():
            return _read_course(path, out)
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
        return _read_live(path.parent / LIVE_LOG, path.parent, out)
    rows = list(jsonl_objects(path, display))
    if not rows:
        raise _problem(display, 1, "-", "no sets in the file")
    line, first = rows[0]
    if "episode" in first:
        return _read_sim(path, rows, out)
    if "patient_id" in first:
        header_dir = path.parent if (path.parent / LIVE_HEADER).is_file() else None
        return _read_live(path, header_dir, out)
    raise _problem(
        display,
        line,
        "-",
        "unknown log format: expected a physio serve session.jsonl (patient_id), a physio "
        "sim record (episode) or a physio course report folder",
    )


def read_progress_logs(paths: list[Path]) -> ProgressLogs:
    """Every session of ``paths``, per patient in time order (a log named twice is read
    once); a bad input raises :class:`InvalidDocument` naming the file and line."""
    out = ProgressLogs()
    seen: set[Path] = set()
    for path in paths:
        log = path / LIVE_LOG if (path / LIVE_LOG).is_file() else path
        if log.resolve() in seen:  # a log named twice (its folder and its file) counts once
            continue
        seen.add(log.resolve())
        _read_one(path, out)
        out.files.append(display_path(path))
    for sessions in out.sessions.values():
        sessions.sort(key=lambda s: s.order)
        for s in sessions:
            s.sets.sort(key=lambda r: r.set)
    for sched in out.schedules.values():
        sched.sort(key=lambda s: s.session)
    return out

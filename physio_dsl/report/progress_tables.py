"""The progress report's tables and sentences as plain text, built once for both layouts.

:mod:`.progress_html` escapes every cell and lays the tables out as HTML,
:mod:`.progress_text` writes them as Markdown; neither builds a row of its own. Exercises are
shown by their catalogue title where ``titles`` has one (the JSON keeps the ids).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from .progress import TREND_METRICS, Adherence, PatientProgress, SessionDay, exercise_trend_table

__all__ = ["Table", "PatientTables", "patient_tables", "schedule_sentence"]

# The columns a session and an exercise of it share, after its number and name.
_COUNTS_HEAD = [
    "sets played / skipped",
    "goal reps",
    "instructed",
    "counted",
    "counted %",
    "mean PE",
]
_TRENDS_HEAD = ["measure", "trend", "first (fit)", "last (fit)", "per session", "sessions"]


def _fmt(value: float | None, digits: int = 1) -> str:
    """A number with ``digits`` decimals, or a dash where there is none."""
    return "–" if value is None else f"{value:.{digits}f}"


@dataclass(frozen=True)
class Table:
    """A table of text: its header and rows (no rows: nothing to show)."""

    head: list[str]
    rows: list[list[str]]


@dataclass(frozen=True)
class PatientTables:
    """Every table of one patient's section, in the order the report shows them."""

    trends: Table
    exercise_trends: Table
    sessions: Table
    exercises: Table
    safety: Table
    pain: Table


def _title(exercise: str, titles: Mapping[str, str]) -> str:
    return titles.get(exercise) or exercise


def _stops(s: SessionDay, titles: Mapping[str, str]) -> str:
    """What stopped the session or its blocks early, in words, or a dash."""
    parts = []
    if s.stopped_session:
        parts.append(
            f"session from set {s.stopped_session['from_set']} ({s.stopped_session['rule']})"
        )
    parts.extend(
        f"block {b['block']} {_title(b['exercise'], titles)} from set {b['from_set']} ({b['rule']})"
        for b in s.stopped_blocks
    )
    if s.quit_early:
        parts.append("quit before the last set")
    return "; ".join(parts) or "–"


def schedule_sentence(adherence: Adherence) -> tuple[str, str, str]:
    """The sentence on the schedule as (before, the missed count, after), so that a layout
    can mark the missed count; the count is empty where no schedule day falls in the logs."""
    a = adherence
    if a.declared and a.scheduled:
        return (
            f"Schedule ({a.source}): {a.attended} of {a.scheduled} scheduled sessions attended, ",
            f"{len(a.missed)} missed",
            (f" ({', '.join(a.missed)})" if a.missed else "")
            + (f"; {a.outside} on unscheduled days" if a.outside else "")
            + (f"; {a.upcoming} still to come" if a.upcoming else "")
            + ".",
        )
    if a.declared:
        return "A schedule was declared, but no scheduled day falls within the logs.", "", ""
    return "No schedule declared (give `--schedule COURSE.yaml`).", "", ""


def patient_tables(p: PatientProgress, titles: Mapping[str, str]) -> PatientTables:
    """One patient's tables; the ROM column only where some session logged one."""
    rom = any(s.rom_mean_deg is not None for s in p.sessions)
    rom_head = ["ROM (°)"] if rom else []
    trends = [
        [
            m.words,
            t.direction,
            _fmt(t.first, m.digits),
            _fmt(t.last, m.digits),
            _fmt(t.slope_per_session, 2),
            str(t.sessions),
        ]
        for m in TREND_METRICS
        if (t := p.trends[m.key]).sessions or m.key != "rom_mean_deg"
    ]
    ex_head, ex_rows = exercise_trend_table(p)
    sessions = [
        [
            str(s.number),
            s.label,
            f"{s.sets} / {s.sets_skipped}",
            str(s.goal),
            str(s.instructed),
            str(s.counted),
            _fmt(s.counted_percent, 0),
            _fmt(s.mean_pe),
            *([_fmt(s.rom_mean_deg, 0)] if rom else []),
            str(len(s.safety)),
            str(len(s.pain)),
            _stops(s, titles),
        ]
        for s in p.sessions
    ]
    exercises = [
        [
            str(s.number),
            _title(e.exercise, titles),
            f"{e.sets} / {e.sets_skipped}",
            str(e.goal),
            str(e.instructed),
            str(e.counted),
            _fmt(e.counted_percent, 0),
            _fmt(e.mean_pe),
            *([_fmt(e.rom_mean_deg, 0)] if rom else []),
        ]
        for s in p.sessions
        for e in s.exercises
    ]
    safety = [
        [str(s.number), str(e["set"]), str(e["rule"]), "skipped" if e["skipped"] else "played"]
        for s in p.sessions
        for e in s.safety
    ]
    pain = [
        [str(s.number), str(e["set"]), e["level"], e["body_part"] or "–"]
        for s in p.sessions
        for e in s.pain
    ]
    return PatientTables(
        trends=Table(list(_TRENDS_HEAD), trends),
        exercise_trends=Table(ex_head, [[_title(row[0], titles), *row[1:]] for row in ex_rows]),
        sessions=Table(
            ["#", "session", *_COUNTS_HEAD, *rom_head, "safety events", "pain", "stopped early"],
            sessions,
        ),
        exercises=Table(["#", "exercise", *_COUNTS_HEAD, *rom_head], exercises),
        safety=Table(["#", "set", "rule", "set was"], safety),
        pain=Table(["#", "set", "pain", "body part"], pain),
    )

"""A patient's progress over their sessions: per session and exercise, adherence, trends and
a paragraph that says what the numbers show.

Built from the session logs (:mod:`physio_dsl.loader.session_logs`: what the robot
instructed, counted and heard), never from what a patient model made up. Every number of
the report is in :func:`progress_json`; the HTML (:mod:`.progress_html`) and Markdown
(:mod:`.progress_text`) only lay it out.
"""

from __future__ import annotations

import datetime as dt
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from typing import Any

from ..loader.session_logs import LoggedSession, LoggedSet, ScheduledSession, SessionLogs
from ..schema.borg import borg_words

__all__ = [
    "ExerciseDay",
    "SessionDay",
    "Trend",
    "Adherence",
    "PatientProgress",
    "TREND_METRICS",
    "build_progress",
    "exercise_trend_table",
    "date_schedule",
    "progress_json",
]

FORMAT = "physio-progress/1"


@dataclass(frozen=True)
class Metric:
    """A per-session number whose trend the report follows."""

    key: str
    words: str  # what it is, in a sentence
    unit: str
    threshold: float  # a fitted change smaller than this is "about the same"
    digits: int


# The fitted change over the sessions must reach the threshold to be called a rise or fall.
TREND_METRICS: tuple[Metric, ...] = (
    Metric("counted_per_set", "the reps counted per set", "reps", 0.5, 1),
    Metric("counted_percent", "the share of the instructed reps counted", "%", 5.0, 0),
    Metric("mean_pe", "the exertion heard (Borg CR10)", "", 0.5, 1),
    Metric("rom_mean_deg", "the range of motion", "°", 5.0, 0),
)
_METRICS = {m.key: m for m in TREND_METRICS}
MIN_TREND_SESSIONS = 3


@dataclass
class ExerciseDay:
    """One exercise of one session: its played sets' sums and means."""

    exercise: str
    sets: int
    sets_skipped: int
    goal: int
    instructed: int
    counted: int
    counted_percent: float | None
    mean_pe: float | None
    rom_mean_deg: float | None


@dataclass
class SessionDay:
    """One attended session: what was instructed, counted and heard, and what stopped it."""

    number: int  # 1-based among the patient's attended sessions
    label: str
    date: str | None
    day: int | None
    file: str
    origin: str
    sets: int
    sets_skipped: int
    goal: int  # every logged set's goal (what the plan asked)
    instructed: int
    counted: int
    counted_per_set: float | None
    counted_percent: float | None
    mean_pe: float | None
    pe_heard: int
    rom_mean_deg: float | None
    exercises: list[ExerciseDay]
    safety: list[dict[str, Any]]  # every set a rule changed: set, rule, skipped
    pain: list[dict[str, Any]]  # set, level, body_part
    stopped_session: dict[str, Any] | None  # from set, rule
    stopped_blocks: list[dict[str, Any]]  # block, exercise, from set, rule
    quit_early: bool


@dataclass
class Trend:
    """A least-squares line through one metric over the sessions that have it."""

    metric: str
    sessions: int
    first: float | None  # the fitted value at the first and last of those sessions
    last: float | None
    change: float | None
    slope_per_session: float | None
    direction: str  # "rose", "fell", "about the same", or "too few sessions"


@dataclass
class Adherence:
    """Sessions a declared schedule asked for, against those logged."""

    declared: bool
    source: str | None = None
    scheduled: int = 0
    attended: int = 0
    missed: list[str] = field(default_factory=list)
    outside: int = 0  # sessions on a day the schedule does not have
    upcoming: int = 0  # scheduled after the last logged session
    entries: list[dict[str, Any]] = field(default_factory=list)  # label, attended; in order


@dataclass
class PatientProgress:
    """Everything the report says about one patient."""

    patient: str
    sessions: list[SessionDay]
    adherence: Adherence
    trends: dict[str, Trend]
    exercise_trends: dict[str, dict[str, Trend]]
    summary: str


def _mean(values: Sequence[float]) -> float | None:
    return sum(values) / len(values) if values else None


def _percent(counted: int, instructed: int) -> float | None:
    return 100.0 * counted / instructed if instructed else None


def _exercise(name: str, sets: list[LoggedSet]) -> ExerciseDay:
    played = [s for s in sets if not s.skipped]
    instructed = sum(s.instructed for s in played)
    counted = sum(s.counted for s in played)
    return ExerciseDay(
        exercise=name,
        sets=len(played),
        sets_skipped=len(sets) - len(played),
        goal=sum(s.goal for s in sets),
        instructed=instructed,
        counted=counted,
        counted_percent=_percent(counted, instructed),
        mean_pe=_mean([s.pe for s in played if s.pe is not None]),
        rom_mean_deg=_mean([s.rom for s in played if s.rom is not None]),
    )


# Rules whose skipped sets are the rest of the session whatever block they are in.
SESSION_RULES = ("max_sets_at_high_pe",)


def _stops(sets: list[LoggedSet]) -> tuple[dict[str, Any] | None, list[dict[str, Any]]]:
    """The session's stop and its stopped blocks, from its runs of skipped sets.

    A run that reaches the session's last set stopped the session when its rule always
    stops it or it skips sets of another block than the last played set's (ending a block
    skips only the rest of that block); any other run stopped the block(s) it skips.
    """
    runs: list[tuple[LoggedSet | None, list[LoggedSet]]] = []
    before: LoggedSet | None = None
    for s in sets:
        if not s.skipped:
            before = s
        elif runs and runs[-1][1][-1].set == s.set - 1 and runs[-1][1][-1] is not before:
            runs[-1][1].append(s)
        else:
            runs.append((before, [s]))
    session: dict[str, Any] | None = None
    blocks: list[dict[str, Any]] = []
    last = sets[-1].set if sets else 0
    for played, run in runs:
        rule = run[0].shield
        other_block = played is None or any(s.block != played.block for s in run)
        if run[-1].set == last and (rule in SESSION_RULES or other_block):
            session = {"from_set": run[0].set, "rule": rule}
            continue
        for b in sorted({s.block for s in run}):
            first = next(s for s in run if s.block == b)
            blocks.append(
                {"block": b, "exercise": first.exercise, "from_set": first.set, "rule": rule}
            )
    return session, blocks


def _session(number: int, logged: LoggedSession) -> SessionDay:
    sets = logged.sets
    played = [s for s in sets if not s.skipped]
    instructed = sum(s.instructed for s in played)
    counted = sum(s.counted for s in played)
    heard = [s.pe for s in played if s.pe is not None]
    order: list[str] = []
    for s in sets:
        if s.exercise not in order:
            order.append(s.exercise)
    stopped_session, stopped_blocks = _stops(sets)
    return SessionDay(
        number=number,
        label=logged.label,
        date=logged.date.isoformat() if logged.date else None,
        day=logged.day,
        file=logged.file,
        origin=logged.origin,
        sets=len(played),
        sets_skipped=len(sets) - len(played),
        goal=sum(s.goal for s in sets),
        instructed=instructed,
        counted=counted,
        counted_per_set=counted / len(played) if played else None,
        counted_percent=_percent(counted, instructed),
        mean_pe=_mean(heard),
        pe_heard=len(heard),
        rom_mean_deg=_mean([s.rom for s in played if s.rom is not None]),
        exercises=[_exercise(e, [s for s in sets if s.exercise == e]) for e in order],
        safety=[{"set": s.set, "rule": s.shield, "skipped": s.skipped} for s in sets if s.shield],
        pain=[{"set": s.set, "level": s.pain, "body_part": s.body_part} for s in sets if s.pain],
        stopped_session=stopped_session,
        stopped_blocks=stopped_blocks,
        quit_early=logged.quit_early,
    )


def _trend(key: str, values: list[float | None]) -> Trend:
    points = [(i, v) for i, v in enumerate(values) if v is not None]
    n = len(points)
    if n < MIN_TREND_SESSIONS:
        return Trend(key, n, None, None, None, None, "too few sessions")
    xs = [float(i) for i, _ in points]
    ys = [v for _, v in points]
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys, strict=True)) / sxx
    first = my + slope * (xs[0] - mx)
    last = my + slope * (xs[-1] - mx)
    change = last - first
    threshold = _METRICS[key].threshold
    direction = (
        "rose" if change >= threshold else "fell" if change <= -threshold else "about the same"
    )
    return Trend(key, n, first, last, change, slope, direction)


def _trends(rows: Sequence[Any]) -> dict[str, Trend]:
    return {m.key: _trend(m.key, [getattr(r, m.key, None) for r in rows]) for m in TREND_METRICS}


def _exercise_trends(sessions: list[SessionDay]) -> dict[str, dict[str, Trend]]:
    names: list[str] = []
    for s in sessions:
        names.extend(e.exercise for e in s.exercises if e.exercise not in names)
    out: dict[str, dict[str, Trend]] = {}
    for name in names:
        rows: list[Any] = []
        for s in sessions:
            ex = next((e for e in s.exercises if e.exercise == name), None)
            rows.append(
                None
                if ex is None
                else {
                    "counted_per_set": ex.counted / ex.sets if ex.sets else None,
                    "counted_percent": ex.counted_percent,
                    "mean_pe": ex.mean_pe,
                    "rom_mean_deg": ex.rom_mean_deg,
                }
            )
        out[name] = {
            m.key: _trend(m.key, [r[m.key] if r else None for r in rows]) for m in TREND_METRICS
        }
    return out


def date_schedule(sessions: list[LoggedSession], days: Sequence[int], source: str) -> Adherence:
    """Adherence of dated sessions to a course's schedule (``days``: day numbers from the
    Monday of the first session's week): a scheduled date without a session on or before
    the last session's date is missed; later ones are still to come."""
    dates = sorted({s.date for s in sessions if s.date is not None})
    if not dates:
        return Adherence(declared=True, source=source)
    monday = dates[0] - dt.timedelta(days=dates[0].weekday())
    planned = [monday + dt.timedelta(days=d) for d in days]
    held = set(dates)
    due = [d for d in planned if d <= dates[-1]]
    return Adherence(
        declared=True,
        source=source,
        scheduled=len(due),
        attended=sum(1 for d in due if d in held),
        missed=[d.isoformat() for d in due if d not in held],
        outside=sum(1 for d in dates if d not in set(planned)),
        upcoming=len(planned) - len(due),
        entries=[{"label": d.isoformat(), "attended": d in held} for d in due],
    )


def _course_adherence(schedule: list[ScheduledSession]) -> Adherence:
    return Adherence(
        declared=True,
        source="the course's sessions.csv",
        scheduled=len(schedule),
        attended=sum(1 for s in schedule if s.attended),
        missed=[f"session {s.session} (day {s.day})" for s in schedule if not s.attended],
        entries=[
            {"label": f"session {s.session} (day {s.day})", "attended": s.attended}
            for s in schedule
        ],
    )


def _number(value: float, metric: Metric) -> str:
    text = f"{value:.{metric.digits}f}"
    return f"{text}{metric.unit}" if metric.unit in ("%", "°") else f"{text} {metric.unit}".strip()


def _said(value: float, metric: Metric) -> str:
    """A value as the paragraph says it: an exertion score with its Borg CR10 words."""
    if metric.key == "mean_pe":
        return f"{_number(value, metric)} ({borg_words(value)})"
    return _number(value, metric)


def _trend_sentence(trend: Trend) -> str | None:
    metric = _METRICS[trend.metric]
    if trend.first is None or trend.last is None:
        return None
    if trend.direction == "about the same":
        mid = (trend.first + trend.last) / 2
        return f"{metric.words} stayed about the same, at {_said(mid, metric)}"
    return (
        f"{metric.words} {trend.direction} from {_said(trend.first, metric)} to "
        f"{_said(trend.last, metric)}"
    )


_REPS_WORDS = {
    "rose": "More reps were counted",
    "fell": "Fewer reps were counted",
    "about the same": "About the same reps were counted",
}
_PE_WORDS = {
    "rose": "for more effort heard",
    "fell": "for less effort heard",
    "about the same": "for about the same effort heard",
}


def _effort_sentence(trends: dict[str, Trend]) -> str | None:
    """Reps and heard exertion read together, each by the sign of its own trend."""
    reps, pe = trends["counted_per_set"].direction, trends["mean_pe"].direction
    if reps not in _REPS_WORDS or pe not in _PE_WORDS or reps == pe == "about the same":
        return None
    return f"{_REPS_WORDS[reps]} {_PE_WORDS[pe]}."


def _plural(n: int, word: str) -> str:
    return f"{n} {word}" + ("" if n == 1 else "s")


def _paragraph(
    patient: str, sessions: list[SessionDay], adherence: Adherence, trends: dict[str, Trend]
) -> str:
    parts: list[str] = []
    dated = [s.date for s in sessions if s.date]
    when = f", {dated[0]} to {dated[-1]}" if len(dated) > 1 else ""
    parts.append(f"{patient}: {_plural(len(sessions), 'session')} logged{when}.")
    if adherence.declared and adherence.scheduled:
        missed = (
            f" ({len(adherence.missed)} missed: {', '.join(adherence.missed)})"
            if adherence.missed
            else ", none missed"
        )
        parts.append(
            f"{adherence.attended} of {adherence.scheduled} scheduled sessions were attended"
            f" ({100 * adherence.attended / adherence.scheduled:.0f}%){missed}."
        )
    elif not adherence.declared:
        parts.append("No schedule was declared, so missed sessions are not counted.")
    else:
        parts.append(
            "No session of the declared schedule falls on or before the last logged one "
            "(the sessions are not dated, or came before the schedule's first day)."
        )
    said = [
        sentence for m in TREND_METRICS if (sentence := _trend_sentence(trends[m.key])) is not None
    ]
    if said:
        fitted = max(trends[m.key].sessions for m in TREND_METRICS)
        parts.append(f"Over {_plural(fitted, 'session')} (fitted lines): " + "; ".join(said) + ".")
        effort = _effort_sentence(trends)
        if effort:
            parts.append(effort)
    else:
        parts.append(
            f"Trends need at least {MIN_TREND_SESSIONS} sessions; there "
            f"{'is' if len(sessions) == 1 else 'are'} {len(sessions)}."
        )
    stopped = sum(1 for s in sessions if s.stopped_session)
    blocks = sum(len(s.stopped_blocks) for s in sessions)
    pain = [p for s in sessions for p in s.pain]
    strong = sum(1 for p in pain if p["level"] == "strong")
    pain_stops = sum(
        1
        for s in sessions
        for stop in ([s.stopped_session] if s.stopped_session else []) + s.stopped_blocks
        if stop["rule"] == "stop_if_pain"
    )
    if stopped or blocks:
        which = f" ({pain_stops} for pain)" if pain_stops else ""
        what = [_plural(n, w) for n, w in ((stopped, "session"), (blocks, "block")) if n]
        parts.append(f"Safety rules stopped {' and '.join(what)} early{which}.")
    else:
        parts.append("No session or block was stopped early by a safety rule.")
    if pain:
        parts.append(f"Pain was heard in {_plural(len(pain), 'set')} ({strong} strong).")
    quits = sum(1 for s in sessions if s.quit_early)
    if quits:
        parts.append(f"{_plural(quits, 'session')} ended before the last set (quit).")
    return " ".join(parts)


def build_progress(
    logs: SessionLogs,
    schedule_days: Sequence[int] | None = None,
    schedule_source: str | None = None,
) -> list[PatientProgress]:
    """Every patient's progress, in patient order. ``schedule_days`` (a course's day
    numbers) is the schedule for patients whose logs do not bring their own."""
    out: list[PatientProgress] = []
    by_patient = logs.by_patient()
    for patient in sorted(by_patient):
        logged = by_patient[patient]
        sessions = [_session(i + 1, s) for i, s in enumerate(logged)]
        if patient in logs.schedules:
            adherence = _course_adherence(logs.schedules[patient])
        elif schedule_days is not None:
            adherence = date_schedule(logged, schedule_days, schedule_source or "--schedule")
        else:
            adherence = Adherence(declared=False)
        trends = _trends(sessions)
        out.append(
            PatientProgress(
                patient=patient,
                sessions=sessions,
                adherence=adherence,
                trends=trends,
                exercise_trends=_exercise_trends(sessions),
                summary=_paragraph(patient, sessions, adherence, trends),
            )
        )
    return out


def _trend_cell(trend: Trend, metric: Metric) -> str:
    if trend.first is None or trend.last is None:
        return trend.direction
    return f"{trend.direction}: {_number(trend.first, metric)} → {_number(trend.last, metric)}"


def exercise_trend_table(patient: PatientProgress) -> tuple[list[str], list[list[str]]]:
    """The per-exercise trends as a table of text (header, rows): one row per exercise,
    one column per measure (ROM only where some session logged it)."""
    shown = [
        m
        for m in TREND_METRICS
        if m.key != "rom_mean_deg"
        or any(t[m.key].sessions for t in patient.exercise_trends.values())
    ]
    head = ["exercise", *(m.words for m in shown)]
    rows = [
        [name, *(_trend_cell(trends[m.key], m) for m in shown)]
        for name, trends in patient.exercise_trends.items()
    ]
    return head, rows


def progress_json(patients: list[PatientProgress], files: list[str]) -> dict[str, Any]:
    """Every number of the report, JSON-ready (the schema is in docs/progress.md)."""
    return {
        "format": FORMAT,
        "files": files,
        "trend_thresholds": {m.key: m.threshold for m in TREND_METRICS},
        "patients": [asdict(p) for p in patients],
    }

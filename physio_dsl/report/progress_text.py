"""The progress report as Markdown: the same sections as the HTML, as tables."""

from __future__ import annotations

from .progress import TREND_METRICS, PatientProgress, SessionDay, exercise_trend_table

__all__ = ["progress_markdown"]


def _fmt(value: float | None, digits: int = 1) -> str:
    return "–" if value is None else f"{value:.{digits}f}"


def _row(cells: list[str]) -> str:
    return "| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |"


def _stops(s: SessionDay) -> str:
    parts = []
    if s.stopped_session:
        parts.append(
            f"session from set {s.stopped_session['from_set']} ({s.stopped_session['rule']})"
        )
    parts.extend(
        f"block {b['block']} {b['exercise']} from set {b['from_set']} ({b['rule']})"
        for b in s.stopped_blocks
    )
    if s.quit_early:
        parts.append("quit before the last set")
    return "; ".join(parts) or "–"


def _patient(p: PatientProgress) -> list[str]:
    rom = any(s.rom_mean_deg is not None for s in p.sessions)
    rom_head = ["ROM (°)"] if rom else []
    a = p.adherence
    if a.declared and a.scheduled:
        schedule = (
            f"Schedule ({a.source}): {a.attended} of {a.scheduled} scheduled sessions attended, "
            f"{len(a.missed)} missed"
            + (f" ({', '.join(a.missed)})" if a.missed else "")
            + (f"; {a.outside} on unscheduled days" if a.outside else "")
            + (f"; {a.upcoming} still to come" if a.upcoming else "")
            + "."
        )
    elif a.declared:
        schedule = "A schedule was declared, but no scheduled day falls within the logs."
    else:
        schedule = "No schedule declared (give `--schedule COURSE.yaml`)."
    head = [
        "#",
        "session",
        "sets played / skipped",
        "goal reps",
        "instructed",
        "counted",
        "counted %",
        "mean PE",
        *rom_head,
        "safety events",
        "pain",
        "stopped early",
    ]
    lines = [
        f"## Patient {p.patient}",
        "",
        p.summary,
        "",
        schedule,
        "",
        "### Trends",
        "",
        _row(["measure", "trend", "first (fit)", "last (fit)", "per session", "sessions"]),
        _row(["---"] * 6),
    ]
    for m in TREND_METRICS:
        t = p.trends[m.key]
        if m.key == "rom_mean_deg" and not t.sessions:
            continue
        lines.append(
            _row(
                [
                    m.words,
                    t.direction,
                    _fmt(t.first, m.digits),
                    _fmt(t.last, m.digits),
                    _fmt(t.slope_per_session, 2),
                    str(t.sessions),
                ]
            )
        )
    ex_trend_head, ex_trend_rows = exercise_trend_table(p)
    lines += ["", "Per exercise:", "", _row(ex_trend_head), _row(["---"] * len(ex_trend_head))]
    lines += [_row(r) for r in ex_trend_rows]
    lines += ["", "### Sessions", "", _row(head), _row(["---"] * len(head))]
    for s in p.sessions:
        lines.append(
            _row(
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
                    _stops(s),
                ]
            )
        )
    ex_head = head[:8] + rom_head
    lines += [
        "",
        "### Exercises",
        "",
        _row(["#", "exercise", *ex_head[2:]]),
        _row(["---"] * len(ex_head)),
    ]
    for s in p.sessions:
        for e in s.exercises:
            lines.append(
                _row(
                    [
                        str(s.number),
                        e.exercise,
                        f"{e.sets} / {e.sets_skipped}",
                        str(e.goal),
                        str(e.instructed),
                        str(e.counted),
                        _fmt(e.counted_percent, 0),
                        _fmt(e.mean_pe),
                        *([_fmt(e.rom_mean_deg, 0)] if rom else []),
                    ]
                )
            )
    events = [(s.number, e) for s in p.sessions for e in s.safety]
    pains = [(s.number, e) for s in p.sessions for e in s.pain]
    lines += ["", "### Safety events and pain", ""]
    if events:
        lines += [_row(["#", "set", "rule", "set was"]), _row(["---"] * 4)]
        lines += [
            _row([str(n), str(e["set"]), str(e["rule"]), "skipped" if e["skipped"] else "played"])
            for n, e in events
        ]
    else:
        lines.append("No safety rule changed a set.")
    lines.append("")
    if pains:
        lines += [_row(["#", "set", "pain", "body part"]), _row(["---"] * 4)]
        lines += [
            _row([str(n), str(e["set"]), e["level"], e["body_part"] or "–"]) for n, e in pains
        ]
    else:
        lines.append("No pain was heard.")
    lines.append("")
    return lines


def progress_markdown(patients: list[PatientProgress], files: list[str]) -> str:
    """The whole report as Markdown."""
    lines = [
        "# Patient progress",
        "",
        f"{len(patients)} patient(s), from: " + ", ".join(f"`{f}`" for f in files) + ".",
        "",
        "Reps and exertion are what the robot counted and heard; sets skipped by a safety "
        "rule are counted apart. Trends are least-squares lines over the sessions. The "
        "figures are in `progress.html`; every number is in `progress.json`.",
        "",
    ]
    for p in patients:
        lines += _patient(p)
    return "\n".join(lines)

"""The progress report as one self-contained HTML file: inline SVG figures, inline CSS with
print rules, no script and no external request (readable offline, printable)."""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from html import escape

from .progress import Adherence, PatientProgress, SessionDay
from .progress_tables import Table, patient_tables, schedule_sentence

__all__ = ["progress_html", "line_chart"]

_CSS = """
body { font: 15px/1.45 system-ui, sans-serif; color: #1b1b1b; margin: 2em auto;
       max-width: 60em; padding: 0 1em; }
h1 { font-size: 1.6em; } h2 { margin-top: 2em; border-bottom: 1px solid #bbb; }
table { border-collapse: collapse; margin: 0.6em 0 1.2em; font-size: 0.92em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.5em; text-align: right; }
th.text, td.text { text-align: left; }
th { background: #f1f1f1; }
p.summary { background: #f6f8fa; border-left: 4px solid #3465a4; padding: 0.6em 0.9em; }
figure { margin: 0.6em 0; } figcaption { font-size: 0.9em; color: #444; }
svg text { font: 12px system-ui, sans-serif; fill: #1b1b1b; }
.missed { color: #a40000; } .stopped { color: #ce5c00; }
@media print {
  body { margin: 0; max-width: none; font-size: 11pt; }
  section.patient { break-before: page; } section.patient:first-of-type { break-before: auto; }
  figure, table, p.summary { break-inside: avoid; }
  a { color: inherit; text-decoration: none; }
}
"""

_COLOURS = ("#3465a4", "#4e9a06", "#ce5c00", "#75507b")


def _nice_step(raw: float) -> float:
    """The smallest of 1, 2, 2.5, 5 x 10^k at least ``raw``: tick steps a reader can read."""
    power = 10.0 ** math.floor(math.log10(raw))
    return next(m * power for m in (1.0, 2.0, 2.5, 5.0, 10.0) if m * power >= raw - 1e-12)


def line_chart(
    title: str,
    labels: Sequence[str],
    series: Sequence[tuple[str, Sequence[float | None]]],
    y_label: str,
    marks: Sequence[int] = (),
    y_min: float | None = None,
    y_max: float | None = None,
) -> str:
    """An inline SVG line chart: one line per series over the session ``labels`` (a gap
    where a value is None); ``marks`` are session indices drawn with a stop marker."""
    width, height, left, right, top, bottom = 640, 230, 52, 150, 26, 40
    values = [v for _, vs in series for v in vs if v is not None]
    lo = min(values, default=0.0) if y_min is None else y_min
    hi = max(values, default=1.0) if y_max is None else y_max
    if hi <= lo:
        hi = lo + 1.0
    tick = _nice_step((hi - lo) / 4)
    lo, hi = math.floor(lo / tick) * tick, math.ceil(hi / tick) * tick
    ticks = round((hi - lo) / tick)
    n = len(labels)
    plot_w, plot_h = width - left - right, height - top - bottom

    def x(i: int) -> float:
        return left + (plot_w * i / (n - 1) if n > 1 else plot_w / 2)

    def y(v: float) -> float:
        return top + plot_h * (1 - (v - lo) / (hi - lo))

    out = [
        f'<svg role="img" viewBox="0 0 {width} {height}" '
        f'width="{width}" height="{height}"><title>{escape(title)}</title>',
        f'<rect x="{left}" y="{top}" width="{plot_w}" height="{plot_h}" fill="none" '
        'stroke="#999"/>',
    ]
    for k in range(ticks + 1):
        level = lo + tick * k
        out.append(
            f'<line x1="{left}" x2="{left + plot_w}" y1="{y(level):.1f}" y2="{y(level):.1f}" '
            'stroke="#e4e4e4"/>'
            f'<text x="{left - 6}" y="{y(level) + 4:.1f}" text-anchor="end">{level:g}</text>'
        )
    step = max(1, -(-n // 12))
    for i, label in enumerate(labels):
        if i % step == 0 or i == n - 1:
            out.append(
                f'<text x="{x(i):.1f}" y="{top + plot_h + 16}" text-anchor="middle">'
                f"{escape(label)}</text>"
            )
    out.append(
        f'<text x="{left + plot_w / 2:.1f}" y="{height - 6}" text-anchor="middle">session</text>'
    )
    out.append(
        f'<text x="14" y="{top + plot_h / 2:.1f}" text-anchor="middle" '
        f'transform="rotate(-90 14 {top + plot_h / 2:.1f})">{escape(y_label)}</text>'
    )
    for i in marks:
        out.append(
            f'<line x1="{x(i):.1f}" x2="{x(i):.1f}" y1="{top}" y2="{top + plot_h}" '
            'stroke="#ce5c00" stroke-dasharray="4 3"/>'
        )
    for s, (name, vs) in enumerate(series):
        colour = _COLOURS[s % len(_COLOURS)]
        run: list[str] = []
        paths: list[list[str]] = []
        for i, v in enumerate(vs):
            if v is None:
                if run:
                    paths.append(run)
                run = []
                continue
            run.append(f"{x(i):.1f},{y(v):.1f}")
            out.append(f'<circle cx="{x(i):.1f}" cy="{y(v):.1f}" r="3" fill="{colour}"/>')
        if run:
            paths.append(run)
        for p in paths:
            if len(p) > 1:
                out.append(
                    f'<polyline points="{" ".join(p)}" fill="none" stroke="{colour}" '
                    'stroke-width="2"/>'
                )
        ly = top + 14 + 18 * s
        out.append(
            f'<line x1="{left + plot_w + 12}" x2="{left + plot_w + 30}" y1="{ly - 4}" '
            f'y2="{ly - 4}" stroke="{colour}" stroke-width="2"/>'
            f'<text x="{left + plot_w + 36}" y="{ly}">{escape(name)}</text>'
        )
    if marks:
        ly = top + 14 + 18 * len(series)
        out.append(
            f'<line x1="{left + plot_w + 12}" x2="{left + plot_w + 30}" y1="{ly - 4}" '
            f'y2="{ly - 4}" stroke="#ce5c00" stroke-dasharray="4 3"/>'
            f'<text x="{left + plot_w + 36}" y="{ly}">stopped early</text>'
        )
    out.append("</svg>")
    return "".join(out)


def _adherence_strip(adherence: Adherence) -> str:
    """One mark per scheduled session: a green dot attended, a red cross missed."""
    n = len(adherence.entries)
    if not n:
        return ""
    width = max(120, 24 * n + 20)
    out = [
        f'<svg role="img" viewBox="0 0 {width} 44" '
        f'width="{width}" height="44"><title>Scheduled sessions: attended and missed</title>'
    ]
    for i, entry in enumerate(adherence.entries):
        cx = 14 + 24 * i
        label = escape(f"{entry['label']}: {'attended' if entry['attended'] else 'missed'}")
        if entry["attended"]:
            out.append(
                f'<circle cx="{cx}" cy="16" r="6" fill="#4e9a06"><title>{label}</title></circle>'
            )
        else:
            out.append(
                f'<g stroke="#a40000" stroke-width="2"><title>{label}</title>'
                f'<line x1="{cx - 6}" y1="10" x2="{cx + 6}" y2="22"/>'
                f'<line x1="{cx + 6}" y1="10" x2="{cx - 6}" y2="22"/></g>'
            )
        out.append(f'<text x="{cx}" y="38" text-anchor="middle">{i + 1}</text>')
    out.append("</svg>")
    return "".join(out)


def _table(table: Table, text_cols: int = 1, marked: Mapping[int, str] | None = None) -> str:
    """``table`` as HTML, every cell escaped; the first ``text_cols`` columns left-aligned
    and the cells of a ``marked`` column in a span of its class."""
    left = ' class="text"'
    marked = marked or {}
    out = [
        "<table><thead><tr>",
        *(f"<th{left if i < text_cols else ''}>{escape(h)}</th>" for i, h in enumerate(table.head)),
        "</tr></thead><tbody>",
    ]
    for row in table.rows:
        out.append("<tr>")
        for i, cell in enumerate(row):
            text = escape(cell)
            if i in marked:
                text = f'<span class="{marked[i]}">{text}</span>'
            out.append(f"<td{left if i < text_cols else ''}>{text}</td>")
        out.append("</tr>")
    out.append("</tbody></table>")
    return "".join(out)


def _code(text: str) -> str:
    """``text`` escaped, with its `backquoted` spans as code."""
    return re.sub(r"`([^`]+)`", r"<code>\1</code>", escape(text))


def _patient(p: PatientProgress, titles: Mapping[str, str]) -> str:
    labels = [str(s.number) for s in p.sessions]
    marks = [
        i for i, s in enumerate(p.sessions) if s.stopped_session or s.stopped_blocks or s.quit_early
    ]

    def per_set(s: SessionDay, total: int) -> float | None:
        return total / (s.sets + s.sets_skipped) if s.sets + s.sets_skipped else None

    figures = [
        line_chart(
            f"{p.patient}: reps per set by session",
            labels,
            [
                ("goal", [per_set(s, s.goal) for s in p.sessions]),
                ("instructed", [s.instructed / s.sets if s.sets else None for s in p.sessions]),
                ("counted", [s.counted_per_set for s in p.sessions]),
            ],
            "reps per set",
            marks,
            y_min=0.0,
        ),
        line_chart(
            f"{p.patient}: exertion heard by session",
            labels,
            [("mean heard PE", [s.mean_pe for s in p.sessions])],
            "Borg CR10",
            marks,
            y_min=0.0,
            y_max=10.0,
        ),
    ]
    captions = [
        "Reps per set in each session: the plan's goal (over every set), the instructed and "
        "the counted (over the sets played).",
        "Mean exertion heard in each session (sets where a score was heard).",
    ]
    if any(s.rom_mean_deg is not None for s in p.sessions):
        figures.append(
            line_chart(
                f"{p.patient}: range of motion by session",
                labels,
                [("mean ROM", [s.rom_mean_deg for s in p.sessions])],
                "degrees",
                marks,
            )
        )
        captions.append("Mean range of motion of each session's sets that logged one.")
    before, missed, after = schedule_sentence(p.adherence)
    sched = f"<p>{_code(before)}"
    if missed:
        sched += f'<span class="missed">{escape(missed)}</span>'
    sched += f"{escape(after)}</p>"
    if p.adherence.declared and p.adherence.scheduled:
        sched += (
            "<figure>"
            + _adherence_strip(p.adherence)
            + "<figcaption>The scheduled sessions in order: a dot attended, a cross missed "
            "(each mark's tooltip names it).</figcaption></figure>"
        )
    tables = patient_tables(p, titles)
    body = [
        f'<section class="patient" id="{escape(p.patient)}"><h2>Patient {escape(p.patient)}</h2>',
        f'<p class="summary">{escape(p.summary)}</p>',
        "<h3>Adherence</h3>",
        sched,
        "<h3>Trends</h3>",
        _table(tables.trends, text_cols=2),
        *(
            f"<figure>{fig}<figcaption>{escape(cap)}</figcaption></figure>"
            for fig, cap in zip(figures, captions, strict=True)
        ),
        "<h4>Per exercise</h4>",
        _table(tables.exercise_trends),
        "<h3>Sessions</h3>",
        _table(
            tables.sessions,
            text_cols=2,
            marked={len(tables.sessions.head) - 1: "stopped"},
        ),
        "<h3>Exercises</h3>",
        _table(tables.exercises, text_cols=2),
        "<h3>Safety events and pain</h3>",
        _table(tables.safety) if tables.safety.rows else "<p>No safety rule changed a set.</p>",
        _table(tables.pain) if tables.pain.rows else "<p>No pain was heard.</p>",
        "</section>",
    ]
    return "".join(body)


def progress_html(
    patients: list[PatientProgress], files: list[str], titles: Mapping[str, str]
) -> str:
    """The whole report: one section per patient; ``titles``: exercise titles by id."""
    listed = "".join(f"<li><code>{escape(f)}</code></li>" for f in files)
    return "".join(
        [
            '<!DOCTYPE html><html lang="en"><head><meta charset="utf-8">',
            '<meta name="viewport" content="width=device-width, initial-scale=1">',
            "<title>Patient progress</title>",
            f"<style>{_CSS}</style></head><body>",
            "<h1>Patient progress</h1>",
            f"<p>{len(patients)} patient(s), from the session logs:</p><ul>{listed}</ul>",
            "<p>Reps and exertion are what the robot counted and heard; sets skipped by a "
            "safety rule are counted apart. Trends are least-squares lines over the sessions "
            "(first and last are the line's values); a change smaller than the threshold in "
            "<code>progress.json</code> is called about the same.</p>",
            *(_patient(p, titles) for p in patients),
            "</body></html>\n",
        ]
    )

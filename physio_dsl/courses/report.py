"""A course's report: summary.json, one row per (course, session), a trajectory figure and
report.md with the time to progression; every file written atomically."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path
from typing import Any

import numpy as np

from ..atomic import write_file_atomic, write_text_atomic
from ..sim.course import CourseResult
from ..sim.records import records_to_jsonl

__all__ = ["course_summary", "write_course_report"]


def _mean(values: np.ndarray) -> list[float | None]:
    """Per-session means over the courses that attended (None where none did)."""
    out: list[float | None] = []
    for k in range(values.shape[1]):
        col = values[:, k]
        col = col[~np.isnan(col)]
        out.append(round(float(col.mean()), 4) if col.size else None)
    return out


def course_summary(result: CourseResult) -> dict[str, Any]:
    """Every number of the report, JSON-ready."""
    spec = result.bundle.course
    first = result.first_progression()
    progressed = first[first > 0]
    n = result.n_courses
    stages = [s.plan.name for s in result.bundle.stages]
    share = [
        [round(float(np.mean(result.stage[:, k] == s)), 4) for k in range(result.days.shape[0])]
        for s in range(len(stages))
    ]
    events = result.event
    return {
        "course": spec.name,
        "title": spec.title,
        "file": str(result.bundle.path),
        "patient": result.bundle.patient.id,
        "stages": stages,
        "policy": result.policy,
        "seed": result.seed,
        "courses": n,
        "sessions": int(result.days.shape[0]),
        "days": result.days.tolist(),
        "attended_share": round(float(result.attended.mean()), 4),
        "progressed_share": round(float(progressed.size / n), 4),
        "sessions_to_progression": {
            "median": float(np.median(progressed)) if progressed.size else None,
            "mean": round(float(progressed.mean()), 3) if progressed.size else None,
            "counts": {int(v): int((progressed == v).sum()) for v in np.unique(progressed)},
        },
        "regressions": int(sum(1 for e in events.ravel() if e == "regressed")),
        "final_stage_share": [
            round(float(np.mean(result.stage[:, -1] == s)), 4) for s in range(len(stages))
        ],
        "per_session": {
            "capacity": _mean(result.capacity),
            "carried_pe": _mean(np.where(result.attended, result.carried_pe, np.nan)),
            "baseline_reps": _mean(result.baseline),
            "instructed_reps": _mean(result.instructed),
            "mean_pe": _mean(result.mean_pe),
            "achieved_percent": _mean(result.achieved_percent),
            "reward": _mean(result.reward),
            "stage_share": share,
        },
    }


def _rows_csv(result: CourseResult) -> str:
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow(
        [
            "course",
            "session",
            "day",
            "stage",
            "attended",
            "pattern",
            "capacity",
            "carried_pe",
            "mean_baseline_reps",
            "mean_instructed_reps",
            "mean_pe",
            "achieved_percent",
            "reward",
            "event",
        ]
    )
    names = [p.id for p in result.bundle.patterns]
    stages = [s.plan.name for s in result.bundle.stages]

    def num(x: float) -> str:
        return "" if np.isnan(x) else f"{x:.6g}"

    for c in range(result.n_courses):
        for k in range(result.days.shape[0]):
            w.writerow(
                [
                    c,
                    k + 1,
                    int(result.days[k]),
                    stages[int(result.stage[c, k])],
                    bool(result.attended[c, k]),
                    names[int(result.pattern[c, k])],
                    num(result.capacity[c, k]),
                    num(result.carried_pe[c, k]) if result.attended[c, k] else "",
                    num(result.baseline[c, k]),
                    num(result.instructed[c, k]),
                    num(result.mean_pe[c, k]),
                    num(result.achieved_percent[c, k]),
                    num(result.reward[c, k]),
                    result.event[c, k] or "",
                ]
            )
    return out.getvalue()


def _figure(summary: dict[str, Any], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    per = summary["per_session"]
    x = np.arange(1, summary["sessions"] + 1)

    def arr(key: str) -> np.ndarray:
        return np.array([np.nan if v is None else v for v in per[key]], dtype=float)

    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    axes[0].plot(x, arr("baseline_reps"), "--", label="capacity (baseline reps)")
    axes[0].plot(x, arr("instructed_reps"), "-", label="instructed reps")
    axes[0].set_ylabel("reps per set")
    axes[0].legend(loc="best")
    axes[1].plot(x, arr("mean_pe"), "-o", markersize=3)
    axes[1].set_ylabel("mean heard PE (CR10)")
    for s, name in enumerate(summary["stages"]):
        axes[2].plot(x, per["stage_share"][s], label=name)
    axes[2].set_ylabel("share of patients")
    axes[2].set_xlabel("session")
    axes[2].legend(loc="best")
    fig.suptitle(
        f"{summary['course']}: {summary['courses']} simulated courses, {summary['policy']}"
    )
    fig.tight_layout()
    write_file_atomic(path, lambda tmp: fig.savefig(tmp, format="png", dpi=110))
    plt.close(fig)


def _markdown(summary: dict[str, Any]) -> str:
    s = summary
    steps = s["sessions_to_progression"]
    counts = ", ".join(f"after session {k}: {v}" for k, v in steps["counts"].items()) or "none"
    per = s["per_session"]

    def first_last(key: str) -> str:
        vals = [v for v in per[key] if v is not None]
        return f"{vals[0]:.2f} → {vals[-1]:.2f}" if vals else "-"

    progressed = (
        f"{s['progressed_share']:.0%} of patients progressed to {s['stages'][1]} "
        f"(median after session {steps['median']:g})"
        if len(s["stages"]) > 1 and steps["median"] is not None
        else "no patient progressed"
    )
    return "\n".join(
        [
            f"# {s['title'] or s['course']}",
            "",
            f"{s['courses']} simulated courses of {s['sessions']} sessions for `{s['patient']}` "
            f"({s['file']}), policy `{s['policy']}`, seed {s['seed']}; stages: "
            f"{' → '.join(s['stages'])}. {s['attended_share']:.0%} of sessions were attended.",
            "",
            f"**Progression.** {progressed}. Sessions after which patients first progressed: "
            f"{counts}. Regressions: {s['regressions']}. At the last session: "
            + ", ".join(
                f"{name} {share:.0%}"
                for name, share in zip(s["stages"], s["final_stage_share"], strict=True)
            )
            + ".",
            "",
            "**Trajectory** (first → last session, means over the patients who attended): "
            f"capacity scale {first_last('capacity')}, "
            f"baseline reps {first_last('baseline_reps')}, "
            f"instructed reps {first_last('instructed_reps')}, heard PE {first_last('mean_pe')}; "
            f"PE carried from the previous session (what a `last_session_pe` state feature "
            f"sees) {first_last('carried_pe')}.",
            "",
            "![capacity, instructed reps, PE and stage per session](trajectory.png)",
            "",
            "Files: `summary.json` (every number), `sessions.csv` (one row per course and "
            "session).",
            "",
        ]
    )


def write_course_report(result: CourseResult, folder: Path) -> dict[str, Any]:
    """Write the course's report into ``folder`` (created); return the summary."""
    folder.mkdir(parents=True, exist_ok=True)
    summary = course_summary(result)
    write_text_atomic(folder / "summary.json", json.dumps(summary, indent=2) + "\n")
    write_text_atomic(folder / "sessions.csv", _rows_csv(result))
    if result.sets:  # physio course --sets: what physio progress reads
        ordered = sorted(result.sets, key=lambda r: (r["course"], r["session"], r["set"]))
        write_text_atomic(folder / "sets.jsonl", "".join(records_to_jsonl(ordered)))
    _figure(summary, folder / "trajectory.png")
    write_text_atomic(folder / "report.md", _markdown(summary))
    return summary

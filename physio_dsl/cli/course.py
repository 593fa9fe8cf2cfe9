"""``physio course``: simulate a rehabilitation course and write its report."""

from __future__ import annotations

from pathlib import Path

from ..courses.report import write_course_report
from ..courses.simulate import simulate_course
from ..loader.course import load_course
from .console import say


def course(
    path: Path,
    out: Path,
    courses: int | None,
    seed: int | None,
    policy: str | None,
    sets: bool = False,
) -> None:
    """Simulate the course's patients and write ``out/<course name>/`` (``sets``: with
    ``sets.jsonl``, every attended session's sets)."""
    bundle = load_course(path)
    result = simulate_course(bundle, courses=courses, seed=seed, policy=policy, keep_sets=sets)
    folder = out / bundle.course.name
    summary = write_course_report(result, folder)
    steps = summary["sessions_to_progression"]
    when = f", median after session {steps['median']:g}" if steps["median"] is not None else ""
    say(
        f"{summary['courses']} course(s) x {summary['sessions']} sessions, policy "
        f"{summary['policy']}, seed {summary['seed']}: {summary['progressed_share']:.0%} "
        f"progressed{when}; {summary['regressions']} regression(s) -> {folder}"
    )

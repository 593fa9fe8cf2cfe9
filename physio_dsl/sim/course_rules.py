"""The rules between a course's sessions: progression, regression, fatigue and capacity.

Plain arithmetic on one session's summary, so the rules can be checked by hand; the
course simulator applies them to every simulated patient after every session.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..schema.course import CourseSpec

__all__ = ["SessionSummary", "StageStep", "next_stage", "capacity_on"]


@dataclass(frozen=True)
class SessionSummary:
    """What the robot saw of one session: its mean heard exertion and counted reps."""

    mean_pe: float  # NaN when no score was heard
    achieved_percent: float  # counted reps over instructed reps of the played sets, x 100


@dataclass(frozen=True)
class StageStep:
    """Where a patient is after a session."""

    stage: int  # 0-based
    streak: int  # consecutive qualifying sessions at this stage
    event: str | None  # "progressed", "regressed" or None


def next_stage(
    course: CourseSpec, stage: int, streak: int, session: SessionSummary, n_stages: int
) -> StageStep:
    """The stage after ``session``: regress on high exertion or a drop, progress after
    ``progression.sessions`` qualifying sessions in a row, else stay.

    Regression is checked first: a session both over the exertion limit and qualifying
    cannot happen (the limits are ordered), but a drop in reps always regresses.
    """
    pe, done = session.mean_pe, session.achieved_percent
    heard = not math.isnan(pe)
    back = course.regression
    if (heard and pe >= back.pe_at_least) or done < back.achieved_below_percent:
        if stage > 0:
            return StageStep(stage - 1, 0, "regressed")
        return StageStep(stage, 0, None)
    rule = course.progression
    qualifies = heard and pe <= rule.pe_at_most and done >= rule.achieved_at_least_percent
    streak = streak + 1 if qualifies else 0
    if streak >= rule.sessions and stage + 1 < n_stages:
        return StageStep(stage + 1, 0, "progressed")
    return StageStep(stage, streak, None)


def capacity_on(course: CourseSpec, day: int, gap_days: float, last_mean_pe: float) -> float:
    """The capacity scale of a session on ``day``: the slow gain or loss over the weeks,
    times the fatigue carried from a session ``gap_days`` before (mean PE ``last_mean_pe``;
    NaN or an infinite gap: none)."""
    growth = (1.0 + course.gain_per_week) ** (day / 7.0)
    fatigue = 1.0
    tired = course.fatigue
    if gap_days <= tired.within_days and not math.isnan(last_mean_pe):
        fatigue = 1.0 - tired.carry * last_mean_pe / 10.0
    return growth * fatigue

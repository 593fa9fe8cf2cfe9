"""A rehabilitation course: one patient's sessions over weeks, and the rules between them.

The sessions are the plans of ``stages`` (for example an assistive/active plan, then an
active/resistive one); progression and regression rules move a patient between stages.
Each session draws its daily pattern; fatigue carries over between close sessions, the
patient's capacity changes slowly over the weeks, and some sessions are missed. The course
is simulated session by session through the same per-set step as a single session.
"""

from typing import Literal

from pydantic import Field, ValidationInfo, field_validator

from .common import BorgScore, RunDocument, StrictModel

__all__ = ["CourseSpec", "Progression", "Regression", "Fatigue", "CourseEvaluate"]


class Progression(StrictModel):
    """When the patient moves on to the next stage."""

    sessions: int = Field(default=2, ge=1, le=20)
    """Consecutive completed sessions that qualify (the last this many)."""
    pe_at_most: BorgScore = 4.0
    """A session qualifies when its mean heard exertion is at or below this ..."""
    achieved_at_least_percent: float = Field(default=90.0, ge=0.0, le=100.0)
    """... and the reps counted were at least this percentage of those instructed."""


class Regression(StrictModel):
    """When the patient goes back a stage."""

    pe_at_least: BorgScore = 8.0
    """A session whose mean heard exertion is at or above this ..."""
    achieved_below_percent: float = Field(default=60.0, ge=0.0, le=100.0)
    """... or whose counted reps fell below this percentage of those instructed (a drop)."""


class Fatigue(StrictModel):
    """Fatigue carried from one session into the next when they are close."""

    within_days: int = Field(default=1, ge=0, le=14)
    """Sessions this many days apart or closer carry fatigue over."""
    carry: float = Field(default=0.1, ge=0.0, le=0.9)
    """The next session's capacity falls by ``carry`` x (the last session's mean exertion /
    10)."""


class CourseEvaluate(StrictModel):
    """How the course is simulated."""

    courses: int = Field(default=200, ge=1, le=100_000)
    """Simulated patients, each following the whole course."""
    seed: int = Field(default=0, ge=0, le=2**63 - 1)
    """Seed; the same seed gives bit-identical courses."""
    policy: str = Field(default="heuristic", min_length=1, max_length=500)
    """A built-in policy (fixed, random, heuristic, oracle, belief) or a trained policy
    folder; it instructs every session."""


class CourseSpec(RunDocument):
    """One patient's rehabilitation course: sessions over weeks, stages and rules."""

    kind: Literal["course"]
    """Document type; always ``course``."""
    patient: str = Field(min_length=1, max_length=500)
    """The patient: an id (looked up like a plan's patients) or a patient file, relative
    to this course file."""
    patterns: list[str] = Field(min_length=1, max_length=50)
    """Daily patterns drawn for each session (uniformly): ids or files or folders."""
    stages: list[str] = Field(min_length=1, max_length=10)
    """Plan files in progression order, relative to this course file."""
    start_stage: int = Field(default=1, ge=1, le=10)
    """The stage (1-based) the course starts at."""
    weeks: int = Field(ge=1, le=52)
    """Length of the course in weeks."""
    days: list[int] = Field(default_factory=lambda: [0, 2, 4], min_length=1, max_length=7)
    """Days of the week (0 = Monday) with a session: [0, 2, 4] is three a week."""
    progression: Progression = Field(default_factory=Progression)
    """When the patient moves to the next stage."""
    regression: Regression = Field(default_factory=Regression)
    """When the patient goes back a stage."""
    fatigue: Fatigue = Field(default_factory=Fatigue)
    """Fatigue carried over between close sessions."""
    gain_per_week: float = Field(default=0.0, ge=-0.5, le=0.5)
    """Slow change of capacity: x (1 + gain) per week (negative: loss)."""
    missed_rate: float = Field(default=0.0, ge=0.0, le=0.9)
    """Probability that a session is missed."""
    evaluate: CourseEvaluate = Field(default_factory=CourseEvaluate)
    """How many courses to simulate, the seed and the policy."""

    @field_validator("days")
    @classmethod
    def _weekdays(cls, days: list[int]) -> list[int]:
        if any(not 0 <= d <= 6 for d in days):
            raise ValueError(f"days are weekdays 0 (Monday) to 6 (Sunday), got {days}")
        if sorted(set(days)) != days:
            raise ValueError(f"days must be different and in order, got {days}")
        return days

    @field_validator("start_stage")
    @classmethod
    def _stage_exists(cls, start: int, info: ValidationInfo) -> int:
        stages = info.data.get("stages")
        if stages is not None and start > len(stages):
            raise ValueError(f"start_stage {start} but the course has {len(stages)} stage(s)")
        return start

    def session_days(self) -> list[int]:
        """The day number (0-based, from the course's first Monday) of every session."""
        return [7 * w + d for w in range(self.weeks) for d in self.days]

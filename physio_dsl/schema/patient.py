"""Patient profiles: exertion tolerance, the PE mapping's anchors, noise and verbal answers."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, field_validator, model_validator

from .common import Slug, StrictModel, ToleranceId

__all__ = ["PEAnchors", "AnswerBand", "PainReports", "PatientProfile"]


class PEAnchors(StrictModel):
    """Anchors of the perceived-exertion (Borg CR10) mapping from the rep difference.

    With ``d = instructed - baseline``: ``d = 0`` gives ``optimal``; over by ``d`` reps
    gives ``over_1rep + (maximum - over_1rep)(d - 1)/(saturation_reps - 1)``; under by
    ``d`` reps gives ``under_1rep - (under_1rep - minimum)(d - 1)/(saturation_reps - 1)``;
    from ``saturation_reps`` on, the scale's extreme.
    """

    under_1rep: float = Field(ge=0.0, le=10.0)
    """PE when the robot instructs one rep fewer than the patient could do (Table I, under)."""
    over_1rep: float = Field(ge=0.0, le=10.0)
    """PE when the robot instructs one rep more than the patient could do (Table I, over)."""
    saturation_reps: int = Field(default=5, ge=2, le=50)
    """Rep difference at which PE reaches the scale's extreme (the paper: 5)."""
    optimal: float = Field(default=3.0, ge=0.0, le=10.0)
    """PE when the instruction matches the patient's capacity exactly (the paper: 3.0)."""
    minimum: float = Field(default=0.0, ge=0.0, le=10.0)
    """Bottom of the scale, reached when far under-exerted (Borg CR10: 0)."""
    maximum: float = Field(default=10.0, ge=0.0, le=10.0)
    """Top of the scale, reached when far over-exerted (Borg CR10: 10)."""

    @model_validator(mode="after")
    def _ordered(self) -> PEAnchors:
        if not (self.minimum <= self.under_1rep <= self.optimal <= self.over_1rep <= self.maximum):
            raise ValueError(
                "PE anchors must satisfy minimum <= under_1rep <= optimal <= over_1rep <= "
                f"maximum, got {self.minimum} / {self.under_1rep} / {self.optimal} / "
                f"{self.over_1rep} / {self.maximum}"
            )
        return self


class AnswerBand(StrictModel):
    """What a patient says when their PE falls in a band (used in walkthroughs)."""

    up_to: float = Field(ge=0.0, le=10.0)
    """Upper end of the band (inclusive) on the Borg CR10 scale."""
    label: str = Field(min_length=1, max_length=60)
    """Borg CR10 verbal label for the band, e.g. ``moderate``."""
    answers: list[str] = Field(min_length=1, max_length=50)
    """Things the patient might say, chosen at random when asked about exertion."""


class PainReports(StrictModel):
    """How often the simulated patient reports pain when the robot asks about exertion.

    Each answer independently reports a strong pain with probability ``strong_rate``,
    else a pain mentioned with probability ``mentioned_rate``, else none. The pain does
    not change the set's exertion or reward: it is what the patient says, which the
    plan's ``stop_if_pain`` acts on.
    """

    mentioned_rate: float = Field(default=0.0, ge=0.0, le=1.0)
    """Probability that an answer mentions a pain (a twinge, an ache)."""
    strong_rate: float = Field(default=0.0, ge=0.0, le=1.0)
    """Probability that an answer reports a strong pain (sharp, "killing me")."""
    body_part: str = Field(default="shoulder", min_length=1, max_length=40)
    """Where the patient says it hurts, in their answers (upper-limb exercises: shoulder)."""

    @model_validator(mode="after")
    def _at_most_certain(self) -> PainReports:
        if self.mentioned_rate + self.strong_rate > 1.0:
            raise ValueError(
                "mentioned_rate + strong_rate is the chance an answer reports pain: at most 1, "
                f"got {self.mentioned_rate} + {self.strong_rate}"
            )
        return self


class PatientProfile(StrictModel):
    """A simulated patient: exertion tolerance group, PE mapping, noise and answer bank."""

    kind: Literal["patient"]
    """Document type; always ``patient``."""
    id: Slug
    """Identifier used in reports, e.g. ``low_performer``."""
    title: str = Field(default="", max_length=200)
    """Human-readable name."""
    description: str = Field(default="", max_length=2000)
    """Who this patient is, in plain words."""
    tolerance: ToleranceId
    """Exertion tolerance group: ``low``, ``average`` or ``high`` (paper Table I)."""
    ability: int | None = Field(default=None, ge=1, le=6)
    """Ability level 1-6 if known (1-3: assistive/active phases, 4-6: active/resistive)."""
    pe: PEAnchors
    """Anchors of the perceived-exertion mapping."""
    noise_sd: float = Field(default=0.5, ge=0.0, le=10.0)
    """Standard deviation, in reps, of the Gaussian noise on each set's baseline reps."""
    answers: list[AnswerBand] = Field(default_factory=list, max_length=20)
    """Verbal answers per PE band, ascending by ``up_to``; the last band must reach 10."""
    pain: PainReports | None = None
    """How often the patient reports pain when asked (default: never)."""

    @field_validator("answers")
    @classmethod
    def _bands_cover_scale(cls, bands: list[AnswerBand]) -> list[AnswerBand]:
        if not bands:
            return bands
        ups = [b.up_to for b in bands]
        if any(b <= a for a, b in zip(ups, ups[1:], strict=False)):
            raise ValueError(f"answer bands must be in increasing up_to order, got {ups}")
        if ups[-1] < 10.0:
            raise ValueError(f"the last answer band must reach 10 (up_to: 10), got {ups[-1]}")
        return bands

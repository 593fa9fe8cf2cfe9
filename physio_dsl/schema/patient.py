"""Patient profiles: exertion tolerance, the PE mapping's anchors, noise and verbal answers."""

from typing import Any, Literal, Self

from pydantic import Field, field_validator, model_validator

from .borg import BORG_WORDS, borg_words
from .common import BorgScore, LibraryDocument, StrictModel, ToleranceId, closest_hint

__all__ = ["PEAnchors", "AnswerBand", "PainReports", "ROMDecline", "PatientProfile"]


class PEAnchors(StrictModel):
    """Anchors of the perceived-exertion (Borg CR10) mapping from the rep difference.

    With ``d = instructed - baseline``: ``d = 0`` gives ``optimal``; over by ``d`` reps
    gives ``over_1rep + (maximum - over_1rep)(d - 1)/(saturation_reps - 1)``; under by
    ``d`` reps gives ``under_1rep - (under_1rep - minimum)(d - 1)/(saturation_reps - 1)``;
    from ``saturation_reps`` on, the scale's extreme.
    """

    under_1rep: BorgScore
    """PE when the robot instructs one rep fewer than the patient could do (Table I, under)."""
    over_1rep: BorgScore
    """PE when the robot instructs one rep more than the patient could do (Table I, over)."""
    saturation_reps: int = Field(default=5, ge=2, le=50)
    """Rep difference at which PE reaches the scale's extreme (the paper: 5)."""
    optimal: BorgScore = 3.0
    """PE when the instruction matches the patient's capacity exactly (the paper: 3.0)."""
    minimum: BorgScore = 0.0
    """Bottom of the scale, reached when far under-exerted (Borg CR10: 0)."""
    maximum: BorgScore = 10.0
    """Top of the scale, reached when far over-exerted (Borg CR10: 10)."""

    @model_validator(mode="after")
    def _ordered(self) -> Self:
        if not (self.minimum <= self.under_1rep <= self.optimal <= self.over_1rep <= self.maximum):
            raise ValueError(
                "PE anchors must satisfy minimum <= under_1rep <= optimal <= over_1rep <= "
                f"maximum, got {self.minimum} / {self.under_1rep} / {self.optimal} / "
                f"{self.over_1rep} / {self.maximum}"
            )
        return self


class AnswerBand(StrictModel):
    """What a simulated patient says when a set felt as one Borg CR10 band names it.

    The band's scores are those the one Borg table (:mod:`physio_dsl.schema.borg`) gives
    these words, so the answer always says what the robot's label says; its wording is the
    patient file's own. Answers say how much effort a set took, in effort words: pain is a
    different question, and an exertion answer is read as effort.
    """

    label: str = Field(json_schema_extra={"enum": list(BORG_WORDS)})
    """The band, by its Borg CR10 words: ``nothing at all``, ``very, very light``, ``very
    light``, ``light``, ``moderate``, ``somewhat hard``, ``hard``, ``very hard`` or
    ``maximal``."""
    answers: list[str] = Field(min_length=1, max_length=50)
    """Things the patient might say about a set in this band (one is picked per set)."""

    @model_validator(mode="before")
    @classmethod
    def _old_upper_end(cls, data: Any) -> Any:
        # Profiles written before the bands were the table's gave each an upper end; the
        # label names the band now (physio validate warns to remove up_to).
        if isinstance(data, dict) and "up_to" in data:
            return {k: v for k, v in data.items() if k != "up_to"}
        return data

    @field_validator("label")
    @classmethod
    def _borg_words(cls, label: str) -> str:
        if label not in BORG_WORDS:
            same = [w for w in BORG_WORDS if w == label.strip().lower()]
            hint = closest_hint(label, BORG_WORDS, likely=same)
            raise ValueError(
                f"label must be Borg CR10 words, got {label!r}{hint} (one of: "
                f"{', '.join(BORG_WORDS)})"
            )
        return label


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
    def _at_most_certain(self) -> Self:
        if self.mentioned_rate + self.strong_rate > 1.0:
            raise ValueError(
                "mentioned_rate + strong_rate is the chance an answer reports pain: at most 1, "
                f"got {self.mentioned_rate} + {self.strong_rate}"
            )
        return self


class ROMDecline(StrictModel):
    """How the patient's range of motion (ROM) falls when a set over-exerts them.

    An assumption, not a measurement (docs/model.md, "Range of motion"): a set's true ROM
    is ``full_deg x (1 - per_pe x max(0, PE - onset_pe))``, so it stays full up to the
    onset and falls linearly with each CR10 point of the set's true PE above it; what the
    robot measures adds a Gaussian error of ``measure_sd_deg`` (its own random stream,
    so declaring it moves no other draw). Declaring ``rom: {}`` takes every default.
    """

    full_deg: float = Field(default=120.0, gt=0.0, le=360.0)
    """ROM in degrees of a set done without over-exertion (assumed: 120, a shoulder
    abduction or flexion of an older adult in rehabilitation)."""
    onset_pe: BorgScore = 5.0
    """The true PE above which ROM falls (assumed: 5, 'hard' on Borg CR10)."""
    per_pe: float = Field(default=0.06, ge=0.0, le=1.0)
    """The fraction of ``full_deg`` lost per CR10 point above ``onset_pe`` (assumed: 0.06,
    so a PE of 10 keeps 70% of the range)."""
    measure_sd_deg: float = Field(default=3.0, ge=0.0, le=90.0)
    """Standard deviation in degrees of the robot's ROM measurement of a set (assumed: 3,
    the per-set mean of repetitions each measured within about 5 degrees)."""

    @model_validator(mode="after")
    def _stays_positive(self) -> Self:
        if self.per_pe * (10.0 - self.onset_pe) >= 1.0:
            raise ValueError(
                "per_pe x (10 - onset_pe) is the range lost at PE 10: below 1, got "
                f"{self.per_pe} x (10 - {self.onset_pe})"
            )
        return self


class PatientProfile(LibraryDocument):
    """A simulated patient: exertion tolerance group, PE mapping, noise and answer bank."""

    kind: Literal["patient"]
    """Document type; always ``patient``."""
    tolerance: ToleranceId
    """Exertion tolerance group: ``low``, ``average`` or ``high`` (paper Table I)."""
    ability: int | None = Field(default=None, ge=1, le=6)
    """Ability level 1-6 if known (1-3: assistive/active phases, 4-6: active/resistive)."""
    pe: PEAnchors
    """Anchors of the perceived-exertion mapping."""
    noise_sd: float = Field(default=0.5, ge=0.0, le=10.0)
    """Standard deviation, in reps, of the Gaussian noise on each set's baseline reps."""
    answers: list[AnswerBand] = Field(default_factory=lambda: [], max_length=len(BORG_WORDS))
    """What the patient says when asked about exertion, per Borg CR10 band, lowest first; a
    band left out is answered with its words ("It felt very hard.")."""
    pain: PainReports | None = None
    """How often the patient reports pain when asked (default: never)."""
    rom: ROMDecline | None = None
    """How the patient's range of motion falls with over-exertion (default: not
    simulated, no ROM is measured)."""

    @field_validator("answers")
    @classmethod
    def _bands_in_scale_order(cls, bands: list[AnswerBand]) -> list[AnswerBand]:
        labels = [b.label for b in bands]
        twice = sorted({w for w in labels if labels.count(w) > 1})
        if twice:
            raise ValueError(f"each Borg band is answered once, got {', '.join(twice)} twice")
        if labels != sorted(labels, key=BORG_WORDS.index):
            raise ValueError(
                "answer bands must be in the scale's order, lowest first: "
                + ", ".join(w for w in BORG_WORDS if w in labels)
            )
        return bands

    def answers_for(self, score: float) -> list[str]:
        """What the patient may say about a set that felt ``score`` (its Borg band's
        answers; none when the profile leaves that band out)."""
        words = borg_words(score)
        return next((b.answers for b in self.answers if b.label == words), [])

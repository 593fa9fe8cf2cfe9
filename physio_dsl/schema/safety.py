"""Clinical safety limits of a plan: what no policy, learner or operator may instruct.

The limits are enforced in the one per-set step (``physio_dsl.kernels.safety``); this
module only says what a clinician may declare and rejects limits that contradict each
other. The rule names here are the ones logged in the ``shield`` column.
"""

import re
from typing import Annotated, Literal

from pydantic import Field, ValidationInfo, field_validator

from .common import MAX_REPS, BorgScore, StrictModel

__all__ = [
    "PAIN_LEVELS",
    "SHIELD_RULES",
    "EaseOff",
    "HighPeLimit",
    "RepChange",
    "SafetySpec",
    "change_of",
]

# Rule names in the order of their kernel codes (0 = the shield changed nothing).
SHIELD_RULES: tuple[str, ...] = (
    "max_reps",
    "min_reps",
    "max_increase",
    "max_decrease",
    "ease_off_after",
    "stop_if_pe_at_least",
    "max_sets_at_high_pe",
    "confirmed_override",
    "stop_if_pain",
)

# The pain levels a reading reports, in order (physio_dsl.perception.pain): a rule on
# ``mentioned`` also fires on ``strong``. Their index is the kernels' pain code.
PAIN_LEVELS: tuple[str, ...] = ("none", "mentioned", "strong")

_PERCENT = re.compile(r"^\s*(\d+(?:\.\d+)?)\s*%\s*$")

RepChange = Annotated[
    int | str,
    Field(
        description="Whole reps (e.g. 2) or a percentage of the previous instruction (e.g. '20%')."
    ),
]


def change_of(value: int | str) -> tuple[int, float]:
    """(reps, fraction) of a declared change: exactly one is set, the other is -1."""
    if isinstance(value, int):
        return value, -1.0
    match = _PERCENT.match(value)
    assert match is not None  # validated
    return -1, float(match.group(1)) / 100.0


def _check_change(value: int | str, what: str, most_percent: float) -> int | str:
    if isinstance(value, bool):
        raise ValueError(f"{what} must be whole reps or a percentage such as '20%'")
    if isinstance(value, int):
        if not 0 <= value <= MAX_REPS:
            raise ValueError(f"{what} in reps must be between 0 and {MAX_REPS}, got {value}")
        return value
    match = _PERCENT.match(value)
    if match is None:
        raise ValueError(
            f"{what} must be whole reps (e.g. 2) or a percentage such as '20%', got '{value}'"
        )
    percent = float(match.group(1))
    if percent > most_percent:
        raise ValueError(f"{what} must be at most {most_percent:g}%, got {value.strip()}")
    return value


class EaseOff(StrictModel):
    """Ease off after the patient fell short several sets running."""

    below_percent: float = Field(gt=0.0, le=100.0)
    """A set falls short when the reps counted are below this percentage of the reps
    instructed."""
    sets: int = Field(ge=1, le=20)
    """After this many short sets in a row, the next set asks for no more than the reps
    last counted."""


class HighPeLimit(StrictModel):
    """End the session after too many sets reported at high exertion."""

    pe_at_least: BorgScore
    """A reported Borg CR10 score at or above this counts as a set at high exertion."""
    sets: int = Field(ge=1, le=60)
    """After this many sets at high exertion the session stops."""


class SafetySpec(StrictModel):
    """Limits on every instruction, whichever policy or person chose it.

    Applied in this order, each on the result of the one before: ending the session or
    the block (pain before exertion), then the change from the previous instruction
    (``max_increase``, ``max_decrease``), then the easing rules (a rest after pain or high
    exertion, ``ease_off_after``), then the absolute ``min_reps`` / ``max_reps``, which
    always hold.
    """

    min_reps: int | None = Field(default=None, ge=1, le=MAX_REPS)
    """Fewest reps any set may be instructed."""
    max_reps: int | None = Field(default=None, ge=1, le=MAX_REPS)
    """Most reps any set may be instructed."""
    max_increase: RepChange | None = None
    """Most a set may ask above the previous instruction: reps or a percentage of it. At a
    block change the previous instruction is first scaled to the new block's goal."""
    max_decrease: RepChange | None = None
    """Most a set may ask below the previous instruction (reps or a percentage up to 100%);
    the easing rules may go lower."""
    stop_if_pe_at_least: BorgScore | None = None
    """A reported exertion at or above this makes the robot rest or end the block
    (``on_high_pe``)."""
    on_high_pe: Literal["rest", "end_block"] | None = None
    """What ``stop_if_pe_at_least`` does: ``rest`` (default: a rest, then no more than the
    previous instruction) or ``end_block`` (the block's remaining sets are skipped)."""
    rest_seconds: int = Field(default=60, ge=0, le=3600)
    """Length of a rest the robot announces, in seconds."""
    ease_off_after: EaseOff | None = None
    """Ease off after the patient fell short several sets running."""
    max_sets_at_high_pe: HighPeLimit | None = None
    """Stop the session after too many sets reported at high exertion."""
    stop_if_pain: Literal["mentioned", "strong"] | None = None
    """Pain heard in an answer at or above this level (``mentioned``: any pain the patient
    reports; ``strong``: a sharp or severe one) makes the robot act (``on_pain``)."""
    on_pain: Literal["stop", "end_block", "rest"] | None = None
    """What ``stop_if_pain`` does: ``stop`` (default: every remaining set is skipped),
    ``end_block`` (the block's remaining sets are skipped) or ``rest`` (a rest, then no
    more than the previous instruction)."""

    @field_validator("max_reps")
    @classmethod
    def _max_not_below_min(cls, value: int | None, info: ValidationInfo) -> int | None:
        low = info.data.get("min_reps")
        if value is not None and low is not None and value < low:
            raise ValueError(
                f"max_reps {value} is below min_reps {low}: no instruction could satisfy both"
            )
        return value

    @field_validator("max_increase", "max_decrease", mode="before")
    @classmethod
    def _fraction_written(cls, value: object, info: ValidationInfo) -> object:
        # 0.2 is neither whole reps nor text: say which text is meant (pydantic's words for
        # the union are "a whole number or text").
        if isinstance(value, float) and not value.is_integer():
            name = info.field_name
            message = (
                f'{name} must be whole reps (e.g. 2) or a percentage in quotes (e.g. "20%"), '
                f"got {value:g}"
            )
            if 0 < value < 1:  # a fraction: 0.2 meant 20%
                message += f'; for {value * 100:g}% write {name}: "{value * 100:g}%"'
            raise ValueError(message)
        return value

    @field_validator("max_increase")
    @classmethod
    def _increase(cls, value: int | str | None) -> int | str | None:
        return None if value is None else _check_change(value, "max_increase", 1000.0)

    @field_validator("max_decrease")
    @classmethod
    def _decrease(cls, value: int | str | None) -> int | str | None:
        return None if value is None else _check_change(value, "max_decrease", 100.0)

    @field_validator("on_high_pe")
    @classmethod
    def _needs_threshold(cls, value: str | None, info: ValidationInfo) -> str | None:
        # A threshold that failed its own check is absent from info.data: it was written,
        # and its problem is already reported (one problem, one message).
        failed = "stop_if_pe_at_least" not in info.data
        if value is not None and not failed and info.data["stop_if_pe_at_least"] is None:
            raise ValueError("on_high_pe needs stop_if_pe_at_least: the exertion that triggers it")
        return value

    @field_validator("on_pain")
    @classmethod
    def _needs_pain_level(cls, value: str | None, info: ValidationInfo) -> str | None:
        if value is not None and info.data.get("stop_if_pain") is None:
            raise ValueError("on_pain needs stop_if_pain: the pain that triggers it")
        return value

    @property
    def pain_action(self) -> str:
        """What pain at ``stop_if_pain`` does: ``on_pain``, or ``stop`` when not given."""
        return self.on_pain or "stop"

    def asks_exertion(self) -> list[str]:
        """The declared rules that need the patient's answer to the exertion question
        (its score, or the pain it reports)."""
        rules = []
        if self.stop_if_pe_at_least is not None:
            rules.append("stop_if_pe_at_least")
        if self.max_sets_at_high_pe is not None:
            rules.append("max_sets_at_high_pe")
        if self.stop_if_pain is not None:
            rules.append("stop_if_pain")
        return rules

"""Daily performance patterns: how a patient's capacity moves across the session.

A pattern is a multiplier curve over the sets of a session. A patient's baseline reps for a
set are ``round_half_up(goal_reps * multiplier + noise)``, floored at 0 (see the patient
profile for the noise). Any number in a curve may instead be a ``{low, high}`` range: a fresh
value is drawn uniformly from it at the start of every simulated session.
"""

from typing import Annotated, Literal, Self

from pydantic import Field, field_validator, model_validator

from .common import LibraryDocument, StrictModel

__all__ = [
    "Range",
    "SetRange",
    "Multiplier",
    "ConstantCurve",
    "LinearCurve",
    "Knot",
    "PiecewiseCurve",
    "DropCurve",
    "PerSetCurve",
    "Curve",
    "PerformancePattern",
]

MAX_MULTIPLIER = 3.0


class Range(StrictModel):
    """A range a value is drawn from, uniformly, once per simulated session."""

    low: float = Field(ge=0.0, le=MAX_MULTIPLIER)
    """Smallest value that can be drawn."""
    high: float = Field(ge=0.0, le=MAX_MULTIPLIER)
    """Largest value that can be drawn."""

    @model_validator(mode="after")
    def _ordered(self) -> Self:
        if self.high < self.low:
            raise ValueError(f"high ({self.high}) must not be below low ({self.low})")
        return self


Multiplier = Annotated[float, Field(ge=0.0, le=MAX_MULTIPLIER)] | Range


class SetRange(StrictModel):
    """A range of set numbers (1-based, inclusive) one is drawn from per session."""

    low: int = Field(ge=1, le=200)
    """Earliest set the event can happen at."""
    high: int = Field(ge=1, le=200)
    """Latest set the event can happen at."""

    @model_validator(mode="after")
    def _ordered(self) -> Self:
        if self.high < self.low:
            raise ValueError(f"high ({self.high}) must not be below low ({self.low})")
        return self


class ConstantCurve(StrictModel):
    """The same multiplier for every set (e.g. struggling day 0.7, good day 1.2)."""

    kind: Literal["constant"]
    """Curve type: one value for the whole session."""
    value: Multiplier
    """Multiplier of the goal reps for every set (1.0 = exactly the goal)."""


class LinearCurve(StrictModel):
    """A straight line from the first set's multiplier to the last set's."""

    kind: Literal["linear"]
    """Curve type: linear from ``start`` (set 1) to ``end`` (last set)."""
    start: Multiplier
    """Multiplier at the first set."""
    end: Multiplier
    """Multiplier at the last set."""


class Knot(StrictModel):
    """One point of a piecewise-linear curve."""

    set: int = Field(ge=1, le=200)
    """Set number (1-based) of this point."""
    value: Multiplier
    """Multiplier at that set."""


class PiecewiseCurve(StrictModel):
    """Straight lines between knots; flat before the first knot and after the last."""

    kind: Literal["piecewise"]
    """Curve type: piecewise linear through ``knots``."""
    knots: list[Knot] = Field(min_length=1, max_length=64)
    """Points of the curve, in increasing set order."""

    @field_validator("knots")
    @classmethod
    def _increasing(cls, knots: list[Knot]) -> list[Knot]:
        sets = [k.set for k in knots]
        if any(b <= a for a, b in zip(sets, sets[1:], strict=False)):
            raise ValueError(f"knot sets must be strictly increasing, got {sets}")
        return knots


class DropCurve(StrictModel):
    """A sudden drop: ``before`` until the drop set, ``after`` from it on (drastic decline)."""

    kind: Literal["drop"]
    """Curve type: a step down (or up) at ``at_set``."""
    before: Multiplier
    """Multiplier before the drop."""
    after: Multiplier
    """Multiplier from the drop set on."""
    at_set: Annotated[int, Field(ge=1, le=200)] | SetRange
    """First set at the new level: a set number, or a ``{low, high}`` range drawn per session."""


class PerSetCurve(StrictModel):
    """An explicit multiplier for every set; the list must be as long as the plan."""

    kind: Literal["per_set"]
    """Curve type: one multiplier per set."""
    values: list[Annotated[float, Field(ge=0.0, le=MAX_MULTIPLIER)]] = Field(
        min_length=1, max_length=200
    )
    """Multipliers for set 1, 2, ... in order."""


Curve = Annotated[
    ConstantCurve | LinearCurve | PiecewiseCurve | DropCurve | PerSetCurve,
    Field(discriminator="kind"),
]


class PerformancePattern(LibraryDocument):
    """A named daily performance pattern (the paper's six are shipped under patients/)."""

    kind: Literal["pattern"]
    """Document type; always ``pattern``."""
    curve: Curve
    """How capacity moves across the session, as a multiplier of the goal reps."""

"""Reward functions: weighted terms from a small library plus restricted expressions.

The shipped default is the paper's Eq. 2:
``0.8 * (achieved / baseline)^2 + 0.2 * (1 - (PE - 3)^2 / alpha)``, clipped to [-1, 1].
"""

from functools import cache
from typing import Annotated, Literal, Self

from pydantic import Field, field_validator, model_validator

from .common import BorgScore, Slug, StrictModel, unique_by
from .expression import ExpressionError, compile_expression

__all__ = [
    "AlphaBand",
    "RepsRatioTerm",
    "PEDeviationTerm",
    "ExpressionTerm",
    "RewardTerm",
    "RewardSpec",
    "PAPER_ALPHA_BANDS",
    "paper_reward",
]


class AlphaBand(StrictModel):
    """One band of the PE-deviation steepness: applies while PE is below / at most a bound."""

    below: BorgScore | None = None
    """The band applies while PE is strictly below this value."""
    at_most: BorgScore | None = None
    """The band applies while PE is at most this value (inclusive)."""
    alpha: float = Field(gt=0.0, le=1000.0)
    """Steepness divisor: larger means a gentler penalty for PE away from the target."""

    @model_validator(mode="after")
    def _one_bound(self) -> Self:
        if self.below is not None and self.at_most is not None:
            raise ValueError("give either 'below' or 'at_most', not both")
        return self

    @property
    def upper(self) -> float:
        """The band's upper bound (infinite for the catch-all last band)."""
        bound = self.below if self.below is not None else self.at_most
        return float("inf") if bound is None else bound


# Paper: alpha = 2 for PE < 2; 3 for 3 <= PE <= 8; 2 for PE > 8. The paper leaves
# 2 <= PE < 3 unstated; we use alpha = 3 there (docs/model.md, "Reward (Eq. 2)").
PAPER_ALPHA_BANDS: tuple[AlphaBand, ...] = (
    AlphaBand(below=2.0, alpha=2.0),
    AlphaBand(at_most=8.0, alpha=3.0),
    AlphaBand(alpha=2.0),
)


class RepsRatioTerm(StrictModel):
    """``(achieved / baseline) ** power``: reward reps achieved relative to capacity."""

    kind: Literal["reps_ratio"]
    """Term type: ratio of achieved to baseline reps (baseline below 1 counts as 1)."""
    name: Slug = "reps"
    """Name of the term in logs (column ``reward_<name>``)."""
    weight: float = Field(ge=-100.0, le=100.0)
    """Weight of the term in the sum (paper: w1 = 0.8)."""
    power: float = Field(default=2.0, gt=0.0, le=10.0)
    """Exponent of the ratio (paper: 2, making high rep counts disproportionately rewarding)."""


class PEDeviationTerm(StrictModel):
    """``1 - (PE - target)^2 / alpha``: keep perceived exertion near the target."""

    kind: Literal["pe_deviation"]
    """Term type: squared PE deviation with banded steepness."""
    name: Slug = "feedback"
    """Name of the term in logs (column ``reward_<name>``)."""
    weight: float = Field(ge=-100.0, le=100.0)
    """Weight of the term in the sum (paper: w2 = 0.2)."""
    target: BorgScore = 3.0
    """The ideal PE (paper: 3, 'moderate')."""
    bands: list[AlphaBand] = Field(default_factory=lambda: list(PAPER_ALPHA_BANDS), min_length=1)
    """Alpha bands in increasing order; the first band whose bound holds applies."""

    @field_validator("bands")
    @classmethod
    def _ordered_bands(cls, bands: list[AlphaBand]) -> list[AlphaBand]:
        uppers = [b.upper for b in bands]
        if any(b < a for a, b in zip(uppers, uppers[1:], strict=False)):
            raise ValueError(f"alpha bands must be in increasing order of bound, got {uppers}")
        if uppers[-1] != float("inf"):
            raise ValueError("the last alpha band must have no bound (it catches every higher PE)")
        return bands


class ExpressionTerm(StrictModel):
    """A term written as a restricted arithmetic expression over the set's quantities."""

    kind: Literal["expression"]
    """Term type: a whitelisted arithmetic expression."""
    name: Slug
    """Name of the term in logs (column ``reward_<name>``)."""
    weight: float = Field(default=1.0, ge=-100.0, le=100.0)
    """Weight of the term in the sum."""
    expr: str = Field(min_length=1, max_length=500)
    """Expression over achieved, baseline, instructed, goal, pe, action, set, n_sets,
    optimal_pe; functions abs, min, max, sqrt, exp, log, clip; ``a if cond else b``."""

    @field_validator("expr")
    @classmethod
    def _parses(cls, expr: str) -> str:
        try:
            compile_expression(expr)
        except ExpressionError as exc:
            raise ValueError(str(exc)) from None
        return expr


RewardTerm = Annotated[
    RepsRatioTerm | PEDeviationTerm | ExpressionTerm, Field(discriminator="kind")
]


class RewardSpec(StrictModel):
    """A per-set reward: the clipped weighted sum of its terms."""

    kind: Literal["reward"] = "reward"
    """Document type; always ``reward``."""
    id: Slug = "paper_eq2"
    """Identifier used in reports."""
    description: str = Field(default="", max_length=2000)
    """What this reward encourages, in plain words."""
    terms: Annotated[list[RewardTerm], unique_by("name", "reward term names must be unique")] = (
        Field(min_length=1, max_length=16)
    )
    """The weighted terms; each is logged per set."""
    clip: tuple[float, float] = (-1.0, 1.0)
    """The sum is clipped to this range (paper: normalised to [-1, 1])."""

    @field_validator("clip")
    @classmethod
    def _clip_ordered(cls, clip: tuple[float, float]) -> tuple[float, float]:
        if clip[1] <= clip[0]:
            raise ValueError(f"clip must be [low, high] with low < high, got {list(clip)}")
        return clip


@cache  # frozen, so one instance serves every plan without a reward of its own
def paper_reward() -> RewardSpec:
    """Return the paper's Eq. 2 (w1 = 0.8, w2 = 0.2, banded alpha, clipped to [-1, 1])."""
    return RewardSpec(
        id="paper_eq2",
        description="Paper Eq. 2: reps achieved relative to capacity, and PE near 3.",
        terms=[
            RepsRatioTerm(kind="reps_ratio", weight=0.8, power=2.0),
            PEDeviationTerm(kind="pe_deviation", weight=0.2, target=3.0),
        ],
    )

"""Sweeps: a declared search over the fields of a policy config, run by ``physio sweep``.

A sweep names a base policy config, the plan its candidates are evaluated on, and a
search space: each entry is a dotted path into the policy config (``algorithm.gamma``,
``state.features[2].window``, ``reward.terms[0].weight``, ``actions.step``) with a range
or a list of choices. Whether each path names a declared field of the base config is
checked by the loader (:func:`physio_dsl.loader.sweep.load_sweep`), which knows the base.
"""

import re
from abc import abstractmethod
from typing import Annotated, Any, Literal, Self

from pydantic import Field, field_validator, model_validator

from .common import Slug, StrictModel, unique_by

__all__ = [
    "FloatParam",
    "IntParam",
    "CategoricalParam",
    "SearchParam",
    "Objective",
    "SamplerSpec",
    "PruningSpec",
    "SweepSpec",
    "MEASURES",
    "parse_path",
    "decode_params",
]

# What a trial can be scored by: the evaluation's summary measures (``physio eval``).
MEASURES: tuple[str, ...] = (
    "mean_episode_reward",
    "eq2_reward",
    "mean_pe",
    "mean_instructed_minus_baseline",
    "shield_activations",
)

_PART = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)((?:\[\d+\])*)")
_INDEX = re.compile(r"\[(\d+)\]")


def parse_path(path: str) -> tuple[str | int, ...]:
    """``state.features[2].bins`` -> ``("state", "features", 2, "bins")``.

    Raises:
        ValueError: when the text is not dotted names with optional ``[index]`` parts.
    """
    out: list[str | int] = []
    for part in path.split("."):
        m = _PART.fullmatch(part)
        if m is None:
            raise ValueError(
                f"'{path}' is not a field path (names joined by '.', list items as [index], "
                "e.g. state.features[2].window)"
            )
        out.append(m.group(1))
        out.extend(int(i) for i in _INDEX.findall(m.group(2)))
    return tuple(out)


class _Param(StrictModel):
    path: str = Field(min_length=1, max_length=200)
    """Dotted path of a declared field of the base policy config, list items as [index]
    (``algorithm.gamma``, ``state.features[2].window``, ``reward.terms[0].weight``)."""

    @field_validator("path")
    @classmethod
    def _parses(cls, path: str) -> str:
        parse_path(path)
        return path


class _RangeParam(_Param):
    """A number between ``low`` and ``high``, uniform or log-uniform. The bounds' type is
    each subclass's (``int`` narrows them); not a generic model, whose every parametrisation
    pydantic makes as a class of its own (5 M instructions of validate's start)."""

    low: float
    """Smallest value tried."""
    high: float
    """Largest value tried."""
    log: bool = False
    """Search on a log scale (both bounds must be positive)."""

    @abstractmethod
    def steps_given(self) -> float | None:
        """The step the sweep asks for, None when it searches every value."""

    @model_validator(mode="after")
    def _range(self) -> Self:
        _check_range(self.low, self.high, self.log, self.steps_given())
        return self


class FloatParam(_RangeParam):
    """A real number between ``low`` and ``high`` (log-uniform with ``log: true``)."""

    type: Literal["float"]
    """Parameter type: a real number."""
    step: float | None = Field(default=None, gt=0.0)
    """Try only multiples of this step above ``low`` (not with ``log``)."""

    def steps_given(self) -> float | None:
        return self.step


class IntParam(_RangeParam):
    """A whole number between ``low`` and ``high`` (inclusive)."""

    low: int
    """Smallest value tried."""
    high: int
    """Largest value tried."""

    type: Literal["int"]
    """Parameter type: a whole number."""
    step: int = Field(default=1, ge=1)
    """Try only every ``step``-th value from ``low`` (must be 1 with ``log``)."""

    def steps_given(self) -> int | None:
        return None if self.step == 1 else self.step


Choice = float | int | str | bool | list[Any] | dict[str, Any]


def _json_text(choice: Choice) -> str:
    import json  # only for a list or mapping choice: most sweeps have none

    return json.dumps(choice, sort_keys=True)


def _shown(choice: Choice) -> str:
    """A choice as text that tells apart what the search tells apart (1, 1.0, true, "1")."""
    return _json_text(choice) if isinstance(choice, list | dict) else repr(choice)


class CategoricalParam(_Param):
    """One of a list of values: numbers, text, true/false, or whole lists and mappings
    (e.g. alternative ``state.features`` lists, or one feature's settings)."""

    type: Literal["categorical"]
    """Parameter type: one of the listed choices."""
    choices: list[Choice] = Field(min_length=1, max_length=100)
    """The values tried (a list or mapping replaces the whole field at the path)."""

    @field_validator("choices")
    @classmethod
    def _distinct(cls, choices: list[Choice]) -> list[Choice]:
        shown = [_shown(c) for c in choices]
        if len(set(shown)) != len(shown):
            raise ValueError("choices must be distinct")
        return choices

    @property
    def structured(self) -> bool:
        """True when a choice is a list or mapping (the search then sees them as JSON
        text, and the results table shows that text)."""
        return any(isinstance(c, list | dict) for c in self.choices)

    def encoded(self) -> list[float | int | str | bool]:
        """The choices as the optimiser sees them: JSON text when structured."""
        if self.structured:
            return [_json_text(c) for c in self.choices]
        return [c for c in self.choices if not isinstance(c, list | dict)]

    def decode(self, value: Any) -> Any:
        """The choice an optimiser's value stands for."""
        if self.structured and isinstance(value, str):
            import json

            return json.loads(value)
        return value


def _check_range(low: float, high: float, log: bool, step: float | None) -> None:
    if high < low:
        raise ValueError(f"high ({high}) must not be below low ({low})")
    if log and low <= 0:
        raise ValueError("a log-scale range needs low > 0")
    if log and step is not None:
        raise ValueError("give either log or step, not both")


SearchParam = Annotated[FloatParam | IntParam | CategoricalParam, Field(discriminator="type")]


class Objective(StrictModel):
    """What a trial is scored by: a measure of its evaluation on the sweep's plan."""

    measure: Literal[
        "mean_episode_reward",
        "eq2_reward",
        "mean_pe",
        "mean_instructed_minus_baseline",
        "shield_activations",
    ] = "mean_episode_reward"
    """The measure (``physio eval``'s): mean episode reward under the plan's reward, the
    paper's Eq. 2 reward (always recorded too), mean PE, mean instructed - baseline reps,
    or how many sets the safety shield changed."""
    direction: Literal["maximize", "minimize"] = "maximize"
    """Whether higher or lower is better."""
    episodes: int | None = Field(default=None, ge=1, le=1_000_000)
    """Evaluation sessions per patient and daily pattern (default: the plan's
    ``evaluate.episodes``)."""
    seed: int | None = Field(default=None, ge=0, le=2**63 - 1)
    """Evaluation seed (default: the plan's ``evaluate.seed``)."""


class SamplerSpec(StrictModel):
    """How Optuna proposes the next trial's values."""

    kind: Literal["tpe", "random"] = "tpe"
    """TPE (tree-structured Parzen estimator) or uniform random search."""
    seed: int = Field(default=0, ge=0, le=2**31 - 1)
    """Sampler seed: the same sweep file and seed propose the same trials."""
    startup_trials: int = Field(default=5, ge=0, le=10_000)
    """TPE only: random trials before TPE starts modelling."""


class PruningSpec(StrictModel):
    """Stopping hopeless trials early (Optuna's MedianPruner).

    A trial is evaluated after each of its seeds (and, with ``fractions``, after a short
    first training); it is stopped when that intermediate score is worse than the median
    of finished trials at the same point.
    """

    kind: Literal["median", "none"] = "median"
    """``median``: Optuna's MedianPruner; ``none``: every trial runs to the end."""
    startup_trials: int = Field(default=5, ge=0, le=10_000)
    """Finished trials needed before any trial is pruned."""
    warmup_steps: int = Field(default=0, ge=0, le=1000)
    """Intermediate evaluations of a trial before it may be pruned."""
    fractions: list[Annotated[float, Field(gt=0.0, lt=1.0)]] = Field(
        default_factory=lambda: [], max_length=8
    )
    """Fractions of the training steps (increasing) at which the first seed is also
    trained and evaluated before full training, e.g. [0.25]: a cheap early look."""

    @field_validator("fractions")
    @classmethod
    def _increasing(cls, fractions: list[float]) -> list[float]:
        if any(b <= a for a, b in zip(fractions, fractions[1:], strict=False)):
            raise ValueError("fractions must be strictly increasing")
        return fractions


def decode_params(space: list[Any], params: dict[str, Any]) -> dict[str, Any]:
    """The field values ``params`` (as the optimiser holds them) stand for."""
    by_path = {p.path: p for p in space}
    return {
        path: by_path[path].decode(v) if isinstance(by_path.get(path), CategoricalParam) else v
        for path, v in params.items()
    }


class SweepSpec(StrictModel):
    """A search over a policy config's declared fields, scored on a plan's evaluation."""

    kind: Literal["sweep"]
    """Document type; always ``sweep``."""
    name: Slug
    """Identifier of the sweep (names the Optuna study)."""
    description: str = Field(default="", max_length=4000)
    """What this sweep looks for, in plain words."""
    base: str = Field(min_length=1)
    """The policy config (relative to this file) whose fields are searched."""
    plan: str = Field(min_length=1)
    """The plan (relative to this file) every candidate is evaluated on."""
    space: Annotated[list[SearchParam], unique_by("path", "each path may be searched once")] = (
        Field(min_length=1, max_length=64)
    )
    """The search space: one entry per searched field."""
    objective: Objective = Field(default_factory=Objective)
    """What a trial is scored by."""
    trials: int = Field(default=20, ge=1, le=100_000)
    """Number of trials (configurations tried)."""
    seeds: list[Annotated[int, Field(ge=0, le=2**63 - 1)]] = Field(
        default_factory=lambda: [0], min_length=1, max_length=64
    )
    """Training seeds of every trial: the trial's score is the mean over them."""
    steps: int | None = Field(default=None, ge=1, le=10_000_000_000)
    """Training steps of every trial (default: the base config's)."""
    parallel: int = Field(default=1, ge=1, le=1024)
    """Trials proposed together and run at the same time (on Ray, in parallel); the
    results do not depend on the backend, only on this number."""
    sampler: SamplerSpec = Field(default_factory=SamplerSpec)
    """How the next trial's values are proposed."""
    pruning: PruningSpec = Field(default_factory=PruningSpec)
    """Stopping hopeless trials early."""

    @field_validator("seeds")
    @classmethod
    def _distinct_seeds(cls, seeds: list[int]) -> list[int]:
        if len(set(seeds)) != len(seeds):
            raise ValueError("seeds must be distinct")
        return seeds

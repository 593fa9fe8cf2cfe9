"""A training problem: a policy config's resolved setup with its model compiled.

The environment, Q-learning, PPO and evaluation all start from the same
:class:`TrainingProblem`, so they see one compiled model (one patient model, one reward,
one state encoding) whichever way a policy is trained or run. This is the one place a
config's ``train`` settings (noise, perception error) are compiled.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from pathlib import Path

from ..loader.training import PolicySource, TrainingSetup, resolve_training
from .compiler import CompiledModel, compile_model

__all__ = ["TrainingProblem", "build_problem"]


@dataclasses.dataclass(frozen=True, kw_only=True)
class TrainingProblem(TrainingSetup):
    """A :class:`~physio_dsl.loader.training.TrainingSetup` with its model compiled."""

    model: CompiledModel


def build_problem(
    policy: PolicySource = None,
    plan: str | Path | None = None,
    patients: Sequence[str | Path] | None = None,
    patterns: Sequence[str | Path] | None = None,
    base_dir: Path | None = None,
) -> TrainingProblem:
    """Resolve a policy config against a plan and cohort (arguments as in
    :func:`physio_dsl.loader.training.resolve_training`) and compile the model it trains on:
    the config's state, actions, ``train.noise_sd`` and ``train.perception``."""
    setup = resolve_training(policy, plan, patients, patterns, base_dir)
    config = setup.config
    model = compile_model(
        setup.plan.plan,
        setup.patients,
        setup.patterns,
        setup.reward,
        config.state,
        config.actions,
        noise_sd=config.train.noise_sd,
        perception=config.train.perception,
    )
    fields = {f.name: getattr(setup, f.name) for f in dataclasses.fields(setup)}
    return TrainingProblem(**fields, model=model)

"""Shared fixtures: the paper problem, the tiny known-answer problem, JIT warm-up once."""

from __future__ import annotations

from pathlib import Path

import pytest

from physio_dsl.compile.training import TrainingProblem, build_problem
from physio_dsl.loader.shipped import content_root

DATA = Path(__file__).parent / "data"


@pytest.fixture(scope="session")
def repo() -> Path:
    """The repository root (shipped plans, patients and policies)."""
    return content_root()


@pytest.fixture(scope="session")
def paper() -> TrainingProblem:
    """The paper's setup: plans/paper_uniform_10.yaml, its cohort, paper state and actions."""
    return build_problem(None)


@pytest.fixture(scope="session")
def tiny() -> TrainingProblem:
    """Two sets, one noise-free patient whose baseline is always 7 of 10 goal reps."""
    return build_problem(DATA / "tiny_q.yaml")


@pytest.fixture(scope="session", autouse=True)
def warm_jit(paper: TrainingProblem) -> None:
    """Compile (or load from cache) the kernels once, outside any timed test."""
    from physio_dsl.agents.qlearning import train_q_learning
    from physio_dsl.schema.policy import QLearningSettings

    train_q_learning(paper.model, QLearningSettings(), 0, 100)

"""Tabular Q-learning over a compiled model: the facade that owns shapes, seeds and settings."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ..compile import CompiledModel
from ..kernels.buffers import Cells, QSettings
from ..schema.policy import QLearningSettings
from ..sim.kernel_inputs import cells, kernel_model

__all__ = ["QLearningResult", "train_q_learning", "FINAL_WINDOW"]

# "Final training reward" = mean return of the last this-many finished episodes.
FINAL_WINDOW = 1000


@dataclass(frozen=True)
class QLearningResult:
    """A learned Q-table and how training went."""

    q_table: np.ndarray  # float64[states, actions]
    visits: np.ndarray  # int64[states, actions]
    episode_returns: np.ndarray  # float64[finished episodes]
    steps: int
    seconds: float

    @property
    def final_reward(self) -> float:
        """Mean return of the last finished episodes (exploring at the final epsilon)."""
        tail = self.episode_returns[-FINAL_WINDOW:]
        return float(tail.mean()) if tail.size else float("nan")


def train_q_learning(
    model: CompiledModel,
    settings: QLearningSettings,
    seed: int,
    steps: int | None = None,
    contexts: Cells | None = None,
) -> QLearningResult:
    """Run ``steps`` (default ``settings.steps``) Q-learning set-steps; deterministic per seed.

    ``contexts`` is a table of sessions (patient, pattern, capacity scale, carried PE; e.g.
    :func:`physio_dsl.agents.course_contexts.course_contexts`) each training episode draws
    one row of, uniformly; None: every (patient, pattern) uniformly, scale 1, nothing
    carried.
    """
    n = int(settings.steps if steps is None else steps)
    n_states = int(model.state.n_states)
    n_actions = int(model.actions.shape[0])
    q = np.zeros((n_states, n_actions), dtype=np.float64)
    visits = np.zeros((n_states, n_actions), dtype=np.int64)
    returns = np.zeros(n // int(model.session.n_sets) + 1, dtype=np.float64)
    rate = settings.learning_rate
    lr_constant = -1.0 if rate == "inverse_visits" else float(rate)
    eps = settings.epsilon
    decay = max(1.0, eps.decay_fraction * n)
    kernel_settings = QSettings(
        n,
        float(settings.gamma),
        lr_constant,
        float(settings.min_learning_rate),
        float(eps.start),
        float(eps.end),
        decay,
    )
    table = contexts if contexts is not None else cells(np.zeros(0), np.zeros(0), seed, 0, None)
    kernels = model.kernels()
    start = time.perf_counter()
    finished = kernels.q_learning(
        kernel_model(model), kernel_settings, np.uint64(seed), q, visits, returns, table
    )
    seconds = time.perf_counter() - start
    return QLearningResult(
        q_table=q,
        visits=visits,
        episode_returns=returns[: int(finished)].copy(),
        steps=n,
        seconds=seconds,
    )

"""Which learner trains a config: as configured, or by state-space size for ``auto``."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from ..schema.policy import (
    Algorithm,
    AutoAlgorithm,
    PPOAlgorithm,
    PPOSettings,
    QLearningAlgorithm,
    QLearningSettings,
)

__all__ = ["AlgorithmChoice", "choose_algorithm"]


@dataclass(frozen=True)
class AlgorithmChoice:
    """The learner picked, its settings, and why, in words."""

    kind: Literal["q_learning", "ppo"]
    settings: QLearningSettings | PPOSettings
    configured: str  # the config's algorithm kind: q_learning, ppo or auto
    reason: str

    @property
    def label(self) -> str:
        """Human name of the learner."""
        return "tabular Q-learning" if self.kind == "q_learning" else "PPO"


def _fields(
    model: QLearningSettings | PPOSettings, cls: type[QLearningSettings] | type[PPOSettings]
) -> dict[str, object]:
    return {name: getattr(model, name) for name in cls.model_fields if name != "kind"}


def choose_algorithm(algorithm: Algorithm, n_states: int) -> AlgorithmChoice:
    """Tabular when ``auto`` and ``n_states <= tabular_max_states``, PPO otherwise."""
    if isinstance(algorithm, QLearningAlgorithm):
        settings_q = QLearningSettings(**_fields(algorithm, QLearningSettings))  # type: ignore[arg-type]
        return AlgorithmChoice(
            "q_learning", settings_q, "q_learning", "configured: algorithm.kind is q_learning"
        )
    if isinstance(algorithm, PPOAlgorithm):
        settings_p = PPOSettings(**_fields(algorithm, PPOSettings))  # type: ignore[arg-type]
        return AlgorithmChoice("ppo", settings_p, "ppo", "configured: algorithm.kind is ppo")
    assert isinstance(algorithm, AutoAlgorithm)
    limit = algorithm.tabular_max_states
    if n_states <= limit:
        return AlgorithmChoice(
            "q_learning",
            algorithm.q_learning,
            "auto",
            f"auto: the state space has {n_states:,} codes <= tabular_max_states "
            f"{limit:,}, small enough for a Q-table, so tabular Q-learning",
        )
    return AlgorithmChoice(
        "ppo",
        algorithm.ppo,
        "auto",
        f"auto: the state space has {n_states:,} codes > tabular_max_states {limit:,}, "
        "too many to visit in a table, so PPO (a network generalises across states)",
    )

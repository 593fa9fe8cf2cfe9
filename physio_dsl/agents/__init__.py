"""Learning agents: tabular Q-learning in numba, SB3 PPO, the belief policy, artifacts.

Torch loads only when PPO is used (:mod:`physio_dsl.agents.ppo`).
"""

from __future__ import annotations

from ..compile.training import TrainingProblem, build_problem
from ..loader.training import paper_config
from .artifacts import artifact_specs, load_policy, read_meta, write_artifact
from .belief import BeliefPolicy
from .choice import AlgorithmChoice, choose_algorithm
from .qlearning import QLearningResult, train_q_learning
from .tabular import TablePolicy
from .training import TrainOutcome, train_policy

__all__ = [
    "AlgorithmChoice",
    "BeliefPolicy",
    "QLearningResult",
    "TablePolicy",
    "TrainOutcome",
    "TrainingProblem",
    "artifact_specs",
    "build_problem",
    "choose_algorithm",
    "load_policy",
    "paper_config",
    "read_meta",
    "train_policy",
    "train_q_learning",
    "write_artifact",
]

"""The bridge from validated models to numbers: names become codes, plans become arrays."""

from __future__ import annotations

from .arrays import (
    NO_SAFETY,
    PERFECT_PERCEPTION,
    POLICY_CODES,
    CohortArrays,
    PerceptionArrays,
    RewardArrays,
    SafetyArrays,
    SessionArrays,
    StateArrays,
)
from .compiler import (
    CompiledModel,
    compile_actions,
    compile_cohort,
    compile_model,
    compile_perception,
    compile_reward,
    compile_safety,
    compile_session,
    compile_state,
)

__all__ = [
    "POLICY_CODES",
    "PERFECT_PERCEPTION",
    "NO_SAFETY",
    "CohortArrays",
    "PerceptionArrays",
    "CompiledModel",
    "RewardArrays",
    "SafetyArrays",
    "SessionArrays",
    "StateArrays",
    "compile_actions",
    "compile_cohort",
    "compile_model",
    "compile_perception",
    "compile_reward",
    "compile_safety",
    "compile_session",
    "compile_state",
]

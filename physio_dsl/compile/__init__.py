"""The bridge from validated models to numbers: names become codes, plans become arrays.

The array types themselves are in :mod:`.arrays`; this package names what its users call.
"""

from __future__ import annotations

from .arrays import NO_SAFETY, PERFECT_PERCEPTION, POLICY_CODES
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
    "CompiledModel",
    "compile_actions",
    "compile_cohort",
    "compile_model",
    "compile_perception",
    "compile_reward",
    "compile_safety",
    "compile_session",
    "compile_state",
]

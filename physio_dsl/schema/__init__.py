"""Pydantic models of every YAML document kind, told apart by their ``kind:`` field.

This package imports only pydantic and the standard library: validation never loads numba,
numpy or torch.
"""

from pydantic import BaseModel

from .common import EXERCISES, MODES, PAPER_PATTERNS, TOLERANCES, StrictModel
from .course import CourseSpec
from .patient import PatientProfile
from .pattern import PerformancePattern
from .perception import ExerciseCatalogue
from .plan import BUILTIN_POLICIES, EvaluateSpec, ExercisePlan
from .policy import ActionSpec, PolicyConfig, StateSpec
from .reward import RewardSpec, paper_reward
from .robot import RobotSpec
from .sensing import PerceptionSpec
from .sweep import SweepSpec

__all__ = [
    "BUILTIN_POLICIES",
    "DOCUMENT_KINDS",
    "EXERCISES",
    "MODES",
    "PAPER_PATTERNS",
    "TOLERANCES",
    "ActionSpec",
    "CourseSpec",
    "EvaluateSpec",
    "ExercisePlan",
    "PatientProfile",
    "PerceptionSpec",
    "PerformancePattern",
    "PolicyConfig",
    "RewardSpec",
    "RobotSpec",
    "StateSpec",
    "StrictModel",
    "SweepSpec",
    "paper_reward",
]

# kind -> model; the order is the order schemas are written in.
DOCUMENT_KINDS: dict[str, type[BaseModel]] = {
    "plan": ExercisePlan,
    "patient": PatientProfile,
    "pattern": PerformancePattern,
    "reward": RewardSpec,
    "policy": PolicyConfig,
    "exercise_catalogue": ExerciseCatalogue,
    "sweep": SweepSpec,
    "course": CourseSpec,
    "robot": RobotSpec,
}

# The models that several document kinds hold, built once here and reused by each kind's
# validator: a deferred model is otherwise built anew inside every kind that holds it.
# tests/test_schema_build.py fails when another model is shared and not listed.
SHARED_MODELS: tuple[type[BaseModel], ...] = (PerceptionSpec, RewardSpec)
for _shared in SHARED_MODELS:
    _shared.model_rebuild()

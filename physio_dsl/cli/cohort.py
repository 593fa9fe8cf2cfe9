"""Choosing patients, patterns and rewards on the command line (ids or files)."""

from __future__ import annotations

from pathlib import Path

from ..loader import PlanBundle, find_patient, find_pattern, load_document
from ..schema import PatientProfile, PerformancePattern, RewardSpec


def pick_patients(bundle: PlanBundle, choice: str | None) -> list[PatientProfile]:
    """All cohort patients, or the one ``choice`` names (see :func:`find_patient`)."""
    return list(bundle.patients) if choice is None else [find_patient(bundle, choice)]


def pick_patterns(bundle: PlanBundle, choice: str | None) -> list[PerformancePattern]:
    """All cohort patterns, or the one ``choice`` names (see :func:`find_pattern`)."""
    return list(bundle.patterns) if choice is None else [find_pattern(bundle, choice)]


def pick_reward(bundle: PlanBundle, choice: Path | None) -> RewardSpec:
    """The plan's reward (default Eq. 2) or a reward file."""
    if choice is None:
        return bundle.reward
    reward: RewardSpec = load_document(choice, expected="reward").model
    return reward

"""Choosing patients, patterns and rewards on the command line (ids or files)."""

from __future__ import annotations

from pathlib import Path

from ..errors import InvalidDocument, PhysioError
from ..loader import PlanBundle, load_document, pattern_fits_plan
from ..schema import PatientProfile, PerformancePattern, RewardSpec


def pick_patients(bundle: PlanBundle, choice: str | None) -> list[PatientProfile]:
    """All cohort patients, or one chosen by file, id or tolerance."""
    if choice is None:
        return list(bundle.patients)
    if Path(choice).is_file():
        return [load_document(choice, expected="patient").model]
    try:
        return [bundle.patient(choice)]
    except InvalidDocument:
        known = ", ".join(p.id for p in bundle.patients)
        raise PhysioError(
            f"--patient '{choice}' is neither a patient file nor in the plan's cohort ({known})"
        ) from None


def pick_patterns(bundle: PlanBundle, choice: str | None) -> list[PerformancePattern]:
    """All cohort patterns, or one chosen by file or id."""
    if choice is None:
        return list(bundle.patterns)
    if Path(choice).is_file():
        pattern: PerformancePattern = load_document(choice, expected="pattern").model
        why = pattern_fits_plan(pattern, bundle.plan.n_sets)
        if why:
            raise PhysioError(why)
        return [pattern]
    try:
        return [bundle.pattern(choice)]
    except InvalidDocument:
        known = ", ".join(p.id for p in bundle.patterns)
        raise PhysioError(
            f"--pattern '{choice}' is neither a pattern file nor in the plan's cohort ({known})"
        ) from None


def pick_reward(bundle: PlanBundle, choice: Path | None) -> RewardSpec:
    """The plan's reward (default Eq. 2) or a reward file."""
    if choice is None:
        return bundle.reward
    reward: RewardSpec = load_document(choice, expected="reward").model
    return reward

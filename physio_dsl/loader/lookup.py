"""Find a patient or a pattern the user named: a cohort id of the plan, or a YAML file.

The one rule for every command and the walkthrough: ``key`` names a file when it ends in
``.yaml``/``.yml``, contains a path separator or is an existing file; anything else is an
id in the plan's cohort (for a patient also its tolerance group: ``low``, ``average``,
``high``). A pattern from a file must fit the plan's number of sets. With nothing named,
a command takes the plan's whole cohort (:func:`pick_patients`, :func:`pick_patterns`) and
its reward (:func:`pick_reward`).
"""

from __future__ import annotations

from pathlib import Path

from ..errors import PhysioError
from ..schema import PatientProfile, PerformancePattern, RewardSpec
from .bundle import PlanBundle, pattern_fits_plan
from .documents import load_document
from .library import names_a_path

__all__ = [
    "find_patient",
    "find_pattern",
    "names_a_file",
    "pick_patients",
    "pick_patterns",
    "pick_reward",
]


def names_a_file(key: str) -> bool:
    """True when ``key`` names a YAML file rather than a cohort id."""
    return names_a_path(key) or Path(key).is_file()


def _load(key: str, kind: str) -> object:
    if not Path(key).is_file():
        raise PhysioError(f"{kind} file not found: '{key}'")
    return load_document(key, expected=kind).model


def find_patient(bundle: PlanBundle, key: str) -> PatientProfile:
    """The patient ``key`` names: a cohort patient's id or tolerance, or a patient file."""
    if names_a_file(key):
        patient = _load(key, "patient")
        assert isinstance(patient, PatientProfile)
        return patient
    for p in bundle.patients:
        if key in (p.id, p.tolerance):
            return p
    known = ", ".join(p.id for p in bundle.patients)
    raise PhysioError(
        f"no patient '{key}' in the plan's cohort ({known}); give one of those ids, a "
        "tolerance (low, average, high) or a patient YAML file"
    )


def find_pattern(bundle: PlanBundle, key: str) -> PerformancePattern:
    """The pattern ``key`` names: a cohort pattern's id, or a pattern file that fits the
    plan's number of sets."""
    if names_a_file(key):
        pattern = _load(key, "pattern")
        assert isinstance(pattern, PerformancePattern)
        why = pattern_fits_plan(pattern, bundle.plan.n_sets)
        if why:
            raise PhysioError(why)
        return pattern
    for p in bundle.patterns:
        if p.id == key:
            return p
    known = ", ".join(p.id for p in bundle.patterns)
    raise PhysioError(
        f"no pattern '{key}' in the plan's cohort ({known}); give one of those ids or a "
        "pattern YAML file"
    )


def pick_patients(bundle: PlanBundle, choice: str | None) -> list[PatientProfile]:
    """All cohort patients, or the one ``choice`` names (see :func:`find_patient`)."""
    return list(bundle.patients) if choice is None else [find_patient(bundle, choice)]


def pick_patterns(bundle: PlanBundle, choice: str | None) -> list[PerformancePattern]:
    """All cohort patterns, or the one ``choice`` names (see :func:`find_pattern`)."""
    return list(bundle.patterns) if choice is None else [find_pattern(bundle, choice)]


def pick_reward(bundle: PlanBundle, choice: Path | None) -> RewardSpec:
    """The plan's reward (default Eq. 2), or the reward file ``choice``."""
    if choice is None:
        return bundle.reward
    reward: RewardSpec = load_document(choice, expected="reward").model
    return reward

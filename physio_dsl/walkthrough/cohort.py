"""Who a walkthrough session is with: a patient and a pattern, from the plan or from a file."""

from __future__ import annotations

import os
from pathlib import Path

from ..loader import PlanBundle, load_document
from ..schema import PatientProfile, PerformancePattern

__all__ = ["find_patient", "find_pattern"]


def _is_file(key: str) -> bool:
    return key.endswith((".yaml", ".yml")) or os.sep in key or Path(key).is_file()


def find_patient(bundle: PlanBundle, key: str | None) -> PatientProfile:
    """A patient by cohort id, tolerance id or YAML file; the plan's first when None."""
    if key is None:
        return bundle.patients[0]
    if _is_file(key):
        return load_document(key, expected="patient").model  # type: ignore[no-any-return]
    return bundle.patient(key)


def find_pattern(bundle: PlanBundle, key: str | None) -> PerformancePattern:
    """A pattern by cohort id or YAML file; the plan's first when None."""
    if key is None:
        return bundle.patterns[0]
    if _is_file(key):
        return load_document(key, expected="pattern").model  # type: ignore[no-any-return]
    return bundle.pattern(key)

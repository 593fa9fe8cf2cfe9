"""Who a session is with: a patient and a pattern, from the plan or from a file.

The lookup rule is the loader's (:func:`physio_dsl.loader.find_patient`), the same as the
command line's; a session without a choice starts with the plan's first.
"""

from __future__ import annotations

from .. import loader
from ..loader import PlanBundle
from ..schema import PatientProfile, PerformancePattern

__all__ = ["find_patient", "find_pattern"]


def find_patient(bundle: PlanBundle, key: str | None) -> PatientProfile:
    """A patient by cohort id, tolerance or YAML file; the plan's first when None."""
    return bundle.patients[0] if key is None else loader.find_patient(bundle, key)


def find_pattern(bundle: PlanBundle, key: str | None) -> PerformancePattern:
    """A pattern by cohort id or YAML file; the plan's first when None."""
    return bundle.patterns[0] if key is None else loader.find_pattern(bundle, key)

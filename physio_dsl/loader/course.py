"""Load a course and what it names: the patient, the daily patterns and the stage plans."""

from __future__ import annotations

from pathlib import Path
from typing import NamedTuple

from ..errors import InvalidDocument
from ..schema import PatientProfile, PerformancePattern
from ..schema.course import CourseSpec
from .bundle import PlanBundle, load_plan, pattern_fits_plan, sort_patterns
from .documents import load_document
from .references import Resolver
from .yaml_source import SourceDoc

__all__ = ["CourseBundle", "load_course"]


class CourseBundle(NamedTuple):
    """A validated course with its patient, patterns and stage plans resolved."""

    course: CourseSpec
    patient: PatientProfile
    patterns: tuple[PerformancePattern, ...]
    stages: tuple[PlanBundle, ...]
    source: SourceDoc

    @property
    def path(self) -> Path:
        """The file it was read from."""
        return self.source.path


def load_course(path: Path | str) -> CourseBundle:
    """Load a course and its references; raise :class:`InvalidDocument` with every problem.

    Every stage plan must hold the same number of sets as the first (the daily patterns
    are drawn over one session's sets) and be valid itself.
    """
    loaded = load_document(path, expected="course")
    course: CourseSpec = loaded.model
    res = Resolver(loaded.source)
    libraries = res.libraries(("library",), None)
    patients = res.patients(("patient",), [course.patient], libraries)
    patterns = res.patterns(("patterns",), course.patterns, libraries)
    stages: list[PlanBundle] = []
    for i, ref in enumerate(course.stages):
        target = res.plan_path(("stages", i), ref)
        if target is None:
            continue
        try:
            stages.append(load_plan(target))
        except InvalidDocument as exc:
            res.problems.extend(exc.problems)
    if stages:
        n_sets = stages[0].plan.n_sets
        for i, stage in enumerate(stages):
            if stage.plan.n_sets != n_sets:
                res.problems.append(
                    loaded.source.problem(
                        ("stages", i),
                        f"stage {i + 1} has {stage.plan.n_sets} sets but stage 1 has {n_sets}: "
                        "every stage of a course must have the same number of sets",
                    )
                )
        for pattern in patterns:
            why = pattern_fits_plan(pattern, n_sets)
            if why:
                res.problems.append(loaded.source.problem(("patterns",), why))
    if len(patients) > 1:
        res.problems.append(loaded.source.problem(("patient",), "a course follows one patient"))
    res.raise_problems()
    return CourseBundle(
        course=course,
        source=loaded.source,
        patient=patients[0],
        patterns=tuple(sort_patterns(patterns)),
        stages=tuple(stages),
    )

"""Load a plan or policy config together with everything it references."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import NamedTuple

from ..schema import (
    PAPER_PATTERNS,
    TOLERANCES,
    ExercisePlan,
    PatientProfile,
    PerformancePattern,
    PolicyConfig,
    RewardSpec,
    paper_reward,
)
from ..schema.pattern import DropCurve, PerSetCurve, PiecewiseCurve, SetRange
from .documents import SourceDoc, load_document
from .exercises import DeclaredExercise
from .references import PolicyRef, Resolver

__all__ = ["PlanBundle", "PolicyBundle", "load_plan", "load_policy_config", "pattern_fits_plan"]


class PlanBundle(NamedTuple):
    """A validated plan with its exercises, cohort, reward and policies resolved (a named
    tuple, as the loader's other records: see :class:`~.yaml_source.SourceDoc`)."""

    plan: ExercisePlan
    patients: tuple[PatientProfile, ...]
    patterns: tuple[PerformancePattern, ...]
    reward: RewardSpec
    policies: tuple[PolicyRef, ...]
    exercises: Mapping[str, DeclaredExercise]
    """Each exercise of the plan's blocks as its catalogue declares it, in block order."""
    source: SourceDoc

    @property
    def path(self) -> Path:
        """The file it was read from."""
        return self.source.path


class PolicyBundle(NamedTuple):
    """A validated policy config with its reward and training cohort resolved."""

    config: PolicyConfig
    reward: RewardSpec
    train_plan: Path | None
    patients: tuple[PatientProfile, ...]
    patterns: tuple[PerformancePattern, ...]
    source: SourceDoc
    train_course: Path | None = None

    @property
    def path(self) -> Path:
        """The file it was read from."""
        return self.source.path


def pattern_fits_plan(pattern: PerformancePattern, n_sets: int) -> str | None:
    """Why ``pattern`` cannot be used with a session of ``n_sets`` sets, and what to do
    instead, or None."""
    curve = pattern.curve
    instead = "; leave it out, or evaluate with a pattern of your own (a copy with a new id)"
    if isinstance(curve, PerSetCurve) and len(curve.values) != n_sets:
        return (
            f"pattern '{pattern.id}' lists {len(curve.values)} per-set values "
            f"but the plan has {n_sets} sets{instead} with {n_sets} values"
        )
    if isinstance(curve, PiecewiseCurve) and curve.knots[-1].set > n_sets:
        return (
            f"pattern '{pattern.id}' has a knot at set {curve.knots[-1].set} > {n_sets} sets"
            f"{instead} whose last knot is at set {n_sets} or before"
        )
    if isinstance(curve, DropCurve):
        if isinstance(curve.at_set, SetRange):
            last = curve.at_set.high
            fits = f"at_set: {{low: {min(curve.at_set.low, n_sets)}, high: {n_sets}}}"
        else:
            last, fits = curve.at_set, f"at_set: {n_sets}"
        if last > n_sets:
            return (
                f"pattern '{pattern.id}' can drop at set {last}, after the last set "
                f"({n_sets}){instead} that drops by set {n_sets} ({fits})"
            )
    return None


def sort_patients(patients: list[PatientProfile]) -> list[PatientProfile]:
    """Patients in tolerance order (low, average, high), then by id."""
    return sorted(patients, key=lambda p: (TOLERANCES.index(p.tolerance), p.id))


def sort_patterns(patterns: list[PerformancePattern]) -> list[PerformancePattern]:
    """The paper's patterns in the paper's order first, then any others by id."""
    order = {pid: i for i, pid in enumerate(PAPER_PATTERNS)}
    return sorted(patterns, key=lambda p: (order.get(p.id, len(order)), p.id))


def load_plan(path: Path | str) -> PlanBundle:
    """Load a plan and its references; raise :class:`InvalidDocument` with every problem."""
    loaded = load_document(path, expected="plan")
    plan: ExercisePlan = loaded.model
    res = Resolver(loaded.source)
    ev = plan.evaluate
    exercises = res.exercises(("blocks",), plan.blocks, ev.library)
    libraries = res.libraries(("evaluate", "library"), ev.library)
    patients = res.patients(("evaluate", "patients"), ev.patients, libraries)
    patterns = res.patterns(("evaluate", "patterns"), ev.patterns, libraries)
    for pattern in patterns:
        why = pattern_fits_plan(pattern, plan.n_sets)
        if why:
            # At the pattern's own item when it is named by its id.
            at = ev.patterns.index(pattern.id) if pattern.id in ev.patterns else None
            loc = ("evaluate", "patterns") if at is None else ("evaluate", "patterns", at)
            res.problems.append(loaded.source.problem(loc, why))
    reward = res.reward(("evaluate", "reward"), ev.reward)
    policies = res.policies(("evaluate", "policies"), ev.policies)
    res.raise_problems()
    return PlanBundle(
        plan=plan,
        source=loaded.source,
        patients=tuple(sort_patients(patients)),
        patterns=tuple(sort_patterns(patterns)),
        reward=reward or paper_reward(),
        policies=tuple(policies),
        exercises=exercises,
    )


def load_policy_config(path: Path | str) -> PolicyBundle:
    """Load a policy config and its references; raise with every problem found."""
    loaded = load_document(path, expected="policy")
    config: PolicyConfig = loaded.model
    res = Resolver(loaded.source)
    reward = res.reward(("reward",), config.reward)
    plan_path = res.plan_path(("train", "plan"), config.train.plan)
    course_path = res.course_path(("train", "course"), config.train.course)
    # Ids as well as files, looked up like a plan's (a patients/ folder here or above,
    # then the shipped ones).
    libraries = res.libraries(("train",), None)
    patients = res.patients(("train", "patients"), config.train.patients, libraries)
    patterns = res.patterns(("train", "patterns"), config.train.patterns, libraries)
    res.raise_problems()
    return PolicyBundle(
        config=config,
        source=loaded.source,
        reward=reward or paper_reward(),
        train_plan=plan_path,
        patients=tuple(sort_patients(patients)),
        patterns=tuple(sort_patterns(patterns)),
        train_course=course_path,
    )

"""Simulate a course with a named policy (built-in or trained): resolve it per stage and
play the course (:func:`physio_dsl.sim.course.play_course`)."""

from __future__ import annotations

from ..agents.policies import policy_specs, resolve_policy
from ..loader.course import CourseBundle
from ..sim.course import CourseResult, course_models, play_course

__all__ = ["CourseResult", "simulate_course"]


def simulate_course(
    bundle: CourseBundle,
    courses: int | None = None,
    seed: int | None = None,
    policy: str | None = None,
    keep_sets: bool = False,
) -> CourseResult:
    """Simulate ``courses`` patients through the whole course (defaults: the file's);
    ``keep_sets`` keeps every attended session's per-set records."""
    ev = bundle.course.evaluate
    n = ev.courses if courses is None else int(courses)
    seed = ev.seed if seed is None else int(seed)
    policy = ev.policy if policy is None else policy
    models = course_models(bundle, *policy_specs(policy))
    policies = [resolve_policy(policy, m) for m in models]
    return play_course(bundle, models, policies, n, seed, keep_sets)

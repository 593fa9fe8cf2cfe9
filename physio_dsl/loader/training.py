"""What a policy trains on: its config resolved against a plan, a cohort and a reward.

Arguments win over the config's ``train`` section, which wins over the plan's own cohort;
:func:`physio_dsl.compile.training.build_problem` compiles the result. Nothing here imports
numpy, so a training setup can be checked as cheaply as ``physio validate`` checks files.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import InvalidDocument, PhysioError
from ..schema import PatientProfile, PerformancePattern, PolicyConfig, RewardSpec, paper_reward
from .bundle import (
    PlanBundle,
    PolicyBundle,
    load_plan,
    load_policy_config,
    pattern_fits_plan,
    sort_patients,
    sort_patterns,
)
from .course import CourseBundle, load_course
from .references import Resolver
from .shipped import PAPER_PLAN, shipped_path
from .yaml_source import SourceDoc

__all__ = ["PolicySource", "TrainingSetup", "paper_config", "resolve_training"]

PolicySource = str | Path | PolicyConfig | PolicyBundle | None


def paper_config() -> PolicyConfig:
    """The paper's agent: paper state and actions, Eq. 2 reward, algorithm chosen by size."""
    return PolicyConfig.model_validate({"kind": "policy", "name": "paper"})


@dataclass(frozen=True)
class TrainingSetup:
    """A policy config with its plan, cohort and reward resolved."""

    config: PolicyConfig
    plan: PlanBundle
    reward: RewardSpec
    patients: tuple[PatientProfile, ...]
    patterns: tuple[PerformancePattern, ...]
    patient_refs: tuple[Path, ...]  # files or folders given; empty: the plan's cohort
    pattern_refs: tuple[Path, ...]
    config_path: Path | None
    course: CourseBundle | None = None  # train.course: contexts drawn from this course

    @property
    def plan_path(self) -> Path:
        """The plan file trained on."""
        return self.plan.path


def _cohort(
    res: Resolver, loc: str, refs: Sequence[str | Path], kind: str
) -> tuple[list[Any], list[Path]]:
    """The documents ``refs`` name (files, folders, or ids in the default libraries) and
    the files or folders they came from."""
    texts = [str(r) for r in refs]
    base = res.owner.path.parent
    loaded = res.files((loc,), texts, kind, res.libraries((loc,), None))
    by_id = {item.model.id: item.path.resolve() for item in loaded}
    paths = [(base / t).resolve() if (base / t).exists() else by_id.get(t, base / t) for t in texts]
    return [item.model for item in loaded], paths


def resolve_training(
    policy: PolicySource = None,
    plan: str | Path | None = None,
    patients: Sequence[str | Path] | None = None,
    patterns: Sequence[str | Path] | None = None,
    base_dir: Path | None = None,
) -> TrainingSetup:
    """Resolve a policy config against a plan and cohort.

    Args:
        policy: a policy config file, a loaded bundle, a :class:`PolicyConfig` (its
            relative paths resolve against ``base_dir``), or None for the paper's config.
        plan: plan file; default the config's ``train.plan``, else (with ``train.course``)
            the course's last stage, else the paper's plan.
        patients: patient files or folders; default the config's, else the plan's cohort.
        patterns: pattern files or folders; default the config's, else the plan's cohort.
        base_dir: folder that relative ``patients``/``patterns`` arguments and an in-memory
            config's paths are relative to (default: the working folder).
    """
    base = (base_dir or Path.cwd()).resolve()
    if isinstance(policy, (str, Path)):
        policy = load_policy_config(policy)
    config_path: Path | None = None
    if isinstance(policy, PolicyBundle):
        config = policy.config
        config_path = policy.path.resolve()
        reward = policy.reward
        config_plan = policy.train_plan
        config_course = policy.train_course
        owner_dir = config_path.parent
    else:
        config = policy if policy is not None else paper_config()
        owner = SourceDoc(base / "<policy config>", "<policy config>", None, {}, {})
        res = Resolver(owner)
        reward = res.reward(("reward",), config.reward) or paper_reward()
        config_plan = res.plan_path(("train", "plan"), config.train.plan)
        config_course = res.course_path(("train", "course"), config.train.course)
        res.raise_problems()
        owner_dir = base

    course = load_course(config_course) if config_course is not None else None
    if course is not None:
        if patients or patterns:
            raise PhysioError(
                "a policy trained on a course (train.course) takes the course's patient and "
                "patterns; do not give patients or patterns"
            )
        # The course's last stage is where its patients spend most sessions.
        course_plan = config_plan or course.stages[-1].path
        plan_path = Path(plan) if plan is not None else course_plan
    else:
        plan_path = Path(plan) if plan is not None else (config_plan or shipped_path(PAPER_PLAN))
    plan_bundle = load_plan(plan_path)

    # Explicit arguments win, then the config's train cohort, then the plan's own cohort.
    arg_res = Resolver(SourceDoc(base / "<arguments>", "<arguments>", None, {}, {}))
    cfg_res = Resolver(SourceDoc(owner_dir / "<config>", "<config>", None, {}, {}))
    chosen_patients, patient_refs = _pick(
        arg_res, cfg_res, "patients", patients, config.train.patients, "patient"
    )
    chosen_patterns, pattern_refs = _pick(
        arg_res, cfg_res, "patterns", patterns, config.train.patterns, "pattern"
    )
    arg_res.raise_problems()
    cfg_res.raise_problems()
    cohort_patients = (
        tuple(sort_patients(chosen_patients)) if chosen_patients else plan_bundle.patients
    )
    cohort_patterns = (
        tuple(sort_patterns(chosen_patterns)) if chosen_patterns else plan_bundle.patterns
    )
    if course is not None:
        cohort_patients, cohort_patterns = (course.patient,), course.patterns
    misfits = [
        why
        for p in cohort_patterns
        if (why := pattern_fits_plan(p, plan_bundle.plan.n_sets)) is not None
    ]
    if misfits:
        raise InvalidDocument([plan_bundle.source.problem((), why) for why in misfits])
    return TrainingSetup(
        config=config,
        plan=plan_bundle,
        reward=reward,
        patients=cohort_patients,
        patterns=cohort_patterns,
        patient_refs=tuple(patient_refs),
        pattern_refs=tuple(pattern_refs),
        config_path=config_path,
        course=course,
    )


def _pick(
    arg_res: Resolver,
    cfg_res: Resolver,
    loc: str,
    given: Sequence[str | Path] | None,
    configured: list[str],
    kind: str,
) -> tuple[list[Any], list[Path]]:
    """The cohort documents the arguments name, else the config's, else none."""
    if given:
        return _cohort(arg_res, loc, given, kind)
    if configured:
        return _cohort(cfg_res, loc, configured, kind)
    return [], []

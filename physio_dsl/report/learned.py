"""Trained policies for ``physio run``: reuse a cached artifact whose config hash matches,
or train one. Artifacts live in ``<out>/policies/<name>-<hash>/`` and are shared by every
plan that uses the same config and training cohort."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from ..errors import PhysioError

__all__ = ["LearnedPolicy", "cached_or_trained"]


@dataclass(frozen=True)
class LearnedPolicy:
    """Where a policy config's artifact is, and whether it was trained in this run."""

    name: str
    config: Path
    artifact: Path
    config_hash: str
    algorithm: str
    trained_now: bool
    training_plan: Path


def _expected(config: Path, plan: Path) -> tuple[str, str, str, int, int, Path]:
    from ..agents.choice import choose_algorithm
    from ..agents.fingerprint import config_hash
    from ..agents.training import resolve_config
    from ..env.problem import build_problem

    problem = build_problem(config, plan)
    cfg = problem.config
    choice = choose_algorithm(cfg.algorithm, int(problem.model.state.n_states))
    steps = int(choice.settings.steps)
    seed = int(cfg.train.seed)
    resolved = resolve_config(problem, choice, steps, seed, Path.cwd())
    return cfg.name, config_hash(resolved, problem), choice.kind, steps, seed, problem.plan_path


def cached_or_trained(
    config: Path,
    plan_being_run: Path,
    cache: Path,
    force: bool = False,
    log: Callable[[str], None] = print,
    progress: bool = True,
) -> LearnedPolicy:
    """The artifact for ``config``: trained on its ``train.plan``, or on the plan being run."""
    from ..agents.artifacts import read_meta
    from ..agents.training import train_policy
    from ..loader import load_policy_config

    bundle = load_policy_config(config)
    plan = bundle.train_plan or plan_being_run
    name, digest, algorithm, _, _, plan_path = _expected(config, plan)
    folder = cache / f"{name}-{digest[:12]}"
    if folder.is_dir() and not force:
        try:
            if read_meta(folder).get("config_hash") == digest:
                log(f"{name}: reusing {folder} (config hash {digest[:12]})")
                return LearnedPolicy(name, config, folder, digest, algorithm, False, plan_path)
        except PhysioError as exc:
            log(f"{name}: cached artifact unusable ({exc}); training again")
    outcome = train_policy(
        config,
        plan=plan,
        out=folder,
        progress=progress,
        log=log,
        command=["physio", "run", str(plan_being_run)],
    )
    if outcome.meta["config_hash"] != digest:
        raise PhysioError(f"{name}: the trained artifact's config hash does not match")
    return LearnedPolicy(name, config, outcome.path, digest, algorithm, True, plan_path)

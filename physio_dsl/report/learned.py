"""Trained policies for ``physio run``: reuse a stored policy whose config hash matches, or
train one. Policies live in the policy store (:mod:`physio_dsl.agents.store`, by default
``policies/trained/<name>-<hash>/``), shared by every plan and command that uses the same
config and training cohort."""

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


def _training_identity(config: Path, plan: Path) -> tuple[str, str, str, Path]:
    """What a stored policy for ``config`` must match: its name, training hash, learner and
    the plan it trains on."""
    from ..agents.choice import choose_algorithm
    from ..agents.training import training_hash
    from ..compile.training import build_problem

    problem = build_problem(config, plan)
    cfg = problem.config
    choice = choose_algorithm(cfg.algorithm, int(problem.model.state.n_states))
    digest = training_hash(problem, choice, int(choice.settings.steps), int(cfg.train.seed))
    return cfg.name, digest, choice.kind, problem.plan_path


def cached_or_trained(
    config: Path,
    plan_being_run: Path,
    cache: Path | None = None,
    force: bool = False,
    log: Callable[[str], None] = print,
    progress: bool = True,
) -> LearnedPolicy:
    """The policy for ``config`` (trained on its ``train.plan``, or on the plan being run)
    from the store (``cache``, default :func:`~physio_dsl.agents.store.policy_root`),
    trained and stored when missing, unreadable or ``force``."""
    from ..agents.artifacts import read_meta
    from ..agents.store import policy_folder
    from ..agents.training import train_policy
    from ..loader import load_policy_config

    bundle = load_policy_config(config)
    plan = bundle.train_plan or plan_being_run
    name, digest, algorithm, plan_path = _training_identity(config, plan)
    folder = policy_folder(name, digest, cache)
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

"""Train a policy config end to end: resolve, choose the learner, learn, write the artifact."""

from __future__ import annotations

import os
import platform
import sys
from collections.abc import Callable
from dataclasses import dataclass
from datetime import UTC, datetime
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

from ..compile.training import TrainingProblem, build_problem
from ..errors import PhysioError, note
from ..loader import display_path
from ..loader.shipped import content_root
from ..loader.training import PolicySource
from ..schema import PolicyConfig
from ..schema.policy import PPOSettings, QLearningSettings
from .action_table import TABLE_STATES
from .artifacts import (
    FORMAT,
    PPO_FILE,
    Q_TABLE_FILE,
    resolved_config_text,
    trained_on,
    write_artifact,
)
from .choice import AlgorithmChoice, choose_algorithm
from .course_contexts import training_contexts
from .fingerprint import config_hash
from .policies import Policy
from .qlearning import train_q_learning
from .store import policy_folder
from .tabular import TablePolicy, visited_states

__all__ = ["TrainOutcome", "train_policy", "resolve_config", "training_hash", "package_versions"]

_VERSIONED = (
    "physio-dsl",
    "numpy",
    "numba",
    "pydantic",
    "gymnasium",
    "stable-baselines3",
    "torch",
)


@dataclass(frozen=True)
class TrainOutcome:
    """Where the policy was written, what was recorded, and the policy itself."""

    path: Path
    meta: dict[str, Any]
    policy: Policy
    problem: TrainingProblem
    choice: AlgorithmChoice


def package_versions() -> dict[str, str]:
    """Versions of Python and the packages that shape a trained policy."""
    out = {"python": platform.python_version()}
    for name in _VERSIONED:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def _rel(path: Path, start: Path) -> str:
    return Path(os.path.relpath(path.resolve(), start.resolve())).as_posix()


def resolve_config(
    problem: TrainingProblem, choice: AlgorithmChoice, steps: int, seed: int, out_dir: Path
) -> dict[str, Any]:
    """The config as trained: defaults filled, learner and overrides applied, reward inline,
    paths relative to ``out_dir`` (so the resolved file validates where it is written)."""
    cfg = problem.config
    algorithm = {"kind": choice.kind, **choice.settings.model_dump(mode="json")}
    algorithm["steps"] = steps
    train = {
        "plan": _rel(problem.plan_path, out_dir),
        "patients": [_rel(p, out_dir) for p in problem.patient_refs],
        "patterns": [_rel(p, out_dir) for p in problem.pattern_refs],
        "seed": seed,
        "noise_sd": cfg.train.noise_sd,
    }
    if cfg.train.perception is not None:
        # Only when declared: configs without it keep their config hash (and cached policy).
        train["perception"] = cfg.train.perception.model_dump(mode="json")
    if problem.course is not None:
        train["course"] = _rel(problem.course.path, out_dir)
    data = {
        "kind": "policy",
        "name": cfg.name,
        "description": cfg.description,
        "state": cfg.state.model_dump(mode="json"),
        "actions": cfg.actions.model_dump(mode="json", exclude_none=True),
        "reward": problem.reward.model_dump(mode="json", exclude_none=True),
        "algorithm": algorithm,
        "train": train,
    }
    PolicyConfig.model_validate(data)  # the resolved config must itself be a valid config
    return data


def training_hash(problem: TrainingProblem, choice: AlgorithmChoice, steps: int, seed: int) -> str:
    """The config hash of training ``problem`` with ``choice``, ``steps`` and ``seed``.

    It leaves file locations out, so it is known before the policy's folder is chosen (and
    names it, see :func:`physio_dsl.agents.store.policy_folder`).
    """
    return config_hash(resolve_config(problem, choice, steps, seed, Path.cwd()), problem)


def train_policy(
    config: PolicySource,
    plan: str | Path | None = None,
    steps: int | None = None,
    seed: int | None = None,
    out: str | Path | None = None,
    command: list[str] | None = None,
    progress: bool = True,
    eval_freq: int | None = None,
    log: Callable[[str], None] = note,
) -> TrainOutcome:
    """Train ``config`` and write its policy folder: ``out``, by default the policy store's
    ``<name>-<config hash>`` (see :mod:`physio_dsl.agents.store`).

    ``steps`` and ``seed`` override the config's; the learner is the configured one or, for
    ``auto``, chosen by state-space size, and ``log`` is told which and why.
    """
    problem = build_problem(config, plan)
    cfg = problem.config
    model = problem.model
    choice = choose_algorithm(cfg.algorithm, int(model.state.n_states))
    log(f"{cfg.name}: {choice.label} ({choice.reason})")
    run_seed = cfg.train.seed if seed is None else int(seed)
    if steps is not None and steps < 1:
        raise PhysioError("--steps must be at least 1")
    n = int(choice.settings.steps if steps is None else steps)
    # Course contexts first: a course with PPO is refused before anything is resolved.
    contexts = training_contexts(cfg.name, problem, choice, run_seed)
    digest = training_hash(problem, choice, n, run_seed)
    out_dir = Path(out) if out is not None else policy_folder(cfg.name, digest)
    extra: dict[str, Any] = {}
    q_table = None
    state_visits = None
    agent = None
    ppo_actions = None
    if choice.kind == "q_learning":
        assert isinstance(choice.settings, QLearningSettings)
        result = train_q_learning(model, choice.settings, run_seed, n, contexts=contexts)
        if contexts is not None:
            extra["course_sessions"] = int(contexts.patient.shape[0])
        seconds, final = result.seconds, result.final_reward
        q_table = result.q_table
        state_visits = result.visits.sum(axis=1)
        policy: Policy = TablePolicy(cfg.name, q_table, visited_states(q_table, state_visits))
        extra["episodes"] = int(result.episode_returns.size)
        extra["visited_state_actions"] = int((result.visits > 0).sum())
    else:
        assert isinstance(choice.settings, PPOSettings)
        from .ppo import PPOPolicy, train_ppo

        ppo = train_ppo(problem, choice.settings, run_seed, n, progress, eval_freq)
        seconds, final = ppo.seconds, ppo.final_reward
        agent = ppo.model
        ppo_policy = PPOPolicy(cfg.name, agent, model, ppo.observation)
        policy = ppo_policy
        if model.state.n_states <= TABLE_STATES:  # kept beside the network: eval needs no torch
            ppo_actions = ppo_policy.act_states(np.arange(model.state.n_states, dtype=np.int64))
        extra["episodes"] = len(ppo.episode_returns)
        extra["observation"] = ppo.observation
    resolved = resolve_config(problem, choice, n, run_seed, out_dir)
    meta: dict[str, Any] = {
        "format": FORMAT,
        "name": cfg.name,
        "algorithm": choice.kind,
        "algorithm_configured": choice.configured,
        "algorithm_reason": choice.reason,
        "policy_file": Q_TABLE_FILE if choice.kind == "q_learning" else PPO_FILE,
        "config_hash": digest,
        "config_file": display_path(problem.config_path) if problem.config_path else None,
        "plan": display_path(problem.plan_path),
        **trained_on(model, cfg.state, cfg.actions),
        "seed": run_seed,
        "steps": n,
        "training_seconds": round(seconds, 4),
        "final_training_reward": round(final, 6) if final == final else None,
        "command": command if command is not None else list(sys.argv),
        "versions": package_versions(),
        "created": datetime.now(UTC).isoformat(timespec="seconds"),
        **extra,
    }
    schema = content_root() / "schemas" / "policy.schema.json"
    header = (
        f"yaml-language-server: $schema={_rel(schema, out_dir)}\n\n"
        f"Resolved config of policy '{cfg.name}', written by physio train: every default\n"
        f"filled in, the learner chosen ({choice.reason}),\n"
        f"steps and seed as trained, reward inline, paths relative to this folder."
    )
    text = resolved_config_text(resolved, header)
    path = write_artifact(
        out_dir,
        meta,
        text,
        q_table=q_table,
        state_visits=state_visits,
        ppo_agent=agent,
        ppo_actions=ppo_actions,
    )
    return TrainOutcome(path=path, meta=meta, policy=policy, problem=problem, choice=choice)

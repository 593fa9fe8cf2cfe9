"""One piece of a sweep trial: train a candidate config with one seed, evaluate it on a plan.

:func:`run_stage` is a plain function of plain data (a :class:`StageTask`), so it runs the
same in this process and as a Ray task on another machine, and gives the same numbers.
"""

from __future__ import annotations

import time
import traceback
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

__all__ = ["StageTask", "run_stage", "evaluation_measures"]


@dataclass(frozen=True)
class StageTask:
    """Train ``config`` (data of a policy config) with ``seed`` for ``steps`` x ``fraction``
    set-steps, then evaluate the greedy policy on ``plan``."""

    config: dict[str, Any]
    base_dir: str
    plan: str
    seed: int
    steps: int | None
    fraction: float
    episodes: int | None
    eval_seed: int | None


@lru_cache(maxsize=8)
def _plan(path: str) -> Any:
    from ..loader import load_plan

    return load_plan(path)


def evaluation_measures(
    bundle: Any, state: Any, actions: Any, policy: Any, episodes: int | None, seed: int | None
) -> dict[str, float]:
    """Every objective measure of ``policy`` evaluated on the plan ``bundle`` as
    ``physio eval`` does it (the plan's reward, noise and perception), plus the paper's
    Eq. 2 reward whatever the plan's reward is."""
    from ..compile.evaluation import plan_model
    from ..report.evaluation import overall_means
    from ..schema import paper_reward
    from ..sim.simulate import cell_indices, simulate_policy

    ev = bundle.plan.evaluate
    n = ev.episodes if episodes is None else episodes
    run_seed = ev.seed if seed is None else seed
    model = plan_model(bundle, state, actions)
    pi, ki = cell_indices(model, n)
    sim = simulate_policy(model, policy, pi, ki, seed=run_seed, noise_sd=ev.noise_sd)
    means = overall_means(sim)
    out = {
        "mean_episode_reward": float(sim.returns.mean()),
        "mean_pe": float(means["mean_pe"]),
        "mean_instructed_minus_baseline": float(means["mean_instructed_minus_baseline"]),
        "shield_activations": float(means["shield_activations"]),
    }
    if bundle.reward == paper_reward():
        out["eq2_reward"] = out["mean_episode_reward"]
    else:
        eq2 = plan_model(bundle._replace(reward=paper_reward()), state, actions)
        sim2 = simulate_policy(eq2, policy, pi, ki, seed=run_seed, noise_sd=ev.noise_sd)
        out["eq2_reward"] = float(sim2.returns.mean())
    return out


def run_stage(task: StageTask) -> dict[str, Any]:
    """Train and evaluate; ``{"error": message}`` instead of raising (a trial fails, the
    sweep goes on)."""
    try:
        return _run(task)
    except Exception as exc:  # reported in the results table, never a traceback
        tail = traceback.format_exception_only(type(exc), exc)[-1].strip()
        return {"error": tail}


def _run(task: StageTask) -> dict[str, Any]:
    from ..agents.choice import choose_algorithm
    from ..agents.course_contexts import training_contexts
    from ..agents.qlearning import train_q_learning
    from ..agents.tabular import TablePolicy, visited_states
    from ..compile.training import build_problem
    from ..schema import PolicyConfig
    from ..schema.policy import PPOSettings, QLearningSettings

    start = time.perf_counter()
    cfg = PolicyConfig.model_validate(task.config)
    problem = build_problem(cfg, base_dir=Path(task.base_dir))
    choice = choose_algorithm(cfg.algorithm, int(problem.model.state.n_states))
    full = int(choice.settings.steps if task.steps is None else task.steps)
    n = max(1, int(round(full * task.fraction)))
    policy: Any
    contexts = training_contexts(cfg.name, problem, choice, int(task.seed))
    if choice.kind == "q_learning":
        assert isinstance(choice.settings, QLearningSettings)
        result = train_q_learning(
            problem.model, choice.settings, int(task.seed), n, contexts=contexts
        )
        visited = visited_states(result.q_table, result.visits.sum(axis=1))
        policy = TablePolicy(cfg.name, result.q_table, visited)
        final = result.final_reward
    else:
        assert isinstance(choice.settings, PPOSettings)
        from ..agents.ppo import PPOPolicy, train_ppo

        ppo = train_ppo(problem, choice.settings, int(task.seed), n, progress=False)
        policy = PPOPolicy(cfg.name, ppo.model, problem.model, ppo.observation)
        final = ppo.final_reward
    measures = evaluation_measures(
        _plan(task.plan), cfg.state, cfg.actions, policy, task.episodes, task.eval_seed
    )
    measures["final_training_reward"] = float(final) if final == final else float("nan")
    measures["steps"] = n
    measures["seconds"] = time.perf_counter() - start
    return measures

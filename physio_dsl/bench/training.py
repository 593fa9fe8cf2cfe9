"""Learning throughput: Q-learning set-steps per second against PPO timesteps per second."""

from __future__ import annotations

from typing import Any

from ..agents.qlearning import train_q_learning
from ..compile.training import TrainingProblem, build_problem
from ..schema.policy import PPOSettings, QLearningSettings

__all__ = ["bench_train"]


def bench_train(
    q_steps: int = 1_000_000,
    ppo_steps: int = 4096,
    seed: int = 0,
    problem: TrainingProblem | None = None,
) -> dict[str, Any]:
    """Measure both learners in this process on the paper's setup (after JIT warm-up).

    Both train on the same compiled problem; PPO runs SB3 defaults (n_steps 2048) for
    ``ppo_steps`` timesteps without a progress bar, so the ratio compares the learners'
    own costs, not the display.
    """
    prob = problem or build_problem(None)
    q_settings = QLearningSettings(steps=q_steps)
    train_q_learning(prob.model, q_settings, seed, 1000)  # JIT warm-up (or cache load)
    q = train_q_learning(prob.model, q_settings, seed, q_steps)
    from ..agents.ppo import configure_torch, train_ppo

    threads = configure_torch()
    ppo = train_ppo(prob, PPOSettings(steps=ppo_steps), seed, ppo_steps, progress=False)
    q_rate = q_steps / q.seconds
    ppo_rate = ppo_steps / ppo.seconds
    return {
        "q_learning_steps_per_s": q_rate,
        "ppo_steps_per_s": ppo_rate,
        "ratio": q_rate / ppo_rate,
        "q_learning_steps": q_steps,
        "q_learning_seconds": q.seconds,
        "ppo_steps": ppo_steps,
        "ppo_seconds": ppo.seconds,
        "torch_threads": threads,
        "n_states": int(prob.model.state.n_states),
    }

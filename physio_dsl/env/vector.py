"""Vectorised environments for PPO rollouts (SB3 vector envs over :class:`PhysioSessionEnv`)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Literal

import gymnasium as gym

from ..compile.training import TrainingProblem
from .observation import ObservationKind
from .session_env import PhysioSessionEnv

__all__ = ["make_vec_env"]


def make_vec_env(
    problem: TrainingProblem,
    n_envs: int,
    seed: int,
    observation: ObservationKind | None = None,
    backend: Literal["dummy", "subproc"] = "dummy",
    monitor: bool = True,
) -> Any:
    """``n_envs`` Monitor-wrapped environments in an SB3 vector env, seeded ``seed + i``.

    ``dummy`` steps them in this process: one session set costs microseconds, far less
    than shipping it to a subprocess, so ``subproc`` only pays off for expensive rewards.
    """
    from stable_baselines3.common.monitor import Monitor
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    def factory(i: int) -> Callable[[], gym.Env[Any, Any]]:
        def make() -> gym.Env[Any, Any]:
            env: gym.Env[Any, Any] = PhysioSessionEnv(problem=problem, observation=observation)
            if monitor:
                env = Monitor(env)
            env.reset(seed=seed + i)
            env.action_space.seed(seed + i)
            return env

        return make

    fns = [factory(i) for i in range(n_envs)]
    vec = SubprocVecEnv(fns) if backend == "subproc" else DummyVecEnv(fns)  # type: ignore[arg-type]
    vec.seed(seed)
    return vec

"""PPO through stable-baselines3 on CPU, and the policy that runs a trained PPO network.

Importing this module loads torch; the rest of ``physio_dsl.agents`` does not.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass
from typing import Any

import numpy as np
import torch
from rich.console import Console
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback, CallbackList, EvalCallback
from stable_baselines3.common.logger import Logger

from ..compile import CompiledModel
from ..compile.training import TrainingProblem
from ..env.batch_env import KernelVecEnv
from ..env.observation import ObservationEncoder, ObservationKind
from ..schema.policy import PPOSettings
from ..sim.session import SessionCore
from .action_table import TABLE_STATES, StateCodeActions
from .progress import RichProgressCallback

__all__ = ["PPOResult", "PPOPolicy", "train_ppo", "configure_torch", "cpu_count"]

FINAL_WINDOW = 100  # SB3 Monitor keeps the last 100 episodes


def cpu_count() -> int:
    """Cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not on Linux
        return os.cpu_count() or 1


def configure_torch() -> int:
    """Run torch on one thread unless ``PHYSIO_TORCH_THREADS`` says otherwise.

    PPO's networks here are tiny (two layers of 64): each matrix product is too small to
    split, and extra threads only wait on each other. Measured on the 2-core machine:
    1,358 timesteps/s on one thread against 983 on two. Larger ``net_arch`` values may
    gain from more threads; set PHYSIO_TORCH_THREADS to the number of cores then.
    """
    text = os.environ.get("PHYSIO_TORCH_THREADS", "")
    n = int(text) if text.isdigit() and int(text) > 0 else 1
    torch.set_num_threads(n)
    return n


@dataclass
class PPOResult:
    """A trained SB3 PPO model and how training went."""

    model: PPO
    observation: ObservationKind
    steps: int
    seconds: float
    episode_returns: list[float]

    @property
    def final_reward(self) -> float:
        """Mean return of the last (up to 100) training episodes."""
        tail = self.episode_returns[-FINAL_WINDOW:]
        return float(np.mean(tail)) if tail else float("nan")


class _EpisodeLog(BaseCallback):
    """Collects every finished episode's return from the Monitor infos."""

    def __init__(self) -> None:
        super().__init__()
        self.returns: list[float] = []

    def _on_step(self) -> bool:
        for info in self.locals.get("infos", []):
            ep = info.get("episode")
            if ep is not None:
                self.returns.append(float(ep["r"]))
        return True


def train_ppo(
    problem: TrainingProblem,
    settings: PPOSettings,
    seed: int,
    steps: int | None = None,
    progress: bool = True,
    eval_freq: int | None = None,
    eval_episodes: int = 90,
    console: Console | None = None,
) -> PPOResult:
    """Train SB3 PPO with ``settings`` on the problem's environment; seeded throughout.

    ``eval_freq`` (timesteps) adds an SB3 evaluation callback on a separately seeded
    environment, reporting deterministic-policy returns while training.
    """
    total = int(settings.steps if steps is None else steps)
    configure_torch()
    observation: ObservationKind = settings.observation
    # The batch kernels step all n_envs sessions in one call: the sessions, observations
    # and rewards of n_envs Monitor-wrapped PhysioSessionEnv (tests/learning/test_batch_env.py).
    env = KernelVecEnv(problem, settings.n_envs, seed, observation)
    agent = PPO(
        "MlpPolicy",
        env,
        learning_rate=settings.learning_rate,
        n_steps=settings.n_steps,
        batch_size=settings.batch_size,
        n_epochs=settings.n_epochs,
        gamma=settings.gamma,
        gae_lambda=settings.gae_lambda,
        clip_range=settings.clip_range,
        ent_coef=settings.ent_coef,
        policy_kwargs={"net_arch": list(settings.net_arch)},
        seed=seed,
        device="cpu",
        verbose=0,
    )
    # SB3's default logger makes an empty /tmp/SB3-<date> folder per run; log nowhere.
    agent.set_logger(Logger(folder=None, output_formats=[]))
    log = _EpisodeLog()
    callbacks: list[BaseCallback] = [log]
    if progress:
        callbacks.append(RichProgressCallback(total, console=console))
    if eval_freq:
        # The training env's type (SB3 warns on a mismatch); the same sessions as one
        # Monitor-wrapped PhysioSessionEnv seeded alike.
        eval_env = KernelVecEnv(problem, 1, seed + 1_000_003, observation)
        callbacks.append(
            EvalCallback(
                eval_env,
                n_eval_episodes=eval_episodes,
                eval_freq=max(1, eval_freq // settings.n_envs),
                deterministic=True,
                verbose=0,
            )
        )
    start = time.perf_counter()
    agent.learn(total_timesteps=total, callback=CallbackList(callbacks), progress_bar=False)
    seconds = time.perf_counter() - start
    env.close()
    return PPOResult(agent, observation, total, seconds, log.returns)


class PPOPolicy(StateCodeActions):
    """A trained PPO network, acting deterministically (the most probable action)."""

    def __init__(
        self, name: str, agent: PPO, model: CompiledModel, observation: ObservationKind
    ) -> None:
        self.name = name
        self.agent = agent
        self.encoder = ObservationEncoder(model, observation)
        # The action in every state code, from one forward pass over all of them (made on
        # the first call): the network is frozen once wrapped, and its choice depends on
        # the state code alone. None: too many states to tabulate.
        self._table: np.ndarray | None = None
        # One torch thread, as in training: a batch's forward pass on two threads of a
        # shared 2-core machine spends its time waiting on the other.
        configure_torch()

    def _obs(self, codes: np.ndarray) -> Any:
        obs = self.encoder.encode_batch(codes)
        return obs if self.encoder.kind != "discrete" else obs.reshape(-1)

    def act_states(self, states: np.ndarray) -> np.ndarray:
        """The most probable action in each of the state codes ``states`` [N] (how the
        kernels play a batch, set by set): read from the table of :meth:`network_actions`
        over every state code, made once; with more than ``TABLE_STATES`` states, one
        forward pass over ``states`` instead."""
        codes = np.asarray(states, dtype=np.int64).reshape(-1)
        n_states = self.encoder.n_states
        if self._table is None and n_states <= TABLE_STATES:
            self._table = self.network_actions(np.arange(n_states, dtype=np.int64))
        if self._table is None:
            return self.network_actions(codes)
        return self._table[codes]

    def network_actions(self, states: np.ndarray) -> np.ndarray:
        """The network's most probable action in each of the state codes ``states`` [N],
        from one forward pass over them all (the reference :meth:`act_states` reads)."""
        actions, _ = self.agent.predict(self._obs(states), deterministic=True)
        return np.asarray(actions, dtype=np.int64).reshape(-1)

    def action_values(self, core: SessionCore) -> np.ndarray | None:
        """The network's action probabilities in the current state."""
        obs, _ = self.agent.policy.obs_to_tensor(self._obs(np.array([core.state()])))
        with torch.no_grad():
            dist = self.agent.policy.get_distribution(obs)
            probs = dist.distribution.probs  # type: ignore[union-attr]
        return np.asarray(probs.cpu().numpy()[0], dtype=np.float64)

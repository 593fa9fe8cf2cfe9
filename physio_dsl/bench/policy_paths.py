"""Model-based and neural policies: stepped against batch sets/s; PPO training against its ceiling.

Evaluation: the belief policy and a PPO network (untrained, same cost per forward pass as
a trained one) on the same sessions, stepped from Python through one ``SessionCore`` per
session against the kernels' batch paths (the belief policy in the kernel, PPO played set
by set in batch, reading the table of its network's action in every state code).

Training: SB3 PPO timesteps per second on one Monitor-wrapped ``PhysioSessionEnv`` (the
single environment stepped from Python), on ``KernelVecEnv`` with 1 and N envs, and on
a trivial vector environment of the same observation and action spaces that does no work
at all (the ceiling: what SB3's own rollouts and updates cost on this machine).
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

__all__ = ["bench_policy_paths", "bench_ppo_training", "TrivialVecEnv"]


class _Stepped:
    """A policy asked one stepped session at a time (the path before the batch ones)."""

    kernel_name = None
    q_table = None

    def __init__(self, inner: Any) -> None:
        self.inner = inner
        self.name = inner.name

    def act(self, core: Any) -> int:
        # A PPO policy's own act reads its table; the path before asked the network.
        network = getattr(self.inner, "network_actions", None)
        if network is not None:
            return int(network(np.array([core.state()], dtype=np.int64))[0])
        return int(self.inner.act(core))


def _sets_per_s(model: Any, policy: Any, episodes_per_cell: int) -> float:
    from ..sim.simulate import cell_indices, simulate_policy

    pi, ki = cell_indices(model, episodes_per_cell)
    start = time.perf_counter()
    simulate_policy(model, policy, pi, ki, seed=1)
    return float(pi.shape[0] * model.session.n_sets) / (time.perf_counter() - start)


def bench_policy_paths(stepped_sessions: int = 4, batch_sessions: int = 500) -> dict[str, float]:
    """Sets/s of belief and PPO, stepped and batch (per (patient, pattern) cell sessions)."""
    from stable_baselines3 import PPO

    from ..agents.belief import BeliefPolicy
    from ..agents.ppo import PPOPolicy, configure_torch
    from ..compile.training import build_problem

    configure_torch()
    problem = build_problem(None)
    model = problem.model
    belief = BeliefPolicy(model)
    env = TrivialVecEnv(int(problem.model.state.card.sum()), int(model.actions.shape[0]), 1)
    ppo = PPOPolicy("ppo", PPO("MlpPolicy", env, seed=0, device="cpu"), model, "one_hot")
    for policy in (belief, _Stepped(belief), ppo, _Stepped(ppo)):  # JIT warm-up (or cache load)
        _sets_per_s(model, policy, 1)
    return {
        "belief_stepped_sets_per_s": _sets_per_s(model, _Stepped(belief), stepped_sessions),
        "belief_kernel_sets_per_s": _sets_per_s(model, belief, batch_sessions),
        "ppo_stepped_sets_per_s": _sets_per_s(model, _Stepped(ppo), stepped_sessions),
        "ppo_batch_sets_per_s": _sets_per_s(model, ppo, batch_sessions),
    }


class TrivialVecEnv(VecEnv):
    """A vector environment that does no work: zero observations of ``width`` floats, zero
    rewards, ``n_actions`` actions, every episode ``length`` steps."""

    def __init__(self, width: int, n_actions: int, n_envs: int, length: int = 18) -> None:
        self.render_mode = None
        space = spaces.Box(0.0, 1.0, shape=(width,), dtype=np.float32)
        super().__init__(n_envs, space, spaces.Discrete(n_actions))
        self._obs = np.zeros((n_envs, width), dtype=np.float32)
        self._length = length
        self._t = 0

    def reset(self) -> Any:
        """Zero observations."""
        self._t = 0
        return self._obs.copy()

    def step_async(self, actions: Any) -> None:
        """Ignore the actions."""

    def step_wait(self) -> Any:
        """Zero observations and rewards; every env's episode ends after ``length`` steps."""
        self._t += 1
        done = self._t == self._length
        infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        if done:
            self._t = 0
            for info in infos:
                info["terminal_observation"] = self._obs[0]
                info["episode"] = {"r": 0.0, "l": self._length, "t": 0.0}
        dones = np.full(self.num_envs, done)
        return self._obs.copy(), np.zeros(self.num_envs, dtype=np.float32), dones, infos

    def close(self) -> None:
        """Nothing to release."""

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        """The attribute, once per env."""
        return [getattr(self, attr_name)] * self.num_envs

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        """Set the attribute (shared by every env)."""
        setattr(self, attr_name, value)

    def env_method(self, method_name: str, *args: Any, indices: Any = None, **kw: Any) -> Any:
        """Call the method, once per env."""
        return [getattr(self, method_name)(*args, **kw)] * self.num_envs

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
        """No env is wrapped."""
        return [False] * self.num_envs


def _ppo_rate(env: Any, n_envs: int, steps: int, seed: int) -> float:
    from stable_baselines3 import PPO
    from stable_baselines3.common.logger import Logger

    # The paper's settings; the rollout per env shrinks with n_envs so that every update
    # still sees 2,048 timesteps (the same learning problem).
    agent = PPO("MlpPolicy", env, n_steps=2048 // n_envs, seed=seed, device="cpu", verbose=0)
    agent.set_logger(Logger(folder=None, output_formats=[]))
    start = time.perf_counter()
    agent.learn(total_timesteps=steps)
    return steps / (time.perf_counter() - start)


def bench_ppo_training(n_envs: int = 8, steps: int = 8192, seed: int = 0) -> dict[str, float]:
    """PPO timesteps/s on the single env, KernelVecEnv with 1 and ``n_envs``, the ceiling."""
    from ..agents.ppo import configure_torch
    from ..compile.training import build_problem
    from ..env.batch_env import KernelVecEnv
    from ..env.vector import make_vec_env

    threads = configure_torch()
    problem = build_problem(None)
    width = int(problem.model.state.card.sum())
    n_actions = int(problem.model.actions.shape[0])
    KernelVecEnv(problem, 1, seed, "one_hot").reset()  # JIT warm-up (or cache load)
    single = _ppo_rate(make_vec_env(problem, 1, seed, "one_hot"), 1, steps, seed)
    kernel_1 = _ppo_rate(KernelVecEnv(problem, 1, seed, "one_hot"), 1, steps, seed)
    kernel_n = _ppo_rate(KernelVecEnv(problem, n_envs, seed, "one_hot"), n_envs, steps, seed)
    ceiling = _ppo_rate(TrivialVecEnv(width, n_actions, n_envs), n_envs, steps, seed)
    return {
        "ppo_single_env_steps_per_s": single,
        "ppo_kernel_1_env_steps_per_s": kernel_1,
        f"ppo_kernel_{n_envs}_envs_steps_per_s": kernel_n,
        f"ppo_trivial_{n_envs}_envs_steps_per_s": ceiling,
        "kernel_n_over_single": kernel_n / single,
        "kernel_n_over_ceiling": kernel_n / ceiling,
        "n_envs": float(n_envs),
        "torch_threads": float(threads),
    }

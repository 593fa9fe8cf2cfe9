"""An SB3 vector environment over the batch kernels: N sessions, each set of all N in one call.

:class:`KernelVecEnv` plays the sessions N :class:`~physio_dsl.env.session_env.PhysioSessionEnv`
would (each env ``i`` draws its (patient, pattern) cells and episode numbers from its own
generator seeded ``seed + i``, exactly as a reset of that env does), with the same
observations, rewards and Monitor episode records, but steps them with one call of the
kernels' set-synchronous path (``batch_states``, ``batch_play``) instead of N Python
``SessionCore`` steps. Every session has the plan's fixed number of sets, so all N stay on
the same set and end together.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from stable_baselines3.common.vec_env.base_vec_env import VecEnv, VecEnvObs, VecEnvStepReturn

from ..compile.training import TrainingProblem
from ..kernels.buffers import Cells
from ..sim.kernel_inputs import kernel_model
from ..sim.records import record_arrays
from .observation import ObservationEncoder, ObservationKind
from .session_env import EPISODE_SPAN, observation_kind_for

__all__ = ["KernelVecEnv"]


class KernelVecEnv(VecEnv):
    """``n_envs`` simulated sessions of ``problem``, stepped together by the batch kernels.

    ``infos[i]`` gets ``episode`` (SB3 Monitor's ``r``, ``l``, ``t``) and
    ``terminal_observation`` at the end of each session; ``reset_infos[i]`` the session's
    patient, tolerance, pattern and episode number, as the single environment's reset.
    """

    def __init__(
        self,
        problem: TrainingProblem,
        n_envs: int,
        seed: int | None = None,
        observation: ObservationKind | None = None,
    ) -> None:
        model = problem.model
        self.model = model
        self.render_mode = None
        self.encoder = ObservationEncoder(model, observation or observation_kind_for(problem))
        n_actions = int(model.actions.shape[0])
        super().__init__(n_envs, self.encoder.space, spaces.Discrete(n_actions))
        self._kernels = model.kernels()
        self._model = kernel_model(model)
        self._n_sets = int(model.session.n_sets)
        self._log = record_arrays(model, n_envs)
        self._cells = Cells(
            np.zeros(n_envs, dtype=np.int64),
            np.zeros(n_envs, dtype=np.int64),
            np.uint64(0),
            0,
            -1.0,
            np.ones(n_envs),
            np.full(n_envs, np.nan),
        )
        self._episodes = np.zeros(n_envs, dtype=np.uint64)
        self._streams = np.zeros((n_envs, 3), dtype=np.uint64)
        self._last_pe = np.full(n_envs, np.nan)
        self._states = np.zeros(n_envs, dtype=np.int64)
        self._rewards = np.zeros(n_envs, dtype=np.float64)
        self._returns = np.zeros(n_envs, dtype=np.float64)
        self._actions = np.zeros(n_envs, dtype=np.int64)
        self._t = 0
        self._started = 0.0
        self._generators: list[np.random.Generator | None] = [None] * n_envs
        if seed is not None:
            self.seed(seed)

    def _generator(self, i: int) -> np.random.Generator:
        if self._seeds[i] is not None or self._generators[i] is None:
            self._generators[i], _ = seeding.np_random(self._seeds[i])
        generator = self._generators[i]
        assert generator is not None
        return generator

    def _begin(self) -> VecEnvObs:
        """Draw every env's next session as its reset would, and start them all."""
        m = self.model
        for i in range(self.num_envs):
            rng = self._generator(i)
            p = int(rng.integers(len(m.patient_ids)))
            k = int(rng.integers(len(m.pattern_ids)))
            episode = int(rng.integers(EPISODE_SPAN))
            self._cells.patient[i] = p
            self._cells.pattern[i] = k
            self._episodes[i] = episode
            self.reset_infos[i] = {
                "patient": m.patient_ids[p],
                "tolerance": self._tolerance(p),
                "pattern": m.pattern_ids[k],
                "episode": episode,
            }
        self._reset_seeds()
        self._reset_options()
        self._kernels.batch_begin(
            self._model, self._cells, self._episodes, self._log, self._streams, 0, self.num_envs
        )
        self._last_pe[:] = np.nan
        self._returns[:] = 0.0
        self._t = 0
        self._started = time.time()
        return self._observe()

    def _tolerance(self, p: int) -> str:
        from ..schema import TOLERANCES

        return TOLERANCES[int(self.model.cohort.tolerance[p])]

    def _observe(self) -> VecEnvObs:
        self._kernels.batch_states(
            self._model,
            self._cells,
            self._t,
            self._log,
            self._last_pe,
            0,
            self.num_envs,
            self._states,
        )
        return self.encoder.encode_batch(self._states)

    def reset(self) -> VecEnvObs:
        """Start a new session in every env (seeded by :meth:`seed` when it was called)."""
        return self._begin()

    def step_async(self, actions: np.ndarray) -> None:
        """Keep the action index of every env for :meth:`step_wait`."""
        chosen = np.asarray(actions).reshape(-1)
        if chosen.shape != (self.num_envs,) or not np.all(
            (chosen >= 0) & (chosen < self.action_space.n)  # type: ignore[attr-defined]
        ):
            raise ValueError(
                f"need one action in 0..{self.action_space.n - 1} per env"  # type: ignore[attr-defined]
            )
        self._actions[:] = chosen

    def step_wait(self) -> VecEnvStepReturn:
        """Play the current set of every session; start new sessions after the last one."""
        self._rewards[:] = 0.0
        self._kernels.batch_play(
            self._model,
            self._cells,
            self._t,
            self._actions,
            self._log,
            self._streams,
            self._last_pe,
            self._rewards,
            0,
            self.num_envs,
        )
        self._returns += self._rewards
        self._t += 1
        infos: list[dict[str, Any]] = [{"TimeLimit.truncated": False} for _ in range(self.num_envs)]
        rewards = self._rewards.astype(np.float32)
        if self._t < self._n_sets:
            return self._observe(), rewards, np.zeros(self.num_envs, dtype=bool), infos
        seconds = round(time.time() - self._started, 6)
        terminal = self.encoder.terminal()
        for i, info in enumerate(infos):
            info["terminal_observation"] = terminal
            info["episode"] = {
                "r": round(float(self._returns[i]), 6),
                "l": self._n_sets,
                "t": seconds,
            }
        return self._begin(), rewards, np.ones(self.num_envs, dtype=bool), infos

    def close(self) -> None:
        """Nothing to release (no subprocesses, no files)."""

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        """The attribute of this environment, once per env asked for."""
        return [getattr(self, attr_name) for _ in self._indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        """Set an attribute of this environment (shared by every env)."""
        setattr(self, attr_name, value)

    def env_method(
        self, method_name: str, *method_args: Any, indices: Any = None, **method_kwargs: Any
    ) -> list[Any]:
        """Call a method of this environment, once per env asked for."""
        method = getattr(self, method_name)
        return [method(*method_args, **method_kwargs) for _ in self._indices(indices)]

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
        """Whether ``wrapper_class`` is SB3's Monitor (or a base class of it): every env
        writes Monitor's episode records itself, so SB3's ``evaluate_policy`` reads them
        as it reads a Monitor-wrapped env's; no other wrapper is applied."""
        from stable_baselines3.common.monitor import Monitor

        return [issubclass(Monitor, wrapper_class) for _ in self._indices(indices)]

    def _indices(self, indices: Any) -> Sequence[int]:
        if indices is None:
            return range(self.num_envs)
        if isinstance(indices, int):
            return [indices]
        return list(indices)

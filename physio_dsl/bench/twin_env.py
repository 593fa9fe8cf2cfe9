"""The correctness twin stepped as a gymnasium environment: the bench's baseline on any plan.

The plain baselines (:mod:`.plain_env`, :mod:`.plain_numba`) model only the paper's session;
this environment plays whatever plan it is given with the twin's own equations
(:mod:`physio_dsl.twins`: the pydantic models read directly, exact decimals, its own
SplitMix64), so ``physio bench --plan`` has a pure-Python reference on every plan. It lives
here, not in the twins, because it is a benchmark: no test checks the kernels against it.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
from gymnasium import spaces

from ..schema import ExercisePlan, PatientProfile, PerformancePattern
from ..schema.policy import ActionSpec, StateSpec
from ..schema.reward import RewardSpec
from ..twins.model import baselines, n_states, pe_asked, set_outcome, state_code
from ..twins.rng import STREAM_PATIENT, SplitMix

__all__ = ["ReferenceSessionEnv"]


class ReferenceSessionEnv(gym.Env):  # type: ignore[type-arg]
    """The twin's model as a plain pure-Python gymnasium environment (the speed baseline).

    ## Action Space
    ``Discrete(len(actions))``: index into the adjustment grid (-70% ... +70%).

    ## Observation Space
    ``Discrete(n_states)``: the declared state code.

    ## Reward
    The declared reward (default Eq. 2), per set.

    ## Episode End
    After the last set of the plan.
    """

    def __init__(
        self,
        plan: ExercisePlan,
        patients: list[PatientProfile],
        patterns: list[PerformancePattern],
        reward: RewardSpec,
        state: StateSpec | None = None,
        actions: ActionSpec | None = None,
    ) -> None:
        self.plan = plan
        self.patients = patients
        self.patterns = patterns
        self.reward_spec = reward
        self.spec_state = state or StateSpec()
        self.grid = (actions or ActionSpec()).grid()
        self.goals = plan.goal_per_set()
        self.observation_space = spaces.Discrete(n_states(self.spec_state, plan))
        self.action_space = spaces.Discrete(len(self.grid))
        self._episode = 0
        self._seed = 0

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[int, dict[str, Any]]:
        super().reset(seed=seed)
        if seed is not None:
            self._seed = seed
            self._episode = 0
        pick = SplitMix(self._seed, self._episode, 4)
        self.patient = self.patients[pick.index(len(self.patients))]
        pattern = self.patterns[pick.index(len(self.patterns))]
        self.base = baselines(
            pattern,
            self.goals,
            self.patient.noise_sd,
            SplitMix(self._seed, self._episode, STREAM_PATIENT),
        )
        self._episode += 1
        self.t = 0
        self.achieved = [0] * self.plan.n_sets
        self.instructed = [0] * self.plan.n_sets
        self.last_pe: float | None = None
        return self._obs(), {}

    def _obs(self) -> int:
        t = min(self.t, self.plan.n_sets - 1)
        return state_code(
            self.spec_state,
            self.plan,
            t,
            self.patient.tolerance,
            self.achieved,
            self.instructed,
            self.last_pe,
        )

    def step(self, action: int) -> tuple[int, float, bool, bool, dict[str, Any]]:
        s = self.t
        ins, ach, pe, r, _ = set_outcome(
            self.reward_spec,
            self.patient,
            self.goals[s],
            self.base[s],
            self.grid[int(action)],
            s + 1,
            self.plan.n_sets,
        )
        self.instructed[s], self.achieved[s] = ins, ach
        if pe_asked(self.plan, s):
            self.last_pe = pe
        self.t += 1
        done = self.t >= self.plan.n_sets
        return self._obs(), r, done, False, {}

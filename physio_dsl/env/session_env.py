"""The gymnasium environment: one simulated physiotherapy session, one set per step."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from ..compile.training import TrainingProblem, build_problem
from ..errors import PhysioError
from ..loader.training import PolicySource
from ..sim.session import SessionCore, SetOutcome
from .observation import ObservationEncoder, ObservationKind

__all__ = ["EPISODE_SPAN", "PhysioSessionEnv", "observation_kind_for"]

# Episode indices are drawn from [0, 2**62) so two resets practically never meet again.
EPISODE_SPAN = 1 << 62


def observation_kind_for(problem: TrainingProblem) -> ObservationKind:
    """The observation a config implies: its PPO ``observation``, else the discrete code."""
    algo = problem.config.algorithm
    if algo.kind == "ppo":
        return algo.observation
    return "discrete"


class PhysioSessionEnv(gym.Env[Any, np.int64]):
    """A robot-led exercise session in which the agent instructs the reps of every set.

    Each episode is one session of the plan (18 sets in the paper's plan). At every step the
    agent picks an adjustment of the set's goal reps; the simulated patient (the paper's
    behaviour model, stepped through :class:`physio_dsl.sim.session.SessionCore` over the same
    numba functions as batch simulation) does the set and reports perceived exertion.

    ## Action Space
    ``Discrete(n_actions)``: index into the config's adjustment grid (the paper's 15
    actions, -70% ... +70% of the goal reps in 10% steps). Instructed reps are
    ``max(1, round_half_up(goal x (1 + adjustment)))``.

    ## Observation Space
    The declared state features (the paper's: set x tolerance x running-average reps,
    648 codes). ``observation="discrete"`` gives ``Discrete(n_states)`` (the mixed-radix
    code, first feature slowest); ``"one_hot"`` a float32 ``Box`` of one one-hot block per
    feature; ``"scaled"`` a float32 ``Box`` with each feature's code scaled to [0, 1]. The
    default is the PPO config's ``observation``, otherwise ``discrete``. Features are built
    from what the robot perceived: the reps its counter reported and the PE it heard,
    through the config's ``train.perception`` error (perfect when not declared).

    ## Reward
    The config's reward per set, by default the paper's Eq. 2:
    ``0.8 (achieved / baseline)^2 + 0.2 (1 - (PE - 3)^2 / alpha)``, clipped to [-1, 1], so
    at most 18 per episode in the paper's plan. It is computed from the true achieved reps
    and PE (what happened to the patient), never from the perceived ones.

    ## Starting State
    Each reset draws a (patient, pattern) cell uniformly from the cohort and an episode
    index with the environment's seeded generator; the episode index seeds the patient's
    baseline reps (SplitMix64 streams), so the same seed replays the same sessions.

    ## Episode End
    Terminated after the plan's last set. Never truncated (sessions have a fixed length).

    ## Arguments
    ``plan``, ``patients``, ``patterns`` (paths) and ``policy_config`` (a path or a
    :class:`PolicyConfig`) as in :func:`physio_dsl.compile.training.build_problem`; all
    default to the shipped paper setup. ``problem`` passes an already compiled problem.
    ``observation`` overrides the observation kind, ``render_mode`` may be ``"ansi"``.

    ## Version History
    * v0: initial version (paper model, Eq. 2 reward, declared state features).
    * v1: observations through the declared perception error; ``info`` gains
      ``observed_reps`` and ``reported_pe`` (identical to v0 with perfect perception).
    """

    metadata = {"render_modes": ["ansi"], "render_fps": 4}

    def __init__(
        self,
        plan: str | Path | None = None,
        patients: Sequence[str | Path] | None = None,
        patterns: Sequence[str | Path] | None = None,
        policy_config: PolicySource = None,
        observation: ObservationKind | None = None,
        render_mode: str | None = None,
        problem: TrainingProblem | None = None,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise PhysioError(f"render_mode must be one of {self.metadata['render_modes']}")
        self.problem = problem or build_problem(policy_config, plan, patients, patterns)
        self.model = self.problem.model
        self.encoder = ObservationEncoder(
            self.model, observation or observation_kind_for(self.problem)
        )
        self.observation_space = self.encoder.space
        self.n_actions = int(self.model.actions.shape[0])
        self.action_space = spaces.Discrete(self.n_actions)
        self.render_mode = render_mode
        self.core: SessionCore | None = None
        self.last: SetOutcome | None = None
        self.total_reward = 0.0

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[Any, dict[str, Any]]:
        """Start a session with a uniformly drawn (patient, pattern) cell.

        ``options`` may fix ``patient``, ``pattern`` (indices) and ``episode``.
        """
        super().reset(seed=seed)
        opts = options or {}
        m = self.model
        p = int(opts.get("patient", self.np_random.integers(len(m.patient_ids))))
        k = int(opts.get("pattern", self.np_random.integers(len(m.pattern_ids))))
        episode = int(opts.get("episode", self.np_random.integers(EPISODE_SPAN)))
        self.core = SessionCore(m, p, k, seed=0, episode=episode)
        self.last = None
        self.total_reward = 0.0
        info = {
            "patient": m.patient_ids[p],
            "tolerance": self.core.tolerance,
            "pattern": m.pattern_ids[k],
            "episode": episode,
        }
        return self.encoder.encode(self.core.state()), info

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        """Do the current set with action index ``action``."""
        if self.core is None:
            raise PhysioError("call reset() before step()")
        if self.core.done:
            raise PhysioError("the session is over; call reset()")
        if not self.action_space.contains(action):
            raise PhysioError(f"action must be an integer in 0..{self.n_actions - 1}")
        outcome = self.core.step(int(action))
        self.last = outcome
        self.total_reward += outcome.reward
        terminated = self.core.done
        obs = self.encoder.terminal() if terminated else self.encoder.encode(self.core.state())
        info = {
            "set": outcome.set_number,
            "requested_reps": outcome.requested_reps,
            "instructed_reps": outcome.instructed_reps,
            "shield": outcome.shield,
            "baseline_reps": outcome.baseline_reps,
            "achieved_reps": outcome.achieved_reps,
            "pe_score": outcome.pe_score,
            "pe_asked": outcome.pe_asked,
            "observed_reps": outcome.observed_reps,
            "reported_pe": outcome.reported_pe,
        }
        return obs, float(outcome.reward), terminated, False, info

    def render(self) -> str | None:  # type: ignore[override]
        """A one-line text summary of the last set (``render_mode="ansi"``)."""
        if self.render_mode != "ansi":
            return None
        core = self.core
        if core is None:
            return "no session yet (call reset)\n"
        if self.last is None:
            return (
                f"{self.model.patient_ids[core.patient]} on "
                f"{self.model.pattern_ids[core.pattern]}: session of {core.n_sets} sets\n"
            )
        o = self.last
        heard = f", says PE {o.pe_score:.1f}" if o.pe_asked else ""
        return (
            f"set {o.set_number:2d}/{core.n_sets} {o.mode} {o.exercise}: goal {o.goal_reps}, "
            f"instructed {o.instructed_reps} ({o.action:+.0%}), did {o.achieved_reps} "
            f"(could {o.baseline_reps}){heard}; reward {o.reward:.3f}, "
            f"total {self.total_reward:.3f}\n"
        )

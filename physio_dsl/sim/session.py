"""One live session, stepped set by set from Python over the same numba model functions.

The gymnasium environment, the TUI's session runner and the model-based policies all step
sessions through :class:`SessionCore`, so there is one implementation of the patient model
(the kernels) whether a session runs in a batch or one key press at a time. A core run
with a built-in policy reproduces :func:`physio_dsl.sim.simulate.simulate` bit for bit.

The robot's state, rules and models see what it perceived (``observed`` reps, ``reported``
PE, drawn from the model's declared perception error); rewards use what really happened.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..compile import CompiledModel
from ..errors import PhysioError
from ..kernels.episode import (
    greedy_action,
    heuristic_next,
    nearest_action,
    oracle_action,
)
from ..kernels.expression import N_VARIABLES, STACK_SIZE
from ..kernels.model import achieved_reps, instructed_reps, pe_score, sample_baselines, set_reward
from ..kernels.rng import (
    STREAM_PATIENT,
    STREAM_PERCEPTION,
    STREAM_POLICY,
    next_index,
    stream_state,
)
from ..kernels.sensing import observe_reps, report_pe
from ..kernels.state import encode_state, feature_code
from ..schema import EXERCISES, MODES, TOLERANCES

__all__ = ["SetOutcome", "SessionCore"]


@dataclass(frozen=True)
class SetOutcome:
    """What happened in one set."""

    set_number: int  # 1-based
    phase: int  # 1-based
    mode: str
    exercise: str
    set_in_block: int  # 1-based
    goal_reps: int
    action: float
    action_index: int  # -1 when the instruction was typed in (wizard mode)
    instructed_reps: int
    baseline_reps: int
    achieved_reps: int
    pe_score: float
    pe_asked: bool
    reward: float
    terms: dict[str, float] = field(default_factory=dict)
    state: int = 0
    observed_reps: int = 0  # reps the robot counted
    reported_pe: float | None = None  # PE the robot heard; None: not asked or not understood


class SessionCore:
    """A single simulated session that advances one set per :meth:`step`."""

    def __init__(
        self,
        model: CompiledModel,
        patient: int,
        pattern: int,
        seed: int = 0,
        episode: int = 0,
        noise_sd: float | None = None,
    ) -> None:
        if not 0 <= patient < len(model.patient_ids):
            raise PhysioError(f"patient index {patient} out of range")
        if not 0 <= pattern < len(model.pattern_ids):
            raise PhysioError(f"pattern index {pattern} out of range")
        self.model = model
        self.patient = patient
        self.pattern = pattern
        self.seed = seed
        self.episode = episode
        c = model.cohort
        n = model.session.n_sets
        sd = float(c.noise_sd[patient]) if noise_sd is None else float(noise_sd)
        self.noise_sd = sd
        self.baseline = np.zeros(n, dtype=np.int64)
        self.multiplier = np.zeros(n, dtype=np.float64)
        values = np.zeros(c.knot_set.shape[1], dtype=np.float64)
        rng = np.uint64(
            stream_state(np.uint64(seed), np.uint64(episode), np.uint64(STREAM_PATIENT))
        )
        sample_baselines(
            c, pattern, sd, model.session.goal, rng, values, self.baseline, self.multiplier
        )
        # numba hands uint64 back as a Python int: re-wrap so it is not retyped as int64.
        self._policy_rng = np.uint64(
            stream_state(np.uint64(seed), np.uint64(episode), np.uint64(STREAM_POLICY))
        )
        self._perception_rng = np.uint64(
            stream_state(np.uint64(seed), np.uint64(episode), np.uint64(STREAM_PERCEPTION))
        )
        self.instructed = np.zeros(n, dtype=np.int64)
        self.achieved = np.zeros(n, dtype=np.int64)
        self.pe = np.zeros(n, dtype=np.float64)
        # What the robot perceived: counted reps, and the PE heard (NaN: none heard).
        self.observed = np.zeros(n, dtype=np.int64)
        self.reported = np.full(n, np.nan, dtype=np.float64)
        self.last_pe = float("nan")
        self.t = 0
        self.outcomes: list[SetOutcome] = []
        self._heuristic = int(nearest_action(model.actions, 0.0))
        self._variables = np.zeros(N_VARIABLES, dtype=np.float64)
        self._stack = np.zeros(STACK_SIZE, dtype=np.float64)
        self._terms = np.zeros(len(model.term_names), dtype=np.float64)

    @property
    def n_sets(self) -> int:
        """Number of sets in the session."""
        return int(self.model.session.n_sets)

    @property
    def done(self) -> bool:
        """True once every set has been done."""
        return self.t >= self.n_sets

    @property
    def tolerance(self) -> str:
        """The patient's tolerance id."""
        return TOLERANCES[int(self.model.cohort.tolerance[self.patient])]

    def _check_running(self) -> None:
        if self.done:
            raise PhysioError("the session is over")

    def state(self) -> int:
        """The state code the robot observes before the current set."""
        self._check_running()
        m = self.model
        return int(
            encode_state(
                m.state,
                m.session,
                self.t,
                int(m.cohort.tolerance[self.patient]),
                self.observed,
                self.instructed,
                self.last_pe,
            )
        )

    def features(self) -> dict[str, int]:
        """Each state feature's code before the current set."""
        self._check_running()
        m = self.model
        tol = int(m.cohort.tolerance[self.patient])
        return {
            name: int(
                feature_code(
                    m.state, f, m.session, self.t, tol, self.observed, self.instructed, self.last_pe
                )
            )
            for f, name in enumerate(m.feature_names)
        }

    def choose(self, policy: str, q_table: np.ndarray | None = None) -> int:
        """The action index a built-in policy (or a Q-table) picks for the current set."""
        self._check_running()
        m = self.model
        if policy == "fixed":
            return int(nearest_action(m.actions, 0.0))
        if policy == "random":
            rng, a = next_index(self._policy_rng, m.actions.shape[0])
            self._policy_rng = np.uint64(rng)
            return int(a)
        if policy == "heuristic":
            return self._heuristic
        if policy == "oracle":
            return self.action_values_oracle_argmax()
        if policy == "table":
            if q_table is None:
                raise PhysioError("the table policy needs a Q-table")
            return int(greedy_action(q_table, self.state()))
        raise PhysioError(f"unknown built-in policy '{policy}'")

    def action_values_oracle_argmax(self) -> int:
        """The oracle's action: highest reward given the hidden baseline."""
        m = self.model
        s = self.t
        return int(
            oracle_action(
                m.reward,
                m.actions,
                int(m.session.goal[s]),
                int(self.baseline[s]),
                self.patient,
                m.cohort,
                s,
                self.n_sets,
                self._variables,
                self._stack,
                self._terms.copy(),
            )
        )

    def preview(self, action: float) -> tuple[int, int, float, float]:
        """(instructed, achieved, pe, reward) if ``action`` were taken now (uses the baseline)."""
        self._check_running()
        m = self.model
        s = self.t
        goal = int(m.session.goal[s])
        instructed = int(instructed_reps(goal, action))
        return self._outcome(instructed, action)[:4]

    def _outcome(
        self, instructed: int, action: float, achieved: int | None = None, pe: float | None = None
    ) -> tuple[int, int, float, float, np.ndarray]:
        m = self.model
        c = m.cohort
        p = self.patient
        s = self.t
        baseline = int(self.baseline[s])
        ach = int(achieved_reps(instructed, baseline)) if achieved is None else int(achieved)
        score = (
            float(
                pe_score(
                    instructed,
                    baseline,
                    c.pe_under1[p],
                    c.pe_over1[p],
                    c.pe_saturation[p],
                    c.pe_optimal[p],
                    c.pe_min[p],
                    c.pe_max[p],
                )
            )
            if pe is None
            else float(pe)
        )
        terms = np.zeros(len(m.term_names), dtype=np.float64)
        r = float(
            set_reward(
                m.reward,
                ach,
                baseline,
                instructed,
                int(m.session.goal[s]),
                score,
                action,
                s + 1,
                self.n_sets,
                float(c.pe_optimal[p]),
                self._variables,
                self._stack,
                terms,
            )
        )
        return instructed, ach, score, r, terms

    def _perceive(self, achieved: int, pe: float, asked: bool) -> tuple[int, float]:
        """(counted reps, heard PE or NaN) through the declared perception error."""
        p = self.model.perception
        rng, seen = observe_reps(self._perception_rng, achieved, p.miss_rate, p.extra_rate)
        rng, heard = report_pe(
            np.uint64(rng), pe, asked, p.pe_bias, p.pe_sd, p.pe_round, p.unrecognised_rate
        )
        self._perception_rng = np.uint64(rng)
        return int(seen), float(heard)

    def step(
        self,
        action_index: int | None = None,
        *,
        instructed: int | None = None,
        achieved: int | None = None,
        pe: float | None = None,
    ) -> SetOutcome:
        """Do the current set.

        Args:
            action_index: index into the action grid; or give ``instructed`` instead.
            instructed: reps typed in by a human wizard (overrides the grid).
            achieved: reps the (role-played) patient reports, instead of Eq. 1.
            pe: the (role-played) patient's PE, instead of the simulated one.
        """
        self._check_running()
        m = self.model
        s = self.t
        goal = int(m.session.goal[s])
        state = self.state()
        if instructed is None:
            if action_index is None or not 0 <= action_index < m.actions.shape[0]:
                raise PhysioError(f"action index must be in 0..{m.actions.shape[0] - 1}")
            action = float(m.actions[action_index])
            instructed = int(instructed_reps(goal, action))
        else:
            if instructed < 1:
                raise PhysioError("instructed reps must be at least 1")
            action = instructed / goal - 1.0
            action_index = -1
        instructed, ach, score, r, terms = self._outcome(instructed, action, achieved, pe)
        asked = bool(m.session.ask_pe[s] == 1)
        seen, heard = self._perceive(ach, score, asked)
        understood = heard == heard
        self.instructed[s] = instructed
        self.achieved[s] = ach
        self.pe[s] = score
        self.observed[s] = seen
        self.reported[s] = heard
        if understood:
            self.last_pe = heard
        self._heuristic = int(
            heuristic_next(m.actions, self._heuristic, goal, instructed, seen, understood, heard)
        )
        outcome = SetOutcome(
            set_number=s + 1,
            phase=int(m.session.phase[s]) + 1,
            mode=MODES[int(m.session.mode[s])],
            exercise=EXERCISES[int(m.session.exercise[s])],
            set_in_block=int(m.session.set_in_block[s]) + 1,
            goal_reps=goal,
            action=action,
            action_index=int(action_index),
            instructed_reps=instructed,
            baseline_reps=int(self.baseline[s]),
            achieved_reps=ach,
            pe_score=score,
            pe_asked=asked,
            reward=r,
            terms={name: float(terms[i]) for i, name in enumerate(m.term_names)},
            state=state,
            observed_reps=seen,
            reported_pe=heard if understood else None,
        )
        self.outcomes.append(outcome)
        self.t += 1
        return outcome

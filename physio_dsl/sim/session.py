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
from ..kernels.buffers import Cell, SetInput, SetLog
from ..kernels.model import instructed_reps
from ..kernels.rng import (
    STREAM_EXPLORE,
    STREAM_PAIN,
    STREAM_PERCEPTION,
    STREAM_POLICY,
    STREAM_ROM,
    stream_state,
)
from ..kernels.rules import heuristic_next, nearest_action
from ..schema import MODES, TOLERANCES
from ..schema.safety import PAIN_LEVELS
from .kernel_inputs import NO_TABLE, kernel_model, policy_code
from .records import logged_values, record_arrays, rule_name

__all__ = ["SetOutcome", "SessionCore"]


@dataclass(frozen=True)
class SetOutcome:
    """What happened in one set: where it is in the session, the action taken, and (from
    ``action_index`` on) the record columns the per-set log declares
    (:class:`~physio_dsl.kernels.buffers.SetLog`, read by ``logged_values``)."""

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
    requested_reps: int = 0  # asked for by the policy or a person, before the safety limits
    shield: str | None = None  # the safety rule that changed the instruction; None: none
    pain: str | None = None  # the pain heard in the answer (none, mentioned, strong); None:
    # not asked, or no pain known (a model whose patients report none, a score sent)
    rom: float | None = None  # the range of motion measured, degrees; None: none (a model
    # without ROM, a skipped set, none sent live)
    propensity: float = 1.0  # the behaviour policy's probability of this action (explore)

    @property
    def skipped(self) -> bool:
        """True when a safety rule skipped the set (it ended the block or the session)."""
        return self.instructed_reps == 0


class SessionCore:
    """A single simulated session that advances one set per :meth:`step`.

    Every set is played by the model's compiled ``play_set``, the same function the batch
    kernels call, so a core run with a built-in policy reproduces
    :func:`physio_dsl.sim.simulate.simulate` bit for bit.
    """

    def __init__(
        self,
        model: CompiledModel,
        patient: int,
        pattern: int,
        seed: int = 0,
        episode: int = 0,
        noise_sd: float | None = None,
        capacity: float = 1.0,
        carried_pe: float = float("nan"),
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
        self._kernels = model.kernels()
        self._model = kernel_model(model)
        n = model.session.n_sets
        sd = float(model.cohort.noise_sd[patient]) if noise_sd is None else float(noise_sd)
        self.noise_sd = sd
        # One session's rows of the batch record arrays: the same columns, the same kernels.
        self.log = SetLog(*(rows[0] for rows in record_arrays(model, 1)))
        self.log.reported[:] = np.nan
        self.log.propensity[:] = 1.0
        self.multiplier = np.zeros(n, dtype=np.float64)
        # The mean PE heard in the patient's last session (a course; NaN: none carried).
        self.carried_pe = float(carried_pe)
        # The day's capacity scale (a course's fatigue and progress; 1.0 otherwise).
        self.capacity = float(capacity)
        # The session the kernels play: patient, pattern, where its streams start, its noise,
        # the day's capacity scale and the PE carried from the last session.
        self.cell = Cell(
            patient,
            pattern,
            np.uint64(seed),
            np.uint64(episode),
            sd,
            self.capacity,
            self.carried_pe,
        )
        self._kernels.session_start(self._model, self.cell, self.log, self.multiplier)
        # Each generator of the set step starts where the batch kernels' does for this
        # episode; numba hands uint64 back as a Python int: re-wrap so it is not retyped.
        streams = (STREAM_POLICY, STREAM_PERCEPTION, STREAM_PAIN, STREAM_ROM, STREAM_EXPLORE)
        origin = np.uint64(seed), np.uint64(episode)
        start = (np.uint64(stream_state(*origin, np.uint64(k))) for k in streams)
        (
            self._policy_rng,
            self._perception_rng,
            self._pain_rng,
            self._rom_rng,
            self._explore_rng,
        ) = start
        self._propensity = 1.0  # of the current set's action (explore sets it)
        self.last_pe = float("nan")
        self.t = 0
        self.outcomes: list[SetOutcome] = []
        self._fixed = int(nearest_action(model.actions, 0.0))
        self._heuristic = self._fixed
        # A table's fallback in states it never visited: the heuristic rule stepped from
        # the action actually taken (the batch kernel's rule; the heuristic policy's own
        # state above also survives a wizard's override).
        self._fallback = self._heuristic
        self._terms = np.zeros((1, len(model.term_names)), dtype=np.float64)  # previews

    def __getattr__(self, name: str) -> np.ndarray:
        # What happened so far, per set, by its SetLog name (core.baseline, core.reported...):
        # views of the log the kernels fill.
        log = self.__dict__.get("log")  # absent while a copy is being built
        if log is not None and name in SetLog._fields:
            return getattr(log, name)  # type: ignore[no-any-return]
        raise AttributeError(name)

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
        return int(
            self._kernels.session_state(self._model, self.cell, self.t, self.log, self.last_pe)
        )

    def features(self) -> dict[str, int]:
        """Each state feature's code before the current set (the state's mixed-radix digits)."""
        state = self.state()
        spec = self.model.state
        return {
            name: int(state // int(spec.stride[f]) % int(spec.card[f]))
            for f, name in enumerate(self.model.feature_names)
        }

    def choose(self, policy: str, q_table: np.ndarray | None = None) -> int:
        """The action index a built-in policy (or a Q-table) picks for the current set.

        The kernels' own dispatch (``choose``, as the batch kernel calls it): the random
        policy draws from this session's STREAM_POLICY generator, the oracle reads the
        hidden baseline, the table falls back on the heuristic in states never visited.
        """
        self._check_running()
        code = policy_code(policy, q_table, self.model)
        state = self.state() if policy == "table" else 0
        a, rng, _ = self._kernels.session_choose(
            self._model,
            code,
            self.patient,
            self.t,
            state,
            q_table if q_table is not None else NO_TABLE,
            self.log,
            (self._fixed, self._heuristic, self._fallback),
            self._policy_rng,
            self._terms,
        )
        self._policy_rng = np.uint64(rng)
        return int(a)

    def explore(self, action_index: int, uniform: bool = False) -> tuple[int, float]:
        """(action index taken, its probability) when the model explores around the policy's
        ``action_index`` for the current set (the kernels' ``explore``, within the limits);
        ``uniform``: the policy drew it uniformly (random). The next :meth:`step` logs the
        probability; without exploration the action stands."""
        self._check_running()
        n = int(self.model.actions.shape[0])
        own = 1.0 / n if uniform else 1.0
        if self.model.explore <= 0.0:
            self._propensity = own
            return int(action_index), own
        a, p, rng = self._kernels.session_explore(
            self._model, self.t, int(action_index), bool(uniform), self.log, self._explore_rng
        )
        self._explore_rng = np.uint64(rng)
        self._propensity = float(p)
        return int(a), float(p)

    def preview(self, action: float) -> tuple[int, int, float, float]:
        """(instructed, achieved, pe, reward) if ``action`` were taken now (uses the baseline)."""
        self._check_running()
        s = self.t
        instructed = int(instructed_reps(int(self.model.session.goal[s]), action))
        achieved, pe, reward = self._kernels.session_outcome(
            self._model,
            self.patient,
            s,
            instructed,
            float(action),
            int(self.log.baseline[s]),
            self._terms,
        )
        return instructed, int(achieved), float(pe), float(reward)

    def shield(self, requested: int) -> tuple[int, str | None]:
        """(instructed reps, rule) the plan's safety limits give the current set when
        ``requested`` reps are asked for; 0 reps: a rule skips the set."""
        self._check_running()
        reps, rule, _ = self._kernels.session_shield(self._model, self.t, int(requested), self.log)
        return int(reps), rule_name(int(rule))

    def rest_due(self) -> bool:
        """True when the limits call for a rest before the current set (see
        :meth:`rest_rule`)."""
        return self.rest_rule() is not None

    def rest_rule(self) -> str | None:
        """The rule that calls for a rest before the current set: ``stop_if_pain`` (pain
        heard after the last one, ``on_pain: rest``) or ``stop_if_pe_at_least`` (high
        exertion heard, ``on_high_pe: rest``); None: no rest."""
        self._check_running()
        return rule_name(int(self._kernels.session_shield(self._model, self.t, 1, self.log)[2]))

    def step(
        self,
        action_index: int | None = None,
        *,
        instructed: int | None = None,
        achieved: int | None = None,
        pe: float | None = None,
        confirmed: bool = False,
        perceived: bool = False,
        pain: str | None = None,
        rom: float | None = None,
    ) -> SetOutcome:
        """Do the current set; the plan's safety limits decide what is instructed.

        Args:
            action_index: index into the action grid; or give ``instructed`` instead.
            instructed: reps typed in by a human wizard (overrides the grid).
            achieved: reps the (role-played) patient reports, instead of Eq. 1.
            pe: the (role-played) patient's PE, instead of the simulated one.
            confirmed: a person confirmed ``instructed`` outside the limits: it stands and
                is logged as ``confirmed_override``.
            perceived: ``achieved`` and ``pe`` are what the robot counted and heard in a
                live session (no perception error is drawn on top).
            pain: the pain heard in the answer (``none``, ``mentioned``, ``strong``),
                instead of the patient model's; in a live session None is no pain read.
            rom: the range of motion measured in the set (degrees), instead of the patient
                model's; in a live session None is none measured.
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
        choice = SetInput(
            int(action_index),
            int(instructed),
            float(action),
            -1 if achieved is None else int(achieved),
            float("nan") if pe is None else float(pe),
            1 if confirmed else 0,
            1 if perceived else 0,
            -1 if pain is None else PAIN_LEVELS.index(pain),
            float("nan") if rom is None else float(rom),
        )
        self.log.state[s] = state
        self.log.propensity[s] = self._propensity
        self._propensity = 1.0
        reward, rng = self._kernels.session_play(
            self._model,
            self.patient,
            s,
            choice,
            self.log,
            self._perception_rng,
            self._pain_rng,
            self._rom_rng,
        )
        self._perception_rng = np.uint64(rng)
        log = self.log
        observed = int(log.observed[s])
        reported = float(log.reported[s])
        instructed = int(log.instructed[s])
        understood = reported == reported
        if understood:
            self.last_pe = reported
        self._heuristic = int(
            heuristic_next(m.actions, self._heuristic, goal, instructed, observed, reported)
        )
        taken = action_index if action_index >= 0 else nearest_action(m.actions, action)
        self._fallback = int(heuristic_next(m.actions, taken, goal, instructed, observed, reported))
        outcome = SetOutcome(
            set_number=s + 1,
            phase=int(m.session.phase[s]) + 1,
            mode=MODES[int(m.session.mode[s])],
            exercise=m.exercise_names[int(m.session.exercise[s])],
            set_in_block=int(m.session.set_in_block[s]) + 1,
            goal_reps=goal,
            action=action,
            terms={name: float(log.terms[s, i]) for i, name in enumerate(m.term_names)},
            **logged_values(log, s),
        )
        self.outcomes.append(outcome)
        self.t += 1
        return outcome

"""One session as the robot lives it, below every front end.

:class:`SessionEngine` owns a session: the policy decides each set's reps, the plan's safety
limits shield them, the robot instructs them (in words), the set is played — by the
simulated patient, by a role-player, or by a real patient whose reps the robot counted and
whose answer it heard — and the engine gives the feedback, the rests, the safety events and
the per-set records. It waits for one thing at a time (:attr:`SessionEngine.awaiting`):
the observation of the instructed set, then, after the sets the plan asks about, the
answer. Front ends only translate: the walkthrough's :class:`~physio_dsl.walkthrough.
runner.SessionRunner` turns key presses into engine calls, the live runtime
(:mod:`physio_dsl.runtime.session`) turns protocol messages into them, and a simulated
session plays every set with :meth:`SessionEngine.play_model`.

Every set is played by :class:`~physio_dsl.sim.session.SessionCore`, the compiled set step
the batch kernels share, so a session played here with a built-in policy reproduces
``physio sim`` record for record.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..agents.policies import Policy, policy_specs, resolve_policy
from ..compile import CompiledModel
from ..compile.evaluation import plan_model
from ..errors import PhysioError
from ..loader import PlanBundle, load_plan
from ..schema import PatientProfile, PerformancePattern, StateSpec
from ..schema.borg import on_borg_scale
from ..schema.common import MAX_REPS
from ..schema.policy import LastSessionPEFeature
from ..sim.records import action_string
from ..sim.session import SessionCore, SetOutcome
from . import wording
from .cohort import find_patient, find_pattern
from .log import session_records, write_session_log
from .slots import SetSlot, session_slots
from .views import (
    AgentView,
    Feature,
    History,
    Instruction,
    Limits,
    PatientReply,
    Perceived,
    SafetyEvent,
    SetRecord,
    Upcoming,
)

__all__ = [
    "MAX_INSTRUCTED_REPS",
    "MAX_OBSERVED_REPS",
    "UNVISITED_NOTE",
    "OutsideLimits",
    "SessionEngine",
    "check_reps",
    "check_score",
]

# The most reps a person may instruct for one set, and the most a set may count (a live
# counter may count past any goal: an over-eager patient). The protocol takes these.
MAX_INSTRUCTED_REPS = MAX_REPS  # a plan's own bound on a set's reps
MAX_OBSERVED_REPS = 200

# What an agent view says when a learned table has no values for the state.
UNVISITED_NOTE = "a state its training never visited: it follows the heuristic rule"


class OutsideLimits(PhysioError):
    """A person's reps for a set fall outside the plan's safety limits (not confirmed)."""

    def __init__(self, message: str, allowed: int, rule: str | None) -> None:
        super().__init__(message)
        self.allowed = allowed
        self.rule = rule


class SessionEngine:
    """One session: a patient, a pattern and a policy, played set by set (module doc)."""

    def __init__(
        self,
        bundle: PlanBundle,
        patient: PatientProfile,
        pattern: PerformancePattern,
        policy: str | Path = "heuristic",
        seed: int = 0,
        last_pe: float | None = None,
        explore: float | None = None,
    ) -> None:
        if last_pe is not None and not on_borg_scale(last_pe):
            raise PhysioError(f"the last session's mean PE must be between 0 and 10, got {last_pe}")
        self.bundle = bundle
        # The mean PE heard in the patient's previous session (None: none), what a
        # last_session_pe state feature reads; the patient model does not use it.
        self.last_pe = last_pe
        self.patient = patient
        self.pattern = pattern
        patients = [p for p in bundle.patients if p.id != patient.id] + [patient]
        patterns = [p for p in bundle.patterns if p.id != pattern.id] + [pattern]
        # A trained policy runs with the state and actions it was trained on (as physio
        # eval does), and every policy sees what the plan declares the robot perceives.
        state, actions = policy_specs(policy)
        self.state_spec = state or StateSpec()
        self.model: CompiledModel = plan_model(
            bundle, self.state_spec, actions, patients=patients, patterns=patterns
        )
        if explore is not None:  # --explore replaces the plan's (0: none)
            self.model = dataclasses.replace(self.model, explore=float(explore))
        self._slots = session_slots(bundle.plan)
        self.policy_spec = policy
        self._patient_index = len(patients) - 1
        self._pattern_index = len(patterns) - 1
        self._start(seed)

    @classmethod
    def from_plan(
        cls,
        plan: str | Path,
        patient: str | None = None,
        pattern: str | None = None,
        policy: str | Path = "heuristic",
        seed: int = 0,
        last_pe: float | None = None,
    ) -> SessionEngine:
        """Load a plan; ``patient`` and ``pattern`` are cohort ids or YAML files."""
        bundle = load_plan(plan)
        return cls(
            bundle,
            find_patient(bundle, patient),
            find_pattern(bundle, pattern),
            policy=policy,
            seed=seed,
            last_pe=last_pe,
        )

    def _start(self, seed: int) -> None:
        self.seed = seed
        # A fresh policy per session: learned or belief policies may keep per-session state.
        self.policy: Policy = resolve_policy(self.policy_spec, self.model)
        carried = float("nan") if self.last_pe is None else float(self.last_pe)
        self.core = SessionCore(
            self.model, self._patient_index, self._pattern_index, seed=seed, carried_pe=carried
        )
        self.sets: list[SetRecord] = []
        # The policy's decision for the set now instructed, made once (see _decision).
        self._decided: tuple[Instruction, AgentView] | None = None
        self._override: Instruction | None = None  # a person's instruction for this set
        self._confirmed = False  # the person confirmed it (outside the limits, or not)
        self._observed: int | None = None  # reps observed in this set, awaiting the answer

    def restart(self, seed: int | None = None) -> None:
        """Start the session again with ``seed`` (default: the next seed)."""
        self._start(self.seed + 1 if seed is None else seed)

    # -- where the session is ------------------------------------------------------------

    @property
    def n_sets(self) -> int:
        """Number of sets in the session."""
        return self.core.n_sets

    @property
    def done(self) -> bool:
        """True once every set is done."""
        return self.core.done

    @property
    def set_number(self) -> int:
        """The 1-based number of the next set (``n_sets + 1`` when done)."""
        return self.core.t + 1

    @property
    def awaiting(self) -> str:
        """What the session waits for: ``observation`` (of the instructed set),
        ``answer`` (to the question after it) or ``nothing`` (it is over)."""
        if self.done:
            return "nothing"
        return "answer" if self._observed is not None else "observation"

    @property
    def total_reward(self) -> float:
        """Sum of the rewards so far."""
        return float(sum(o.reward for o in self.core.outcomes))

    @property
    def last(self) -> SetRecord | None:
        """The most recent finished set."""
        return self.sets[-1] if self.sets else None

    @property
    def perception_declared(self) -> bool:
        """True when the plan declares a perception error (``evaluate.perception``)."""
        return self.bundle.plan.evaluate.perception is not None

    @property
    def sets_per_block(self) -> int:
        """Sets in each block."""
        return self.bundle.plan.sets_per_block

    @property
    def reads_last_pe(self) -> bool:
        """True when the policy's state has a ``last_session_pe`` feature."""
        return any(isinstance(f, LastSessionPEFeature) for f in self.state_spec.features)

    @property
    def tolerance(self) -> str:
        """The patient's exertion tolerance group."""
        return self.patient.tolerance

    @property
    def term_weights(self) -> dict[str, float]:
        """Each reward term's weight, by name."""
        return {t.name: float(t.weight) for t in self.bundle.reward.terms}

    def layout(self) -> tuple[SetSlot, ...]:
        """Every set's place in the session, in order."""
        return self._slots

    def asks_pe(self, set_number: int) -> bool:
        """Whether the robot asks about exertion after 1-based set ``set_number``."""
        return self._slots[set_number - 1].asks_pe

    # -- the set now instructed ----------------------------------------------------------

    @property
    def instruction(self) -> Instruction | None:
        """What the robot instructs for the next set (a person's override, else the
        policy's); None when done."""
        if self.done:
            return None
        return self._override or self._decision()[0]

    @property
    def agent(self) -> AgentView | None:
        """The agent's state and action values for the next set; None when done."""
        return None if self.done else self._decision()[1]

    def _decision(self) -> tuple[Instruction, AgentView]:
        """The policy's decision for the next set, made once: random and learned policies
        consume their random stream or update beliefs when they act, so acting twice
        would change the session."""
        if self._decided is None:
            core = self.core
            chosen = int(self.policy.act(core))
            # The plan's exploration within the limits (the action stands without it); the
            # set then logs the probability of the action taken.
            chosen = core.explore(chosen, uniform=self.policy.kernel_name == "random")[0]
            raw = self.policy.action_values(core)
            values = None if raw is None else tuple(float(v) for v in np.asarray(raw).ravel())
            kind = None
            if values is not None:
                is_prob = all(v >= 0 for v in values) and abs(sum(values) - 1.0) < 1e-6
                kind = "probability" if is_prob else "value"
            note = None
            if values is None and self.policy.kernel_name == "table":
                note = UNVISITED_NOTE
            agent = AgentView(
                state=core.state(),
                features=self._features(),
                actions=tuple(float(a) for a in self.model.actions),
                chosen=chosen,
                values=values,
                values_kind=kind,
                note=note,
            )
            action = float(self.model.actions[chosen])
            requested = core.preview(action)[0]
            self._decided = (self._instruct(requested, chosen, action, "policy"), agent)
        return self._decided

    def _features(self) -> tuple[Feature, ...]:
        specs: dict[str, object] = {f.kind: f for f in self.state_spec.features}
        return tuple(
            Feature(
                name,
                int(code),
                wording.feature_label(specs.get(name), name, code, self.model.exercise_names),
            )
            for name, code in self.core.features().items()
        )

    def _instruct(
        self, requested: int, index: int, action: float, source: str, confirmed: bool = False
    ) -> Instruction:
        """The instruction of the current set for ``requested`` reps, within the limits
        (a confirmed override stands as asked)."""
        reps, rule = self.core.shield(requested)
        if confirmed and reps != requested:
            reps, rule = requested, "confirmed_override"
        slot = self._slots[self.core.t]
        exercise = self.bundle.exercises[slot.exercise].entry
        spoken, caption = wording.instruction_words(
            slot.mode, exercise.spoken_name(slot.exercise), slot.side, reps, rule
        )
        return Instruction(
            set_number=slot.set_number,
            n_sets=len(self._slots),
            phase=slot.phase,
            block=slot.block,
            n_blocks=self._slots[-1].block,
            set_in_block=slot.set_in_block,
            sets_per_block=max(s.set_in_block for s in self._slots),
            mode=slot.mode,
            exercise=slot.exercise,
            goal_reps=slot.goal_reps,
            action_index=index,
            action=action,
            instructed_reps=reps,
            source=source,
            spoken=spoken,
            caption=caption,
            demonstration=wording.demonstration(exercise, slot.mode, slot.side, reps),
            action_string=action_string(slot.mode, slot.exercise, slot.set_in_block, reps),
            requested_reps=requested,
            shield=rule,
            side=slot.side,
            sensors=wording.sensor_placement(slot.side),
            animation=exercise.animation or "",
        )

    # -- a person's instruction and the limits -------------------------------------------

    def override_check(self, reps: int) -> tuple[int, str | None]:
        """(reps the limits allow, the rule) if a person instructed ``reps`` for the next set."""
        if self.done:
            raise PhysioError("the session is over")
        return self.core.shield(
            check_reps(reps, "instructed reps", low=1, high=MAX_INSTRUCTED_REPS)
        )

    def limits(self) -> Limits:
        """The reps a person may instruct for the next set without confirming.

        The shield is a clamp: every rule caps or floors the requested reps, so what it
        allows is its value at the least and the most a person may ask (1 and
        :data:`MAX_INSTRUCTED_REPS`).
        """
        low = self.override_check(1)[0]
        high = self.override_check(MAX_INSTRUCTED_REPS)[0]
        return Limits(min_reps=max(1, low), max_reps=min(MAX_INSTRUCTED_REPS, high))

    def override(self, reps: int, confirmed: bool = False) -> Instruction:
        """A person instructs ``reps`` for the next set instead of the policy (the
        policy's decision is made first all the same, so its streams advance as usual).

        Raises:
            OutsideLimits: ``reps`` outside the limits and not ``confirmed``.
            PhysioError: once the set is observed, or when the session is over.
        """
        if self.done:
            raise PhysioError("the session is over: restart it to play again")
        if self._observed is not None:
            raise PhysioError(
                f"set {self.set_number} is done and waits for the answer; an override "
                "changes a set before it is done"
            )
        self._decision()
        reps = check_reps(reps, "instructed reps", low=1, high=MAX_INSTRUCTED_REPS)
        goal = self._slots[self.core.t].goal_reps
        instruction = self._instruct(reps, -1, reps / goal - 1.0, "wizard", confirmed)
        if instruction.instructed_reps != reps:
            allowed = instruction.instructed_reps
            what = "skips this set" if allowed == 0 else f"allows {allowed}"
            raise OutsideLimits(
                f"{reps} reps is outside the plan's safety limits (rule {instruction.shield} "
                f"{what}); confirm to instruct {reps} anyway",
                allowed,
                instruction.shield,
            )
        self._override, self._confirmed = instruction, bool(confirmed)
        return instruction

    # -- what the safety limits and the plan do before a set -----------------------------

    def safety_event(self) -> SafetyEvent | None:
        """What the limits do before the next set: a rest, the end of the block, a stop."""
        if self.done:
            return None
        instruction = self._decision()[0]
        safety = self.bundle.plan.safety
        if instruction.skipped and instruction.shield is not None:
            if instruction.shield == "max_sets_at_high_pe":
                return SafetyEvent("stop", instruction.shield, 0, wording.STOP_WORDS)
            if instruction.shield == "stop_if_pain" and safety is not None:
                if safety.pain_action == "stop":
                    return SafetyEvent("stop", instruction.shield, 0, wording.PAIN_STOP_WORDS)
                words = wording.PAIN_END_BLOCK_WORDS
                return SafetyEvent("end_block", instruction.shield, 0, words)
            return SafetyEvent("end_block", instruction.shield, 0, wording.END_BLOCK_WORDS)
        rule = self.core.rest_rule() if safety is not None else None
        if safety is not None and rule is not None:
            planned = self.bundle.plan.rest_before(self.core.t)[0]
            seconds = max(safety.rest_seconds, planned)
            if rule == "stop_if_pain":
                words = wording.pain_rest_words(seconds)
            else:
                words = wording.safety_rest_words(seconds)
            return SafetyEvent("rest", rule, seconds, words)
        return None

    def planned_rest(self) -> SafetyEvent | None:
        """The rest the plan schedules before the next set (``rest:``), if any.

        A safety rest (:meth:`safety_event`) takes its place; the longer of the two is kept.
        """
        if self.done:
            return None
        seconds, kind = self.bundle.plan.rest_before(self.core.t)
        if kind is None or seconds <= 0:
            return None
        words = wording.planned_rest_words(seconds, kind == "between_blocks")
        return SafetyEvent("rest", kind, seconds, words)

    def advance(self, limit: int | None = None) -> Upcoming:
        """What comes before the next set that is not skipped, as a live session says it.

        Sets a safety rule skips (it ended the block or the session) are played at once by
        the patient model (at most ``limit`` of them: a replay stops where its log ends;
        then ``instruction`` is None with the session not done). Without skipped sets, the
        rest before the next set is the safety rest, else the plan's.
        """
        skipped: list[SetRecord] = []
        event = None
        while not self.done:
            if limit is not None and len(skipped) >= limit:
                return Upcoming(tuple(skipped), event, None, None)
            next_event = self.safety_event()
            if not self._decision()[0].skipped:
                break
            event = next_event or event
            skipped.append(self.play_model())
        stopped = event is not None and event.kind == "stop"
        if self.done or stopped:
            return Upcoming(tuple(skipped), event, None, None)
        rest = None
        if not skipped:
            before = self.safety_event()
            rest = before if before is not None and before.kind == "rest" else self.planned_rest()
        return Upcoming(tuple(skipped), event, rest, self.instruction)

    # -- playing a set -------------------------------------------------------------------

    def play_model(self) -> SetRecord:
        """Play the next set with the simulated patient (as instructed: the policy's, or
        a person's override)."""
        instruction, agent = self._running()
        outcome = self.core.step(**self._instructed(instruction))
        return self._finish(instruction, agent, outcome, None)

    def play_roleplay(
        self,
        achieved: int,
        answer: str,
        pe: float,
        wizard_reps: int | None = None,
        pain: str = "none",
    ) -> SetRecord:
        """Play the next set with a role-played patient: the reps they did and what they
        said (``pe`` and ``pain`` read from it: the patient model's pain is not drawn);
        ``wizard_reps`` also overrides the instruction."""
        self._running()
        achieved = check_reps(achieved, "achieved reps", high=MAX_INSTRUCTED_REPS)
        check_score(pe)
        if wizard_reps is not None:
            self.override(wizard_reps)
        instruction, agent = self._running()
        outcome = self.core.step(
            **self._instructed(instruction), achieved=achieved, pe=pe, pain=pain
        )
        return self._finish(instruction, agent, outcome, answer.strip())

    def observe(self, observed_reps: int) -> bool:
        """The reps the robot observed in the instructed set (a live session). Returns
        True when the plan asks about exertion now (the set then waits for
        :meth:`answer`); otherwise the set is done with :meth:`answer` of no score.
        """
        self._running()
        if self._observed is not None:
            raise PhysioError(
                f"set {self.set_number} waits for the answer to the question; send an answer"
            )
        self._observed = check_reps(observed_reps, "observed reps")
        return self.asks_pe(self.set_number)

    def answer(
        self,
        reported_pe: float | None,
        answer: str | None = None,
        pain: str | None = None,
        rom: float | None = None,
    ) -> SetRecord:
        """Finish the observed set with the exertion the robot heard (None: not asked),
        what the patient said (None when a score was sent), the pain the words reported
        (``none``, ``mentioned``, ``strong``; None: none read) and the range of motion
        measured (degrees; None: none). No perception error is drawn: the count, the
        score, the pain and the ROM are the robot's own, and the plan's ``stop_if_pain``
        acts on that pain."""
        if self._observed is None:
            raise PhysioError(
                f"no question is waiting: send the observation of set {self.set_number}"
            )
        if reported_pe is not None:
            check_score(reported_pe)
        instruction, agent = self._running()
        outcome = self.core.step(
            **self._instructed(instruction),
            achieved=self._observed,
            pe=reported_pe,
            perceived=True,
            pain=pain,
            rom=rom,
        )
        return self._finish(instruction, agent, outcome, answer, source="live")

    def _instructed(self, instruction: Instruction) -> dict[str, Any]:
        """How ``SessionCore.step`` takes an instruction: a person's reps, or the action."""
        if instruction.source == "wizard":
            return {"instructed": instruction.requested_reps, "confirmed": self._confirmed}
        return {"action_index": instruction.action_index}

    def _running(self) -> tuple[Instruction, AgentView]:
        if self.done:
            raise PhysioError("the session is over: restart it to play again")
        decided, agent = self._decision()
        return self._override or decided, agent

    def _finish(
        self,
        instruction: Instruction,
        agent: AgentView,
        outcome: SetOutcome,
        typed: str | None,
        source: str | None = None,
    ) -> SetRecord:
        pe = outcome.pe_score
        question = answer = None
        if outcome.pe_asked:
            question = self.question(outcome.set_number)
            if source == "live":  # what the patient said, or None when a score was sent
                answer = typed
            else:
                answer = typed if typed is not None else self._model_answer(pe, outcome)
        reply = PatientReply(
            achieved_reps=outcome.achieved_reps,
            pe_score=pe,
            pe_label=wording.borg_label(pe),
            asked=outcome.pe_asked,
            question=question,
            answer=answer,
            source=source or ("simulated" if typed is None else "role-play"),
        )
        perceived = None
        if self.perception_declared:
            perceived = Perceived(
                observed_reps=outcome.observed_reps,
                achieved_reps=outcome.achieved_reps,
                asked=outcome.pe_asked,
                reported_pe=outcome.reported_pe,
                true_pe=pe,
            )
        record = SetRecord(instruction, agent, outcome, reply, self.total_reward, perceived)
        self.sets.append(record)
        self._decided = self._override = None
        self._confirmed = False
        self._observed = None
        return record

    def _model_answer(self, pe: float, outcome: SetOutcome) -> str:
        """What the simulated patient says about a set that felt ``pe``, with the pain
        the patient model reported in it."""
        answers = self.patient.answers_for(pe)
        band = wording.borg_label(pe)
        if answers:
            text = answers[wording.stable_pick(len(answers), self.seed, outcome.set_number, band)]
        else:
            text = f"It felt {band}."
        if outcome.pain in ("mentioned", "strong"):
            part = self.patient.pain.body_part if self.patient.pain else "shoulder"
            text = wording.pain_answer(text, outcome.pain, part, self.seed, outcome.set_number)
        return text

    # -- what the robot says -------------------------------------------------------------

    def question(self, set_number: int | None = None, attempt: int = 1) -> str:
        """The exertion question after set ``set_number`` (default: the next set)."""
        number = self.set_number if set_number is None else set_number
        return wording.question_text(self.seed, self._slots[number - 1].block, attempt)

    @staticmethod
    def feedback(record: SetRecord) -> str:
        """What the robot says after a finished set."""
        o = record.outcome
        return wording.feedback_words(
            o.instructed_reps, o.achieved_reps, o.pe_score if o.pe_asked else None
        )

    # -- history and the log -------------------------------------------------------------

    def history(self) -> History:
        """Per-set series of the sets done so far."""
        outs = self.core.outcomes
        total = 0.0
        cumulative = []
        for o in outs:
            total += o.reward
            cumulative.append(total)
        return History(
            goal=tuple(slot.goal_reps for slot in self._slots),
            instructed=tuple(o.instructed_reps for o in outs),
            baseline=tuple(o.baseline_reps for o in outs),
            achieved=tuple(o.achieved_reps for o in outs),
            pe=tuple(o.pe_score for o in outs),
            cumulative_reward=tuple(cumulative),
        )

    def records(self, sets: Sequence[SetRecord] | None = None) -> Iterator[dict[str, Any]]:
        """One dict per finished set (or per set of ``sets``), in the ``physio sim`` record
        format plus the columns of :data:`~physio_dsl.sim.records.WALKTHROUGH_COLUMNS`
        (seed, source, answers)."""
        return session_records(
            self.sets if sets is None else sets,
            self._slots,
            self.patient,
            self.pattern,
            self.policy.name,
            self.seed,
            self.model.term_names,
            self.model.hears_pain,
            self.model.measures_rom,
            self.model.explore > 0.0,
        )

    def export_jsonl(self, path: str | Path) -> Path:
        """Write the session log as JSON Lines, atomically (a reader never sees half a file)."""
        return write_session_log(self.records(), path)


def check_reps(value: int, what: str, low: int = 0, high: int = MAX_OBSERVED_REPS) -> int:
    """``value`` as reps of ``what`` in ``low..high``, or a PhysioError naming it."""
    if not isinstance(value, int | np.integer) or isinstance(value, bool):
        raise PhysioError(f"{what} must be a whole number")
    if not low <= int(value) <= high:
        raise PhysioError(f"{what} must be between {low} and {high}, got {value}")
    return int(value)


def check_score(pe: float) -> float:
    """``pe`` as a Borg CR10 score (0-10), or a PhysioError."""
    if not on_borg_scale(pe):
        raise PhysioError(f"a PE score must be between 0 and 10, got {pe}")
    return pe

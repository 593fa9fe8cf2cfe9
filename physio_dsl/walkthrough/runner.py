"""A session walkthrough driven one set at a time: everything the robot says, shows and hears.

:class:`SessionRunner` wraps a :class:`~physio_dsl.sim.session.SessionCore`, a
:class:`~physio_dsl.agents.policies.Policy` and the patient's answer bank. It produces what a
walkthrough shows (instruction, caption, animation frames, arm demonstration, exertion
question, the patient's answer, the agent's state and action values, reward terms and
history, and what the robot perceived when the plan declares a perception error) and
writes the session log in the ``physio sim`` JSONL record format. It has no user-interface
code: the Textual app in ``tui/`` only renders it and binds keys to it.

The pieces it calls live by concept: :mod:`.presentation` (each set's slot, how a set is
instructed, the agent's features in words), :mod:`.log` (the session log), :mod:`.cohort`
(the patient and pattern: :func:`find_patient`, :func:`find_pattern`), :mod:`.media` and
:mod:`.roleplay`; :func:`trained_policies` lists the trained policy folders a session of a
plan can use. Their public names are importable from here, as the app does.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from ..agents.policies import Policy, policy_specs, resolve_policy
from ..agents.trained_catalog import TrainedPolicy, session_model, trained_policies
from ..compile import CompiledModel
from ..errors import PhysioError
from ..loader import PlanBundle, load_plan
from ..schema import PatientProfile, PerformancePattern, StateSpec
from ..sim.session import SessionCore, SetOutcome
from .cohort import find_patient, find_pattern
from .log import session_records, write_session_log
from .media import BORG_CR10, QUESTIONS, animation_frames, borg_label, stable_pick
from .presentation import feature_label, session_slots, set_instruction
from .roleplay import exertion_from_answer, exertion_interpreter_available
from .views import (
    AgentView,
    Feature,
    History,
    Instruction,
    PatientReply,
    Perceived,
    SafetyEvent,
    SetRecord,
    SetSlot,
)

__all__ = [
    "BORG_CR10",
    "AgentView",
    "Feature",
    "History",
    "Instruction",
    "PatientReply",
    "Perceived",
    "SafetyEvent",
    "SetRecord",
    "SetSlot",
    "SessionRunner",
    "TrainedPolicy",
    "animation_frames",
    "borg_label",
    "exertion_from_answer",
    "exertion_interpreter_available",
    "find_pattern",
    "find_patient",
    "trained_policies",
]

# What the agent panel says when a learned table has no values for the state.
UNVISITED_NOTE = "a state its training never visited: it follows the heuristic rule"

# ---------------------------------------------------------------------------------------


class SessionRunner:
    """One walkthrough session: a patient, a pattern and a policy, stepped set by set."""

    def __init__(
        self,
        bundle: PlanBundle,
        patient: PatientProfile,
        pattern: PerformancePattern,
        policy: str | Path = "heuristic",
        seed: int = 0,
        last_pe: float | None = None,
    ) -> None:
        if last_pe is not None and not 0.0 <= last_pe <= 10.0:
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
        self.model: CompiledModel = session_model(
            bundle, patients, patterns, self.state_spec, actions
        )
        self._layout = session_slots(bundle.plan)
        self.policy_spec = policy
        self.baseline_revealed = False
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
    ) -> SessionRunner:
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
        self._pending: tuple[Instruction, AgentView] | None = None

    def restart(self, seed: int | None = None) -> None:
        """Start the session again with ``seed`` (default: the next seed)."""
        self._start(self.seed + 1 if seed is None else seed)

    @property
    def reads_last_pe(self) -> bool:
        """True when the policy's state has a ``last_session_pe`` feature."""
        return any(f.kind == "last_session_pe" for f in self.state_spec.features)

    # -- where the session is --------------------------------------------------------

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

    def layout(self) -> tuple[SetSlot, ...]:
        """Every set's place in the session, in order."""
        return self._layout

    @property
    def term_weights(self) -> dict[str, float]:
        """Each reward term's weight, by name."""
        return {t.name: float(t.weight) for t in self.bundle.reward.terms}

    @property
    def tolerance(self) -> str:
        """The patient's exertion tolerance group."""
        return self.patient.tolerance

    def toggle_baseline(self) -> bool:
        """Show or hide the hidden baseline reps; returns whether they are now shown."""
        self.baseline_revealed = not self.baseline_revealed
        return self.baseline_revealed

    def current_baseline(self) -> int | None:
        """The baseline reps of the next set, or None when hidden or done."""
        if not self.baseline_revealed or self.done:
            return None
        return int(self.core.baseline[self.core.t])

    # -- the next set ------------------------------------------------------------------

    @property
    def instruction(self) -> Instruction | None:
        """What the robot (the policy) will instruct for the next set; None when done."""
        return None if self.done else self._plan()[0]

    @property
    def agent(self) -> AgentView | None:
        """The agent's state and action values for the next set; None when done."""
        return None if self.done else self._plan()[1]

    def _plan(self) -> tuple[Instruction, AgentView]:
        # The policy acts once per set: random and learned policies consume their RNG or
        # update beliefs in act(), so asking twice would change the session.
        if self._pending is None:
            core = self.core
            chosen = int(self.policy.act(core))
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
            self._pending = (self._instruction(requested, chosen, action, "policy"), agent)
        return self._pending

    def _features(self) -> tuple[Feature, ...]:
        specs: dict[str, object] = {f.kind: f for f in self.state_spec.features}
        out = []
        for name, code in self.core.features().items():
            out.append(Feature(name, int(code), feature_label(specs.get(name), name, code)))
        return tuple(out)

    def _instruction(
        self, requested: int, index: int, action: float, source: str, confirmed: bool = False
    ) -> Instruction:
        """The instruction of the current set for ``requested`` reps, within the limits
        (a confirmed override stands as typed)."""
        reps, rule = self.core.shield(requested)
        if confirmed and reps != requested:
            reps, rule = requested, "confirmed_override"
        return set_instruction(
            self._layout, self.core.t, reps, index, action, source, requested, rule
        )

    # -- the plan's safety limits --------------------------------------------------------

    def override_check(self, reps: int) -> tuple[int, str | None]:
        """(reps the limits allow, the rule) if a person instructed ``reps`` for the next set."""
        if self.done:
            raise PhysioError("the session is over")
        return self.core.shield(_reps(reps, "instructed reps", low=1))

    def safety_event(self) -> SafetyEvent | None:
        """What the limits do before the next set: a rest, the end of the block, a stop."""
        if self.done:
            return None
        instruction = self._plan()[0]
        safety = self.bundle.plan.safety
        if instruction.skipped and instruction.shield is not None:
            if instruction.shield == "max_sets_at_high_pe":
                return SafetyEvent(
                    "stop",
                    instruction.shield,
                    0,
                    "You have worked very hard today, so we will stop the session here.",
                )
            return SafetyEvent(
                "end_block",
                instruction.shield,
                0,
                "That was hard work, so we will finish this exercise here.",
            )
        if safety is not None and self.core.rest_due():
            planned = self.bundle.plan.rest_before(self.core.t)[0]
            seconds = max(safety.rest_seconds, planned)
            return SafetyEvent(
                "rest",
                "stop_if_pe_at_least",
                seconds,
                f"That was hard work. Let's rest for {seconds} seconds before the next set.",
            )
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
        if kind == "between_blocks":
            words = f"Well done. Rest for {seconds} seconds before the next exercise."
        else:
            words = f"Rest for {seconds} seconds before the next set."
        return SafetyEvent("rest", kind, seconds, words)

    def asks_pe(self, set_number: int) -> bool:
        """Whether the robot asks about exertion after 1-based set ``set_number``."""
        return self._layout[set_number - 1].asks_pe

    # -- doing a set -------------------------------------------------------------------

    def step(self) -> SetRecord:
        """Do the next set as the policy instructs, with the simulated patient."""
        instruction, agent = self._plan_running()
        outcome = self.core.step(instruction.action_index)
        return self._finish(instruction, agent, outcome, None)

    def step_wizard(self, reps: int, confirmed: bool = False) -> SetRecord:
        """Do the next set with ``reps`` typed in by a human (Wizard of Oz).

        Reps outside the plan's safety limits need ``confirmed``; the set is then logged
        with the ``confirmed_override`` rule.
        """
        _, agent = self._plan_running()
        instruction = self._wizard_instruction(reps, confirmed)
        outcome = self.core.step(instructed=instruction.requested_reps, confirmed=confirmed)
        return self._finish(instruction, agent, outcome, None)

    def step_live(
        self,
        counted: int,
        pe: float | None,
        answer: str | None,
        override: int | None = None,
        confirmed: bool = False,
    ) -> SetRecord:
        """Do the next set in a live session: the reps the robot counted and, when it
        asked, the exertion score it heard (``answer`` is what the patient said).

        No perception error is drawn: the count and the score are the robot's own. An
        ``override`` (the operator's reps) outside the limits needs ``confirmed``.
        """
        instruction, agent = self._plan_running()
        # A live counter may count past any plan's goal (an over-eager patient): up to 200.
        counted = _reps(counted, "counted reps", low=0, high=200)
        if pe is not None and not 0.0 <= pe <= 10.0:
            raise PhysioError(f"a PE score must be between 0 and 10, got {pe}")
        if override is not None:
            instruction = self._wizard_instruction(override, confirmed)
        outcome = self.core.step(
            instructed=instruction.requested_reps if instruction.source == "wizard" else None,
            action_index=instruction.action_index if instruction.source == "policy" else None,
            achieved=counted,
            pe=pe,
            confirmed=confirmed and instruction.source == "wizard",
            perceived=True,
        )
        return self._finish(instruction, agent, outcome, answer, source="live")

    def step_roleplay(
        self, achieved: int, answer: str, pe: float | None = None, wizard_reps: int | None = None
    ) -> SetRecord:
        """Do the next set with a role-played patient: achieved reps and a typed answer.

        The PE is ``pe`` if given, else the answer read as a number or by the perception
        interpreter; ``wizard_reps`` also overrides the robot's instruction.
        """
        instruction, agent = self._plan_running()
        achieved = _reps(achieved, "achieved reps", low=0)
        if pe is None:
            pe = exertion_from_answer(answer)
        elif not 0.0 <= pe <= 10.0:
            raise PhysioError(f"a PE score must be between 0 and 10, got {pe}")
        if wizard_reps is not None:
            instruction = self._wizard_instruction(wizard_reps)
        outcome = self.core.step(
            instructed=instruction.requested_reps if instruction.source == "wizard" else None,
            action_index=instruction.action_index if instruction.source == "policy" else None,
            achieved=achieved,
            pe=pe,
        )
        return self._finish(instruction, agent, outcome, answer.strip())

    def _plan_running(self) -> tuple[Instruction, AgentView]:
        if self.done:
            raise PhysioError("the session is over: restart it to play again")
        return self._plan()

    def _wizard_instruction(self, reps: int, confirmed: bool = False) -> Instruction:
        """A person's instruction of ``reps``; outside the limits it needs ``confirmed``."""
        reps = _reps(reps, "instructed reps", low=1)
        goal = self._layout[self.core.t].goal_reps
        instruction = self._instruction(reps, -1, reps / goal - 1.0, "wizard", confirmed)
        if instruction.instructed_reps != reps:
            raise PhysioError(_outside_limits(reps, instruction))
        return instruction

    def _finish(
        self,
        instruction: Instruction,
        agent: AgentView,
        outcome: SetOutcome,
        typed: str | None,
        source: str | None = None,
    ) -> SetRecord:
        pe = outcome.pe_score
        label = borg_label(pe)
        question = answer = None
        if outcome.pe_asked:
            block = instruction.block
            question = QUESTIONS[stable_pick(len(QUESTIONS), self.seed, block, "question")]
            if source == "live":  # what the patient said, or None when a score was typed
                answer = typed
            else:
                answer = typed if typed is not None else self._answer(pe, outcome.set_number)
        reply = PatientReply(
            achieved_reps=outcome.achieved_reps,
            pe_score=pe,
            pe_label=label,
            asked=outcome.pe_asked,
            question=question,
            answer=answer,
            source=source or ("simulated" if typed is None else "role-play"),
        )
        perceived = None
        if self.perception_declared:
            perceived = Perceived(
                counted_reps=outcome.observed_reps,
                achieved_reps=outcome.achieved_reps,
                asked=outcome.pe_asked,
                heard_pe=outcome.reported_pe,
                true_pe=pe,
            )
        record = SetRecord(instruction, agent, outcome, reply, self.total_reward, perceived)
        self.sets.append(record)
        self._pending = None
        return record

    def _answer(self, pe: float, set_number: int) -> str:
        for band in self.patient.answers:
            if pe <= band.up_to + 1e-9:
                return band.answers[
                    stable_pick(len(band.answers), self.seed, set_number, band.up_to)
                ]
        return f"It felt {borg_label(pe)}."

    # -- history and the log -----------------------------------------------------------

    def history(self) -> History:
        """Per-set series of the sets done so far."""
        outs = self.core.outcomes
        total = 0.0
        cumulative = []
        for o in outs:
            total += o.reward
            cumulative.append(total)
        return History(
            goal=tuple(slot.goal_reps for slot in self._layout),
            instructed=tuple(o.instructed_reps for o in outs),
            baseline=tuple(o.baseline_reps for o in outs),
            achieved=tuple(o.achieved_reps for o in outs),
            pe=tuple(o.pe_score for o in outs),
            cumulative_reward=tuple(cumulative),
        )

    def records(self) -> Iterator[dict[str, Any]]:
        """One dict per finished set, in the ``physio sim`` record format plus the columns
        of :data:`~physio_dsl.sim.records.WALKTHROUGH_COLUMNS` (seed, source, answers)."""
        return session_records(
            self.sets,
            self._layout,
            self.patient,
            self.pattern,
            self.policy.name,
            self.seed,
            self.model.term_names,
        )

    def export_jsonl(self, path: str | Path) -> Path:
        """Write the session log as JSON Lines, atomically (a reader never sees half a file)."""
        return write_session_log(self.records(), path)


def _outside_limits(reps: int, instruction: Instruction) -> str:
    """Why ``reps`` cannot be instructed as typed, and how to insist."""
    allowed = instruction.instructed_reps
    what = "skips this set" if allowed == 0 else f"allows {allowed}"
    return (
        f"{reps} reps is outside the plan's safety limits (rule {instruction.shield} "
        f"{what}); confirm to instruct {reps} anyway"
    )


def _reps(value: int, what: str, low: int, high: int = 100) -> int:
    if not isinstance(value, int | np.integer) or isinstance(value, bool):
        raise PhysioError(f"{what} must be a whole number")
    if not low <= int(value) <= high:
        raise PhysioError(f"{what} must be between {low} and {high}, got {value}")
    return int(value)

"""A session walkthrough driven one set at a time: everything the robot says, shows and hears.

:class:`SessionRunner` wraps a :class:`~physio_dsl.session.SessionCore`, a
:class:`~physio_dsl.policies.Policy` and the patient's answer bank. It produces what a
walkthrough shows (instruction, caption, animation frames, arm demonstration, exertion
question, the patient's answer, the agent's state and action values, reward terms and
history, and what the robot perceived when the plan declares a perception error) and
writes the session log in the ``physio sim`` JSONL record format. It has no user-interface
code: the Textual app in ``tui/`` only renders it and binds keys to it.
:func:`trained_policies` lists the trained policy folders a session of a plan can use.
"""

from __future__ import annotations

import importlib.util
import math
import os
import tempfile
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .compile import CompiledModel, compile_model
from .errors import PhysioError
from .loader import PlanBundle, load_document, load_plan
from .policies import BUILTIN_DESCRIPTIONS, Policy, resolve_policy
from .robot_media import (
    BORG_CR10,
    DEMO_MODE,
    DEMONSTRATION,
    EXERCISE_NAME,
    MODE_HINT,
    PROP_NAME,
    QUESTIONS,
    VIEWS,
    animation_frames,
    borg_label,
    stable_pick,
)
from .schema import (
    EXERCISES,
    TOLERANCES,
    PatientProfile,
    PerformancePattern,
    StateSpec,
)
from .schema.policy import ActionSpec, AvgRepsFeature, LastPEBandFeature
from .session import SessionCore, SetOutcome
from .simulate import action_string, records_to_jsonl

__all__ = [
    "BORG_CR10",
    "AgentView",
    "Feature",
    "History",
    "Instruction",
    "PatientReply",
    "Perceived",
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

# ---------------------------------------------------------------------------------------
# What the walkthrough shows.


@dataclass(frozen=True)
class SetSlot:
    """One set's place in the session structure (phase → block → set)."""

    set_number: int  # 1-based
    phase: int  # 1-based
    mode: str
    block: int  # 1-based over the session
    exercise: str
    set_in_block: int  # 1-based
    goal_reps: int
    asks_pe: bool


@dataclass(frozen=True)
class Instruction:
    """What the robot does to instruct one set: voice, caption, animation and demonstration."""

    set_number: int  # 1-based
    n_sets: int
    phase: int  # 1-based
    block: int  # 1-based, counted over the whole session
    n_blocks: int
    set_in_block: int  # 1-based
    sets_per_block: int
    mode: str
    exercise: str
    goal_reps: int
    action_index: int  # -1 when a wizard typed the reps
    action: float
    instructed_reps: int
    source: str  # "policy" or "wizard"
    spoken: str
    caption: str
    view: str
    prop: str
    frames: tuple[tuple[str, ...], ...]
    demonstration: str
    action_string: str


@dataclass(frozen=True)
class Feature:
    """One state feature as the agent sees it: its code and what the code means."""

    name: str
    code: int
    label: str


@dataclass(frozen=True)
class AgentView:
    """The agent's view of one set: state, chosen action and every action's value."""

    state: int
    features: tuple[Feature, ...]
    actions: tuple[float, ...]
    chosen: int
    values: tuple[float, ...] | None
    values_kind: str | None  # "probability", "value" or None


@dataclass(frozen=True)
class PatientReply:
    """What the patient did and said in one set."""

    achieved_reps: int
    pe_score: float
    pe_label: str
    asked: bool
    question: str | None
    answer: str | None
    source: str  # "simulated" or "role-play"


@dataclass(frozen=True)
class Perceived:
    """What the robot perceived in one set, beside what really happened.

    Only made when the plan declares a perception error (``evaluate.perception``): the
    reps its counter reported and, after the sets it asks about, the score it heard.
    """

    counted_reps: int  # what the rep counter reported
    achieved_reps: int  # what the patient really did
    asked: bool  # the robot asked for the exertion score after this set
    heard_pe: float | None  # the score the robot heard; None: not asked or not understood
    true_pe: float

    @property
    def understood(self) -> bool:
        """True when the robot asked and heard a score."""
        return self.asked and self.heard_pe is not None

    @property
    def reps_text(self) -> str:
        """What the counter reported against the truth: ``robot counted 6 of 7``."""
        return f"robot counted {self.counted_reps} of {self.achieved_reps}"

    @property
    def pe_text(self) -> str | None:
        """``heard 6 · true 5.5``, ``not understood — will ask again``, or None if not asked."""
        if not self.asked:
            return None
        if self.heard_pe is None:
            return "not understood — will ask again"
        return f"heard {_score(self.heard_pe)} · true {_score(self.true_pe)}"


def _score(value: float) -> str:
    """A PE score with one decimal, whole scores without: 6, 5.5."""
    text = f"{value:.1f}"
    return text[:-2] if text.endswith(".0") else text


@dataclass(frozen=True)
class SetRecord:
    """One finished set: the instruction, the agent's view, the outcome and the reply."""

    instruction: Instruction
    agent: AgentView
    outcome: SetOutcome
    reply: PatientReply
    total_reward: float
    perceived: Perceived | None = None  # None when the plan declares no perception error


@dataclass(frozen=True)
class TrainedPolicy:
    """A trained policy folder that fits a plan (see :func:`trained_policies`)."""

    path: Path  # as found: relative to the working folder when inside it
    name: str
    algorithm: str  # "q_learning" or "ppo"

    @property
    def algorithm_label(self) -> str:
        """The learner in words."""
        return {"q_learning": "Q-learning", "ppo": "PPO"}.get(self.algorithm, self.algorithm)


@dataclass(frozen=True)
class History:
    """Per-set series of the sets done so far, for charts."""

    goal: tuple[int, ...]
    instructed: tuple[int, ...]
    baseline: tuple[int, ...]
    achieved: tuple[int, ...]
    pe: tuple[float, ...]
    cumulative_reward: tuple[float, ...]


def exertion_from_answer(text: str) -> float:
    """A PE score (0-10) from a typed answer: a number, or words read by the perception code."""
    stripped = text.strip()
    try:
        value = float(stripped)
    except ValueError:
        value = math.nan
    if not math.isnan(value):
        if not 0.0 <= value <= 10.0:
            raise PhysioError(f"a PE score must be between 0 and 10, got {stripped}")
        return value
    if not stripped:
        raise PhysioError("type an answer, or a PE score between 0 and 10")
    try:
        from .perception import interpret_exertion  # type: ignore[attr-defined]
    except ImportError:
        raise PhysioError(
            "no exertion interpreter is installed (physio_dsl.perception.interpret_exertion): "
            "type a PE score between 0 and 10 instead"
        ) from None
    result: Any = interpret_exertion(stripped)
    score = _score_of(result)
    if score is None or not 0.0 <= score <= 10.0:
        raise PhysioError(f"could not read an exertion score from {stripped!r}: type 0-10")
    return score


def exertion_interpreter_available() -> bool:
    """True when ``physio_dsl.perception.interpret_exertion`` can be imported."""
    try:
        from .perception import interpret_exertion  # type: ignore[attr-defined]  # noqa: F401
    except ImportError:
        return False
    return True


def _score_of(result: Any) -> float | None:
    """The number in whatever the interpreter returns: a float, or an object with a score."""
    if result is None:
        return None
    if isinstance(result, int | float):
        return float(result)
    for name in ("score", "pe", "pe_score", "value"):
        value = getattr(result, name, None)
        if isinstance(value, int | float):
            return float(value)
    return None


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
    ) -> None:
        self.bundle = bundle
        self.patient = patient
        self.pattern = pattern
        patients = [p for p in bundle.patients if p.id != patient.id] + [patient]
        patterns = [p for p in bundle.patterns if p.id != pattern.id] + [pattern]
        # A trained policy runs with the state and actions it was trained on (as physio
        # eval does), and every policy sees what the plan declares the robot perceives.
        state, actions = _policy_specs(policy)
        self.state_spec = state or StateSpec()
        self.model: CompiledModel = _compile(bundle, patients, patterns, self.state_spec, actions)
        self._layout = _layout(bundle)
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
    ) -> SessionRunner:
        """Load a plan; ``patient`` and ``pattern`` are cohort ids or YAML files."""
        bundle = load_plan(plan)
        return cls(
            bundle,
            find_patient(bundle, patient),
            find_pattern(bundle, pattern),
            policy=policy,
            seed=seed,
        )

    def _start(self, seed: int) -> None:
        self.seed = seed
        # A fresh policy per session: learned or belief policies may keep per-session state.
        self.policy: Policy = resolve_policy(self.policy_spec, self.model)
        self.core = SessionCore(self.model, self._patient_index, self._pattern_index, seed=seed)
        self.sets: list[SetRecord] = []
        self._pending: tuple[Instruction, AgentView] | None = None

    def restart(self, seed: int | None = None) -> None:
        """Start the session again with ``seed`` (default: the next seed)."""
        self._start(self.seed + 1 if seed is None else seed)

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
            agent = AgentView(
                state=core.state(),
                features=self._features(),
                actions=tuple(float(a) for a in self.model.actions),
                chosen=chosen,
                values=values,
                values_kind=kind,
            )
            action = float(self.model.actions[chosen])
            reps = core.preview(action)[0]
            self._pending = (self._instruction(reps, chosen, action, "policy"), agent)
        return self._pending

    def _features(self) -> tuple[Feature, ...]:
        specs: dict[str, object] = {f.kind: f for f in self.state_spec.features}
        out = []
        for name, code in self.core.features().items():
            out.append(Feature(name, int(code), _feature_label(specs.get(name), name, code)))
        return tuple(out)

    def _instruction(self, reps: int, index: int, action: float, source: str) -> Instruction:
        slot = self._layout[self.core.t]
        mode, exercise, set_in_block = slot.mode, slot.exercise, slot.set_in_block
        name = EXERCISE_NAME[exercise]
        plural = "rep" if reps == 1 else "reps"
        return Instruction(
            set_number=slot.set_number,
            n_sets=self.n_sets,
            phase=slot.phase,
            block=slot.block,
            n_blocks=self._layout[-1].block,
            set_in_block=set_in_block,
            sets_per_block=self.sets_per_block,
            mode=mode,
            exercise=exercise,
            goal_reps=slot.goal_reps,
            action_index=index,
            action=action,
            instructed_reps=reps,
            source=source,
            spoken=f"Do {reps} {plural} of {mode} {name}.",
            caption=f"{reps} × {mode.capitalize()} {name} — {MODE_HINT[mode]}",
            view=VIEWS[exercise][0],
            prop=PROP_NAME[mode],
            frames=animation_frames(exercise, mode),
            demonstration=f"{DEMONSTRATION[exercise]}; {DEMO_MODE[mode]} ({reps}×).",
            action_string=action_string(mode, exercise, set_in_block, reps),
        )

    # -- doing a set -------------------------------------------------------------------

    def step(self) -> SetRecord:
        """Do the next set as the policy instructs, with the simulated patient."""
        instruction, agent = self._plan_running()
        outcome = self.core.step(instruction.action_index)
        return self._finish(instruction, agent, outcome, None)

    def step_wizard(self, reps: int) -> SetRecord:
        """Do the next set with ``reps`` typed in by a human (Wizard of Oz)."""
        _, agent = self._plan_running()
        reps = _reps(reps, "instructed reps", low=1)
        instruction = self._wizard_instruction(reps)
        outcome = self.core.step(instructed=reps)
        return self._finish(instruction, agent, outcome, None)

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
            instruction = self._wizard_instruction(_reps(wizard_reps, "instructed reps", low=1))
        outcome = self.core.step(
            instructed=instruction.instructed_reps if instruction.source == "wizard" else None,
            action_index=instruction.action_index if instruction.source == "policy" else None,
            achieved=achieved,
            pe=pe,
        )
        return self._finish(instruction, agent, outcome, answer.strip())

    def _plan_running(self) -> tuple[Instruction, AgentView]:
        if self.done:
            raise PhysioError("the session is over: restart it to play again")
        return self._plan()

    def _wizard_instruction(self, reps: int) -> Instruction:
        goal = self._layout[self.core.t].goal_reps
        return self._instruction(reps, -1, reps / goal - 1.0, "wizard")

    def _finish(
        self, instruction: Instruction, agent: AgentView, outcome: SetOutcome, typed: str | None
    ) -> SetRecord:
        pe = outcome.pe_score
        label = borg_label(pe)
        question = answer = None
        if outcome.pe_asked:
            block = instruction.block
            question = QUESTIONS[stable_pick(len(QUESTIONS), self.seed, block, "question")]
            answer = typed if typed is not None else self._answer(pe, outcome.set_number)
        reply = PatientReply(
            achieved_reps=outcome.achieved_reps,
            pe_score=pe,
            pe_label=label,
            asked=outcome.pe_asked,
            question=question,
            answer=answer,
            source="simulated" if typed is None else "role-play",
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
        """One dict per finished set, in the ``physio sim`` record format (plus answers)."""
        for rec in self.sets:
            o = rec.outcome
            s = o.set_number - 1
            row: dict[str, Any] = {
                "episode": 0,
                "set": o.set_number,
                "phase": o.phase,
                "block": self._layout[s].block,
                "set_in_block": o.set_in_block,
                "exercise": o.exercise,
                "mode": o.mode,
                "patient": self.patient.id,
                "tolerance": self.patient.tolerance,
                "pattern": self.pattern.id,
                "policy": self.policy.name,
                "goal_reps": o.goal_reps,
                "action": o.action,
                "action_index": o.action_index,
                "instructed_reps": o.instructed_reps,
                "baseline_reps": o.baseline_reps,
                "achieved_reps": o.achieved_reps,
                "pe_score": o.pe_score,
                "pe_asked": o.pe_asked,
                "observed_reps": o.observed_reps,
                "reported_pe": o.reported_pe,
                "reward": o.reward,
            }
            for name, value in o.terms.items():
                row[f"reward_{name}"] = value
            row["state"] = o.state
            row["robot_action"] = rec.instruction.action_string
            row["seed"] = self.seed
            row["source"] = (
                "role-play" if rec.reply.source == "role-play" else rec.instruction.source
            )
            row["question"] = rec.reply.question
            row["answer"] = rec.reply.answer
            yield row

    def export_jsonl(self, path: str | Path) -> Path:
        """Write the session log as JSON Lines, atomically (a reader never sees half a file)."""
        target = Path(path)
        folder = target.parent if str(target.parent) else Path(".")
        if not folder.is_dir():
            raise PhysioError(f"cannot write {target}: folder {folder} does not exist")
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", dir=folder)
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                fh.writelines(records_to_jsonl(self.records()))
            os.replace(tmp, target)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        return target


def _compile(
    bundle: PlanBundle,
    patients: list[PatientProfile] | tuple[PatientProfile, ...],
    patterns: list[PerformancePattern] | tuple[PerformancePattern, ...],
    state: StateSpec | None,
    actions: ActionSpec | None,
) -> CompiledModel:
    """The session model: the plan's reward, noise and declared perception error."""
    ev = bundle.plan.evaluate
    return compile_model(
        bundle.plan,
        patients,
        patterns,
        bundle.reward,
        state=state,
        actions=actions,
        noise_sd=ev.noise_sd,
        perception=ev.perception,
    )


def _policy_specs(policy: str | Path) -> tuple[StateSpec | None, ActionSpec | None]:
    """The state and actions a trained policy folder was trained with; None for built-ins."""
    text = str(policy)
    if text in BUILTIN_DESCRIPTIONS or not Path(text).is_dir():
        return None, None
    from .agents.artifacts import artifact_specs

    return artifact_specs(text)


# Where trained policy folders live, under the working folder (and the plan's folder's parent).
POLICY_FOLDERS: tuple[str, ...] = ("policies/trained", "reports/policies")


def trained_policies(
    bundle: PlanBundle, roots: Sequence[str | Path] | None = None
) -> tuple[TrainedPolicy, ...]:
    """Trained policy folders under ``ROOT/policies/trained/*/`` and ``ROOT/reports/policies/*/``
    whose ``meta.json`` reads cleanly and whose state/action spec fits ``bundle``'s plan.

    ``roots`` defaults to the working folder and the plan's folder's parent. Folders that
    are corrupt, were trained for another session shape, or need a learner that is not
    installed are skipped, never raised.
    """
    if roots is None:
        roots = [Path.cwd(), bundle.path.resolve().parent.parent]
    cwd = Path.cwd().resolve()
    seen: set[Path] = set()
    found = []
    for root in roots:
        for sub in POLICY_FOLDERS:
            try:
                folders = sorted((Path(root) / sub).iterdir())
            except OSError:  # no such folder, or not readable
                continue
            for folder in folders:
                real = folder.resolve()
                if folder.name.startswith(".") or real in seen or not folder.is_dir():
                    continue
                seen.add(real)
                info = _fitting_policy(bundle, folder)
                if info is not None:
                    shown = real.relative_to(cwd) if real.is_relative_to(cwd) else real
                    found.append(TrainedPolicy(shown, info[0], info[1]))
    return tuple(found)


def _fitting_policy(bundle: PlanBundle, folder: Path) -> tuple[str, str] | None:
    """(name, algorithm) when ``folder`` is a readable policy that fits the plan, else None."""
    from .agents.artifacts import artifact_specs, read_meta
    from .agents.fingerprint import spec_differences, spec_fingerprint

    try:
        meta = read_meta(folder)
        state, actions = artifact_specs(folder)
        model = _compile(bundle, bundle.patients, bundle.patterns, state, actions)
        fits = not spec_differences(meta["spec"], spec_fingerprint(model))
    except (PhysioError, ValueError, TypeError, KeyError, OSError):
        return None
    if not fits or not (folder / meta["policy_file"]).is_file():
        return None
    if meta["algorithm"] == "ppo" and importlib.util.find_spec("stable_baselines3") is None:
        return None
    return str(meta["name"]), str(meta["algorithm"])


def _feature_label(spec: object, name: str, code: int) -> str:
    """What a state feature's code means, in words."""
    if name == "set":
        return f"set {code + 1}"
    if name == "tolerance":
        return TOLERANCES[code]
    if name == "avg_reps" and isinstance(spec, AvgRepsFeature):
        low = spec.low_pct + code * spec.bin_pct
        return f"avg reps {low:g}-{low + spec.bin_pct - 0.1:g}%"
    if name == "last_pe_band" and isinstance(spec, LastPEBandFeature):
        if code == 0:
            return "no PE answer yet"
        edges = [0.0, *spec.edges, 10.0]
        return f"last PE {edges[code - 1]:g}-{edges[code]:g}"
    if name == "last_capped":
        return "did all reps last set" if code else "fell short last set"
    if name == "exercise":
        return EXERCISES[code]
    return f"{name.replace('_', ' ')} {code + 1}"


def _layout(bundle: PlanBundle) -> tuple[SetSlot, ...]:
    """The session structure from the plan (the same rules the compiler follows)."""
    plan = bundle.plan
    slots = []
    for s, (mode, exercise, block, in_block) in enumerate(plan.session_layout()):
        last = in_block == plan.sets_per_block - 1
        asks = plan.feedback == "after_set" or (plan.feedback == "after_block" and last)
        slots.append(
            SetSlot(
                set_number=s + 1,
                phase=plan.phases.index(mode) + 1,
                mode=mode,
                block=block + 1,
                exercise=exercise,
                set_in_block=in_block + 1,
                goal_reps=plan.goal_per_set()[s],
                asks_pe=asks,
            )
        )
    return tuple(slots)


def _reps(value: int, what: str, low: int) -> int:
    if not isinstance(value, int | np.integer) or isinstance(value, bool):
        raise PhysioError(f"{what} must be a whole number")
    if not low <= int(value) <= 100:
        raise PhysioError(f"{what} must be between {low} and 100, got {value}")
    return int(value)


def _is_file(key: str) -> bool:
    return key.endswith((".yaml", ".yml")) or os.sep in key or Path(key).is_file()


def find_patient(bundle: PlanBundle, key: str | None) -> PatientProfile:
    """A patient by cohort id, tolerance id or YAML file; the plan's first when None."""
    if key is None:
        return bundle.patients[0]
    if _is_file(key):
        return load_document(key, expected="patient").model  # type: ignore[no-any-return]
    return bundle.patient(key)


def find_pattern(bundle: PlanBundle, key: str | None) -> PerformancePattern:
    """A pattern by cohort id or YAML file; the plan's first when None."""
    if key is None:
        return bundle.patterns[0]
    if _is_file(key):
        return load_document(key, expected="pattern").model  # type: ignore[no-any-return]
    return bundle.pattern(key)

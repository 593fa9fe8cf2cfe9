"""A plan as a clinician reads it: every set in order, the limits in words, the cohort.

:func:`preview_plan` loads a plan with everything it references (the same checks and
errors as ``physio validate``) and describes the session it declares: each set's phase,
block, exercise, mode and goal reps and whether the exertion question follows it; each
exercise as its catalogue declares it (the robot's words, the animation, the IMU, the range
of motion); the
safety limits as sentences; the patients, daily patterns, reward and policies it will be
evaluated with, each with the file it came from; episodes and seed. ``physio show``
prints it as text, Markdown or JSON. Nothing here imports a numerical package.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from ..schema import ExercisePlan, PatientProfile, PerformancePattern, PolicyConfig
from ..schema.borg import EXERTION_QUESTIONS, borg_words
from ..schema.safety import SafetySpec, change_of
from .bundle import PlanBundle, load_plan
from .documents import display_path, load_document
from .lints import safety_findings
from .references import Resolver

__all__ = [
    "BUILTIN_POLICY_WORDS",
    "FEEDBACK_WORDS",
    "CohortEntry",
    "ExerciseEntry",
    "PlanPreview",
    "PolicyEntry",
    "SetRow",
    "plural",
    "preview_plan",
    "safety_in_words",
]

FEEDBACK_WORDS: dict[str, str] = {
    "after_set": "after every set",
    "after_block": "after the last set of each block",
    "never": "never",
}

BUILTIN_POLICY_WORDS: dict[str, str] = {
    "fixed": "always instructs the goal reps",
    "random": "a random adjustment of the goal each set (a floor to compare against)",
    "heuristic": (
        "a clinician-like rule: after a short set it asks for about what was managed; after "
        "a reported exertion of 6 or more it eases off 10%, after 2 or less it pushes 10%"
    ),
    "oracle": ("knows what the patient can do each set, which no robot can (it marks the ceiling)"),
    "belief": (
        "model-based: weighs the daily patterns against the reps and exertion it has seen "
        "and asks for the number with the best expected outcome"
    ),
}


@dataclass(frozen=True)
class SetRow:
    """One set of the session, 1-based numbers."""

    set: int
    phase: int
    mode: str
    block: int
    exercise: str
    set_in_block: int
    sets_in_block: int
    goal_reps: int
    asks_exertion: bool
    rest_before: int


@dataclass(frozen=True)
class ExerciseEntry:
    """An exercise of the plan as its catalogue declares it."""

    id: str
    title: str
    name: str  # what the robot calls it
    demonstration: str  # for the plan's side
    animation: str
    sensor: str  # the IMU its repetitions are counted from
    counting: str
    rom: tuple[float, float] | None  # degrees a full repetition covers
    catalogue: str
    file: str


@dataclass(frozen=True)
class CohortEntry:
    """A patient profile or a daily pattern the plan is evaluated with."""

    id: str
    title: str
    description: str
    file: str
    tolerance: str | None = None
    noise_sd: float | None = None


@dataclass(frozen=True)
class PolicyEntry:
    """A policy the plan is evaluated with: built in, or learned from a config file."""

    name: str
    kind: str  # "built-in" or "learned"
    description: str
    file: str | None = None
    algorithm: str | None = None


@dataclass(frozen=True)
class PlanPreview:
    """Everything ``physio show`` says about a plan."""

    name: str
    title: str
    description: str
    file: str
    ability: int
    side: str
    phases: tuple[str, str]
    blocks: tuple[str, ...]
    sets_per_block: int
    n_sets: int
    feedback: str
    questions: tuple[str, ...]
    """How the robot asks about exertion (one per block, picked per session; the session
    engine's own words, :data:`physio_dsl.schema.borg.EXERTION_QUESTIONS`)."""
    sets: tuple[SetRow, ...]
    exercises: tuple[ExerciseEntry, ...]
    """The plan's exercises, in block order, from the exercise catalogues it sees."""
    rest: dict[str, int] | None
    rep_seconds: float
    expected_minutes: float
    safety: dict[str, Any] | None
    safety_words: tuple[str, ...]
    notes: tuple[str, ...]
    patients: tuple[CohortEntry, ...]
    patterns: tuple[CohortEntry, ...]
    libraries: tuple[str, ...]
    """The folders patient and pattern ids were looked up in, in order (the plan's
    ``evaluate.library``, else the ``patients/`` folder nearest the plan, then physio's)."""
    policies: tuple[PolicyEntry, ...]
    reward: str
    reward_file: str | None
    episodes: int
    seed: int
    noise_sd: float | None
    perception: str

    @property
    def feedback_words(self) -> str:
        """When the exertion question is asked, in words."""
        return FEEDBACK_WORDS[self.feedback]

    @property
    def side_words(self) -> str:
        """The arm exercised, in words."""
        return "both arms" if self.side == "both" else f"{self.side} arm"

    @property
    def rest_words(self) -> str:
        """The rests and the session's expected length, in words."""
        if self.rest is None:
            rests = "no rests scheduled"
        else:
            rests = (
                f"rests of {self.rest['between_sets']} s between sets and "
                f"{self.rest['between_blocks']} s between blocks"
            )
        return (
            f"{rests.capitalize()}; about {self.expected_minutes:g} minutes in all "
            f"(every goal rep at {self.rep_seconds:g} s, plus the rests)."
        )

    @property
    def exertion_sets(self) -> list[int]:
        """The sets after which the exertion question is asked."""
        return [row.set for row in self.sets if row.asks_exertion]

    @property
    def cells(self) -> int:
        """Patient x pattern combinations simulated."""
        return len(self.patients) * len(self.patterns)

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict (the ``physio show --json`` document)."""
        data = asdict(self)
        data["phases"] = list(self.phases)
        data["blocks"] = list(self.blocks)
        data["safety_words"] = list(self.safety_words)
        data["notes"] = list(self.notes)
        data["questions"] = list(self.questions)
        data["libraries"] = list(self.libraries)
        data["feedback_words"] = self.feedback_words
        data["side_words"] = self.side_words
        data["rest_words"] = self.rest_words
        data["exertion_sets"] = self.exertion_sets
        data["cells"] = self.cells
        data["sessions_per_policy"] = self.cells * self.episodes
        return data


def _num(value: float) -> str:
    return f"{value:g}"


def plural(n: int, word: str) -> str:
    """``n word`` or ``n words``: ``plural(1, "set")`` is ``1 set``."""
    return f"{n:,} {word}" if n == 1 else f"{n:,} {word}s"


def _reps(n: int) -> str:
    return plural(n, "rep")


def _pe(value: float) -> str:
    return f"{_num(value)} ({borg_words(value)})"


def _change(value: int | str, direction: str) -> str:
    reps, fraction = change_of(value)
    if reps >= 0:
        return f"{_reps(reps)} {direction}"
    return f"{_num(fraction * 100)}% {direction}"


def safety_in_words(safety: SafetySpec | None) -> list[str]:
    """The plan's limits as sentences, in the order they are applied (docs/safety.md)."""
    if safety is None:
        return ["No safety limits: whatever a policy asks for is instructed."]
    words: list[str] = []
    if safety.stop_if_pain is not None:
        when = (
            "When the patient reports any pain in an answer"
            if safety.stop_if_pain == "mentioned"
            else "When the patient reports a strong pain in an answer (sharp, severe)"
        )
        then = {
            "stop": "the session ends: the remaining sets are skipped.",
            "end_block": "the rest of that block is skipped.",
            "rest": (
                f"the robot announces a rest of {safety.rest_seconds} seconds and the next "
                "set asks for no more than the one before."
            ),
        }[safety.pain_action]
        words.append(f"{when}, {then}")
    high = safety.max_sets_at_high_pe
    if high is not None:
        words.append(
            f"After {plural(high.sets, 'answer')} of exertion {_pe(high.pe_at_least)} or more, the "
            "session ends: the remaining sets are skipped."
        )
    stop = safety.stop_if_pe_at_least
    if stop is not None:
        when = f"When the patient answers with an exertion of {_pe(stop)} or more"
        if safety.on_high_pe == "end_block":
            words.append(f"{when}, the rest of that block is skipped.")
        else:
            words.append(
                f"{when}, the robot announces a rest of {safety.rest_seconds} seconds and the "
                "next set asks for no more than the one before."
            )
    if safety.max_increase is not None:
        words.append(
            f"A set asks for at most {_change(safety.max_increase, 'more')} than the set "
            "before (at a change of exercise, the set before is scaled to the new goal)."
        )
    if safety.max_decrease is not None:
        words.append(
            f"A set asks for at most {_change(safety.max_decrease, 'fewer')} than the set "
            "before; easing off after high exertion or short sets may go lower."
        )
    ease = safety.ease_off_after
    if ease is not None:
        words.append(
            f"After {plural(ease.sets, 'set')} in a row in which the patient managed less than "
            f"{_num(ease.below_percent)}% of the reps asked, the next set asks for no more "
            "than the reps they managed."
        )
    low, most = safety.min_reps, safety.max_reps
    if low is not None and most is not None:
        words.append(f"Every set asks for {low} to {most} reps.")
    elif low is not None:
        words.append(f"Every set asks for at least {_reps(low)}.")
    elif most is not None:
        words.append(f"Every set asks for at most {_reps(most)}.")
    if not words:
        words.append("A safety block with no limits in it: whatever a policy asks is instructed.")
    else:
        words.append(
            "These limits hold for every policy, and for anyone overriding the robot, who "
            "must confirm an instruction outside them."
        )
    return words


def _notes(plan: ExercisePlan, patients: list[PatientProfile]) -> list[str]:
    """Things a clinician may not have meant: ``physio validate``'s warnings (limits that
    trap or never act, goals outside the limits), then what the plan's settings imply."""
    notes = [f"{sentence}." for _, sentence in safety_findings(plan)]
    safety = plan.safety
    if safety is not None:
        rules = safety.asks_exertion()
        if rules and plan.feedback == "after_block":
            notes.append(
                f"Exertion is heard only after the last set of each block, so "
                f"{' and '.join(rules)} can act only there."
            )
    for p in patients:
        if p.ability is not None and p.ability != plan.ability:
            notes.append(
                f"Patient '{p.id}' has ability {p.ability}; the plan is for ability {plan.ability}."
            )
    return notes


def _percent(p: float) -> str:
    return f"{p * 100:g}%"


def _perception_words(plan: ExercisePlan) -> str:
    spec = plan.evaluate.perception
    if spec is None:
        return "perfect: the robot counts every rep and hears every exertion score exactly"
    parts: list[str] = []
    if spec.reps.miss_rate:
        parts.append(f"the counter misses {_percent(spec.reps.miss_rate)} of reps")
    if spec.reps.extra_rate:
        parts.append(f"counts one rep too many in {_percent(spec.reps.extra_rate)} of sets")
    pe = spec.pe
    if pe.bias or pe.sd:
        way = "too high" if pe.bias > 0 else "too low"
        heard = f"{_num(abs(pe.bias))} points {way} on average" if pe.bias else "unbiased"
        spread = f", give or take {_num(pe.sd)} (sd)" if pe.sd else ""
        parts.append(f"exertion is heard {heard}{spread}")
    if pe.unrecognised_rate:
        parts.append(f"{_percent(pe.unrecognised_rate)} of answers are not understood")
    if pe.round:
        parts.append("scores are whole numbers")
    return "; ".join(parts) if parts else "perfect"


def _files_by_id(bundle: PlanBundle) -> tuple[dict[str, Path], dict[str, Path], list[Path]]:
    """Where each cohort patient and pattern came from (the same resolution as load_plan),
    and the library folders ids were looked up in."""
    res = Resolver(bundle.source)
    ev = bundle.plan.evaluate
    libraries = res.libraries(("evaluate", "library"), ev.library)
    patients = res.files(("evaluate", "patients"), ev.patients, "patient", libraries)
    patterns = res.files(("evaluate", "patterns"), ev.patterns, "pattern", libraries)
    return (
        {item.model.id: item.path for item in patients},
        {item.model.id: item.path for item in patterns},
        libraries,
    )


def _cohort_entry(
    doc: PatientProfile | PerformancePattern,
    files: dict[str, Path],
    tolerance: str | None = None,
    noise_sd: float | None = None,
) -> CohortEntry:
    """A patient or pattern of the cohort as the preview lists it (its description on one
    line, its file as the user gave it)."""
    return CohortEntry(
        id=doc.id,
        title=doc.title,
        description=" ".join(doc.description.split()),
        file=display_path(files[doc.id]),
        tolerance=tolerance,
        noise_sd=noise_sd,
    )


def _policy_entry(name: str, path: Path | None) -> PolicyEntry:
    if path is None:
        return PolicyEntry(name, "built-in", BUILTIN_POLICY_WORDS.get(name, ""))
    config: PolicyConfig = load_document(path, expected="policy").model
    return PolicyEntry(
        name,
        "learned",
        " ".join(config.description.split())
        or "a learned policy (trained by physio run on first use)",
        display_path(path),
        config.algorithm.kind,
    )


def preview_plan(path: Path | str) -> PlanPreview:
    """Load ``path`` and describe its session; raise :class:`InvalidDocument` as validate."""
    bundle = load_plan(path)
    plan = bundle.plan
    goals = plan.goal_per_set()
    asks = plan.asks_exertion()
    rows = [
        SetRow(
            set=i + 1,
            phase=block // len(plan.blocks) + 1,
            mode=mode,
            block=block + 1,
            exercise=exercise,
            set_in_block=s + 1,
            sets_in_block=plan.sets_per_block,
            goal_reps=goals[i],
            asks_exertion=asks[i],
            rest_before=plan.rest_before(i)[0],
        )
        for i, (mode, exercise, block, s) in enumerate(plan.session_layout())
    ]
    patient_files, pattern_files, libraries = _files_by_id(bundle)
    ev = plan.evaluate
    noise = ev.noise_sd
    patients = tuple(
        _cohort_entry(p, patient_files, p.tolerance, p.noise_sd if noise is None else noise)
        for p in bundle.patients
    )
    patterns = tuple(_cohort_entry(p, pattern_files) for p in bundle.patterns)
    reward_file = None
    if isinstance(ev.reward, str):
        reward_file = display_path(bundle.path.parent / ev.reward)
    return PlanPreview(
        name=plan.name,
        title=plan.title,
        description=" ".join(plan.description.split()),
        file=display_path(bundle.path),
        ability=plan.ability,
        side=plan.side,
        phases=plan.phases,
        blocks=tuple(plan.blocks),
        sets_per_block=plan.sets_per_block,
        n_sets=plan.n_sets,
        feedback=plan.feedback,
        questions=EXERTION_QUESTIONS,
        sets=tuple(rows),
        exercises=tuple(
            ExerciseEntry(
                id=d.id,
                title=d.entry.title,
                name=d.entry.spoken_name(d.id),
                demonstration=d.entry.movement(plan.side),
                animation=d.entry.animation or "",
                sensor=d.entry.sensor,
                counting=d.entry.counting,
                rom=None if d.entry.rom is None else (d.entry.rom.low, d.entry.rom.high),
                catalogue=d.catalogue,
                file=display_path(d.path),
            )
            for d in bundle.exercises.values()
        ),
        rest=None if plan.rest is None else plan.rest.model_dump(),
        rep_seconds=plan.rep_seconds,
        expected_minutes=round(plan.expected_seconds() / 60.0, 1),
        safety=None if plan.safety is None else plan.safety.model_dump(exclude_none=True),
        safety_words=tuple(safety_in_words(plan.safety)),
        notes=tuple(_notes(plan, list(bundle.patients))),
        patients=patients,
        patterns=patterns,
        libraries=tuple(display_path(folder) for folder in libraries),
        policies=tuple(_policy_entry(ref.name, ref.path) for ref in bundle.policies),
        reward=bundle.reward.id,
        reward_file=reward_file,
        episodes=ev.episodes,
        seed=ev.seed,
        noise_sd=noise,
        perception=_perception_words(plan),
    )

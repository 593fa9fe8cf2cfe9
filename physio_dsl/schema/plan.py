"""Exercise plans: the session structure, goal reps per set, and what to evaluate."""

from typing import Annotated, Any, Literal

from pydantic import AfterValidator, Discriminator, Field, Tag, ValidationInfo, field_validator
from pydantic_core import PydanticCustomError

from .common import (
    EXERCISES,
    MAX_REPS,
    MODES,
    ExerciseId,
    ModeId,
    RunDocument,
    StrictModel,
    unique_by,
)
from .safety import SafetySpec
from .sensing import PerceptionSpec

__all__ = [
    "BUILTIN_POLICIES",
    "EvaluateSpec",
    "ExercisePlan",
    "ExploreSpec",
    "GoalReps",
    "RestSpec",
]

BUILTIN_POLICIES: tuple[str, ...] = ("fixed", "random", "heuristic", "oracle", "belief")
MAX_BLOCKS = 12

Reps = Annotated[int, Field(ge=1, le=MAX_REPS)]


def _block_key(key: str, info: ValidationInfo) -> str:
    """A goal mapping's exercise key: one of the plan's blocks (a paper exercise that is
    not one is left to the goal's own check, which says it is not in blocks)."""
    blocks = info.data.get("blocks")
    if blocks is not None and key not in blocks and key not in EXERCISES:
        raise PydanticCustomError(
            "unknown_exercise",
            "unknown exercise {key}",
            {"key": key, "allowed": ", ".join(blocks)},
        )
    return key


PerExercise = dict[Annotated[ExerciseId, AfterValidator(_block_key)], Reps]
PerPhase = dict[ModeId, PerExercise]


def _goal_mapping_form(value: Any) -> str:
    """Which mapping a clinician wrote: phase -> exercise -> reps when a value is itself a
    mapping or every key is a phase, else exercise -> reps (also for a non-mapping, so that
    its error says "a mapping")."""
    if not isinstance(value, dict) or not value:
        return "per_exercise"
    if any(isinstance(v, dict) for v in value.values()) or all(k in MODES for k in value):
        return "per_phase"
    return "per_exercise"


# Only the mapping form written is validated (and reported): an unknown phase key is not
# also an unknown exercise.
GoalMapping = Annotated[
    Annotated[PerExercise, Tag("per_exercise")] | Annotated[PerPhase, Tag("per_phase")],
    Discriminator(_goal_mapping_form),
]
GoalReps = Reps | list[Reps] | GoalMapping

# The paper's two phase pairs, by ability band; {assistive, resistive} is excluded because a
# patient ready for strengthening no longer needs assistance.
PHASE_PAIRS: dict[tuple[str, str], range] = {
    ("assistive", "active"): range(1, 4),
    ("active", "resistive"): range(4, 7),
}


def _band(abilities: range) -> str:
    """``range(1, 4)`` as clinicians write it: ``1-3``."""
    return f"{abilities.start}-{abilities.stop - 1}"


def _paper_blocks() -> list[ExerciseId]:
    return ["abduction", "flexion", "rotation"]


def _is_per_phase(goal: dict[Any, Any]) -> bool:
    return any(isinstance(v, dict) for v in goal.values())


def _goal_of(goal: dict[Any, Any], mode: str, exercise: str) -> int:
    """The goal of a set of ``exercise`` in phase ``mode`` from either mapping form."""
    if _is_per_phase(goal):
        return int(goal[mode][exercise])
    return int(goal[exercise])


def _check_keys(goal: dict[Any, Any], wanted: list[str], what: str, where: str = "") -> None:
    """Every one of ``wanted`` (the plan's ``blocks`` or ``phases``, as ``what`` names them),
    and nothing else, has a goal in ``goal``."""
    missing = [b for b in wanted if b not in goal]
    extra = [k for k in goal if k not in wanted]
    item = {"blocks": "exercise", "phases": "phase"}[what]
    if missing:
        raise ValueError(f"goal reps missing for {item}(s){where}: {', '.join(missing)}")
    if extra:
        raise ValueError(f"goal reps given for {item}(s) not in {what}{where}: {extra}")


class EvaluateSpec(StrictModel):
    """What ``physio run`` evaluates for this plan: the cohort, the policies and how long."""

    patients: list[str] = Field(min_length=1, max_length=50)
    """Patient ids looked up in ``library`` (e.g. average_performer), or patient profile
    files or folders of them, relative to this plan file."""
    patterns: list[str] = Field(min_length=1, max_length=50)
    """Pattern ids looked up in ``library``'s patterns/ folder (e.g. struggling_day), or
    performance pattern files or folders of them, relative to this plan file."""
    library: str | None = Field(default=None, min_length=1, max_length=500)
    """Folder of patient profiles (with the daily patterns in its patterns/ subfolder),
    relative to this plan file, where the ids in ``patients`` and ``patterns`` are looked
    up; default: a patients/ folder in this plan's folder or above it, then the patients
    shipped with physio_dsl."""
    policies: list[str] = Field(
        default_factory=lambda: ["fixed", "heuristic", "oracle"], min_length=1, max_length=20
    )
    """Built-in policy names (fixed, random, heuristic, oracle) or policy config
    files (relative to this plan file) to train or load and evaluate."""
    episodes: int = Field(default=500, ge=1, le=1_000_000)
    """Simulated sessions per patient and daily pattern (the paper: 500)."""
    seed: int = Field(default=0, ge=0, le=2**63 - 1)
    """Seed of the evaluation; the same seed gives bit-identical results."""
    noise_sd: float | None = Field(default=None, ge=0.0, le=10.0)
    """Override every patient's baseline noise (reps, standard deviation) for this plan."""
    reward: str | None = None
    """Reward file (relative to this plan) used to score built-in policies; default Eq. 2."""
    perception: PerceptionSpec | None = None
    """The robot's perception error while evaluating (rep miscounts, exertion-score error);
    omitted: perfect perception. Rewards still use the true reps and PE."""


class RestSpec(StrictModel):
    """Rest periods the robot gives between sets and between blocks, in seconds."""

    between_sets: int = Field(default=0, ge=0, le=1800)
    """Seconds of rest after each set before the next set of the same block."""
    between_blocks: int = Field(default=0, ge=0, le=3600)
    """Seconds of rest after a block's last set, before the next exercise."""


class ExploreSpec(StrictModel):
    """How the robot's policy explores, so that its logged sessions can evaluate others."""

    epsilon: float = Field(gt=0.0, le=1.0)
    """Chance per set that the robot instructs an adjustment drawn uniformly among those
    the safety limits allow, instead of its policy's; every logged set then records the
    probability its action had (off-policy evaluation reads it, see docs/ope.md)."""


class ExercisePlan(RunDocument):
    """A clinician's exercise plan: two phases of exercise blocks of sets (the paper: three)."""

    kind: Literal["plan"]
    """Document type; always ``plan``."""
    ability: int = Field(ge=1, le=6)
    """Patient ability level 1-6: 1-3 do assistive then active, 4-6 active then resistive."""
    phases: tuple[ModeId, ModeId]
    """The two phases, in order: [assistive, active] or [active, resistive]."""
    blocks: Annotated[
        list[ExerciseId], unique_by("", "each exercise may appear once per phase")
    ] = Field(default_factory=lambda: _paper_blocks(), min_length=1, max_length=MAX_BLOCKS)
    """Exercise blocks in each phase, in order (the paper: abduction, flexion, rotation):
    exercise ids from the exercise catalogues the plan can see (the shipped one, with the
    SPAR study's seven; ``evaluate.library``'s; an exercises/ folder here or above)."""
    sets_per_block: int = Field(default=3, ge=1, le=10)
    """Sets in each block (the paper: 3, giving 18 sets)."""
    goal_reps: GoalReps
    """Goal repetitions: one number for every set; a list with one number per block or per
    set; a number per exercise, e.g. {abduction: 8, flexion: 10, rotation: 6}; or a number
    per phase and exercise, e.g. {active: {abduction: 8, flexion: 6, rotation: 10},
    resistive: {abduction: 6, flexion: 5, rotation: 8}}."""
    feedback: Literal["after_block", "after_set", "never"] = "after_block"
    """When the robot asks how hard the exercise felt, read as a Borg CR10 score: after
    every set, after each block's last set (the paper), or never; physio show lists how it
    asks."""
    rest: RestSpec | None = None
    """Rest periods between sets and blocks (seconds); omitted: none are scheduled."""
    rep_seconds: float = Field(default=3.0, gt=0.0, le=60.0)
    """About how long one repetition takes, in seconds (for the expected duration)."""
    side: Literal["left", "right", "both"] = "right"
    """The affected side the patient exercises: the robot's words and demonstrations, the
    on-screen figures and where the IMUs go (that wrist and upper arm) follow it."""
    safety: SafetySpec | None = None
    """Clinical limits on every instruction, enforced for every policy and operator;
    omitted: none."""
    explore: ExploreSpec | None = None
    """Exploration within the safety limits (e.g. {epsilon: 0.1}); omitted: the policy's
    own actions only."""
    evaluate: EvaluateSpec
    """What ``physio run`` trains and evaluates for this plan."""

    @field_validator("phases")
    @classmethod
    def _allowed_phase_pair(cls, phases: tuple[str, str], info: ValidationInfo) -> tuple[str, str]:
        if set(phases) == {"assistive", "resistive"}:
            raise ValueError(
                "the phase pair {assistive, resistive} is excluded: patients ready for "
                "resistive (strengthening) work no longer need assistive support; use "
                "[assistive, active] or [active, resistive]"
            )
        if phases not in PHASE_PAIRS:
            raise ValueError(
                f"phases must be [assistive, active] or [active, resistive], got {list(phases)}"
            )
        ability = info.data.get("ability")
        if ability is not None and ability not in PHASE_PAIRS[phases]:
            fits = [pair for pair, band in PHASE_PAIRS.items() if ability in band]
            hint = "".join(
                f"; use [{', '.join(pair)}] for abilities {_band(PHASE_PAIRS[pair])}"
                for pair in fits
            )
            raise ValueError(
                f"phases {list(phases)} are for ability levels {_band(PHASE_PAIRS[phases])}, "
                f"but ability is {ability}{hint}"
            )
        return phases

    @field_validator("goal_reps")
    @classmethod
    def _goal_reps_shape(cls, goal: GoalReps, info: ValidationInfo) -> GoalReps:
        blocks = info.data.get("blocks")
        per_block = info.data.get("sets_per_block")
        if blocks is None or per_block is None:
            return goal  # those fields have their own errors
        n_blocks = 2 * len(blocks)
        n_sets = n_blocks * per_block
        if isinstance(goal, list) and len(goal) not in {1, n_blocks, n_sets}:
            raise ValueError(
                f"expected one goal, {n_blocks} (one per block) or {n_sets} (one per set), "
                f"got a list of {len(goal)}"
            )
        if isinstance(goal, dict) and _is_per_phase(goal):
            phases = info.data.get("phases")
            if phases is None:
                return goal
            _check_keys(goal, list(phases), "phases")
            for phase in phases:
                exercises: Any = goal[phase]
                _check_keys(exercises, blocks, "blocks", f" in phase {phase}")
        elif isinstance(goal, dict):
            _check_keys(goal, blocks, "blocks")
        return goal

    @field_validator("safety")
    @classmethod
    def _safety_can_fire(cls, safety: SafetySpec | None, info: ValidationInfo) -> Any:
        if safety is not None and info.data.get("feedback") == "never":
            rules = safety.asks_exertion()
            if rules:
                # Pain is heard in the answer to the exertion question, as the score is.
                heard = (
                    "the patient's answer to the exertion question (its pain)"
                    if "stop_if_pain" in rules
                    else "the patient's exertion score"
                )
                raise ValueError(
                    f"{' and '.join(rules)} act on {heard}, but feedback "
                    "is 'never': the robot never asks, so the rule could never fire; ask "
                    "(feedback: after_block or after_set) or remove the rule"
                )
        return safety

    @property
    def n_sets(self) -> int:
        """Number of sets in the whole session."""
        return 2 * len(self.blocks) * self.sets_per_block

    def goal_per_set(self) -> list[int]:
        """Goal reps of every set, in session order."""
        n_blocks = 2 * len(self.blocks)
        goal = self.goal_reps
        if isinstance(goal, int):
            return [goal] * self.n_sets
        if isinstance(goal, dict):
            return [
                _goal_of(goal, mode, exercise) for mode, exercise, _, _ in self.session_layout()
            ]
        if len(goal) == 1:
            return goal * self.n_sets
        if len(goal) == n_blocks and n_blocks != self.n_sets:
            return [g for g in goal for _ in range(self.sets_per_block)]
        return list(goal)

    def asks_exertion(self) -> list[bool]:
        """Whether the robot asks for exertion after each set, in session order.

        The one rule of ``feedback``: ``after_set`` asks after every set, ``after_block``
        after the last set of each block, ``never`` not at all.
        """
        per_block = self.sets_per_block
        if self.feedback == "after_set":
            return [True] * self.n_sets
        if self.feedback == "after_block":
            return [s % per_block == per_block - 1 for s in range(self.n_sets)]
        return [False] * self.n_sets

    def rest_before(self, s: int) -> tuple[int, str | None]:
        """(seconds, ``between_sets`` or ``between_blocks``) of the rest before 0-based set
        ``s``; (0, None) before the first set or when the plan schedules none."""
        if s == 0 or self.rest is None:
            return 0, None
        if s % self.sets_per_block == 0:
            return self.rest.between_blocks, "between_blocks"
        return self.rest.between_sets, "between_sets"

    def expected_seconds(self) -> float:
        """The session's expected length: every goal rep at ``rep_seconds`` plus the rests."""
        work = sum(self.goal_per_set()) * self.rep_seconds
        return work + sum(self.rest_before(s)[0] for s in range(self.n_sets))

    def exercise_codes(self) -> tuple[str, ...]:
        """The exercises by integer code: the paper's three first, so that their codes (and
        an existing plan's states and results) never change, then the plan's other
        exercises in block order."""
        return (*EXERCISES, *(e for e in self.blocks if e not in EXERCISES))

    def session_layout(self) -> list[tuple[str, str, int, int]]:
        """(phase mode, exercise, block index, set within block) of every set, 0-based."""
        layout: list[tuple[str, str, int, int]] = []
        for p, mode in enumerate(self.phases):
            for b, exercise in enumerate(self.blocks):
                for s in range(self.sets_per_block):
                    layout.append((mode, exercise, p * len(self.blocks) + b, s))
        return layout

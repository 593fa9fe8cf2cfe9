"""Policy and training configs: the state the agent sees, its actions, and how it learns."""

from abc import abstractmethod
from typing import TYPE_CHECKING, Annotated, Any, ClassVar, Literal, Protocol, Self, get_args

from pydantic import Field, ValidationInfo, field_validator, model_validator

from .common import EXERCISES, TOLERANCES, Slug, StrictModel, unique_by
from .reward import RewardSpec
from .sensing import PerceptionSpec

__all__ = [
    "KNOT_GRID",
    "SessionShape",
    "SetFeature",
    "ToleranceFeature",
    "AvgRepsFeature",
    "LastPEBandFeature",
    "LastCappedFeature",
    "BeliefCapacityFeature",
    "LastSessionPEFeature",
    "LastROMBandFeature",
    "PhaseFeature",
    "ExerciseFeature",
    "BlockFeature",
    "SetInBlockFeature",
    "StateFeature",
    "STATE_FEATURES",
    "StateSpec",
    "ActionSpec",
    "EpsilonSchedule",
    "QLearningSettings",
    "PPOSettings",
    "QLearningAlgorithm",
    "PPOAlgorithm",
    "AutoAlgorithm",
    "Algorithm",
    "TrainSpec",
    "PolicyConfig",
]


# Grid points per range-valued pattern knot that the belief hypotheses use by default.
KNOT_GRID = 7


class SessionShape(Protocol):
    """What a state feature reads of a compiled session (``compile.arrays.SessionArrays``):
    its number of sets and each set's exercise code (0-based, indexable by set)."""

    @property
    def n_sets(self) -> int: ...
    @property
    def exercise(self) -> Any: ...


class _Feature(StrictModel):
    """A state feature's kernel-side facts, owned by its class: the one registry of kinds.

    ``code`` is the integer the kernels know the kind by (``StateArrays.kind``);
    ``dynamic`` features depend on what happened in the session, and their digit is added by
    the kernels set by set (``kernels/state.py``); every other feature's digit is known
    before the session and summed at compile time from :meth:`digit`.
    """

    code: ClassVar[int]
    dynamic: ClassVar[bool] = False

    @abstractmethod
    def cardinality(self, session: SessionShape) -> int:
        """How many codes the feature takes on ``session``."""

    def digit(self, session: SessionShape, tolerance: int, s: int) -> int:
        """The feature's code at 0-based set ``s`` for a patient of ``tolerance`` (a code
        in TOLERANCES); only features that are not ``dynamic``."""
        raise TypeError(f"{type(self).__name__} depends on the session's history")


class _Layout(_Feature):
    """A feature read off the session's layout: ``column`` names the compiled session's
    per-set codes, ``size`` how many there are (a number, or the session field holding it)."""

    column: ClassVar[str]
    size: ClassVar[int | str]

    def cardinality(self, session: SessionShape) -> int:
        """One code per value of the column."""
        return self.size if isinstance(self.size, int) else int(getattr(session, self.size))

    def digit(self, session: SessionShape, tolerance: int, s: int) -> int:
        """The column's code at set ``s``."""
        return int(getattr(session, self.column)[s])


class _PercentBins(_Feature):
    """A feature binning a value in % of goal: ``low_pct``, ``high_pct`` and ``bin_pct``
    (declared by each feature, with its own defaults) must tile the range exactly."""

    dynamic: ClassVar[bool] = True

    if TYPE_CHECKING:  # declared by each feature: there they keep their place and defaults
        low_pct: float
        high_pct: float
        bin_pct: float

    @model_validator(mode="after")
    def _bins(self) -> Self:
        if self.high_pct <= self.low_pct:
            raise ValueError("high_pct must be above low_pct")
        n = (self.high_pct - self.low_pct) / self.bin_pct
        if abs(n - round(n)) > 1e-9 or round(n) > 200:
            raise ValueError(
                "high_pct - low_pct must be a whole number (at most 200) of bin_pct widths"
            )
        return self

    @property
    def n_bins(self) -> int:
        """Number of bins."""
        return int(round((self.high_pct - self.low_pct) / self.bin_pct))

    def cardinality(self, session: SessionShape) -> int:
        """One code per bin."""
        return self.n_bins


class _Bands(_Feature):
    """A feature banding a Borg CR10 score at ``edges`` (declared by each feature); its codes
    are one per band and 0 for "no score" (no answer yet, nothing carried)."""

    dynamic: ClassVar[bool] = True

    if TYPE_CHECKING:
        edges: list[float]

    def cardinality(self, session: SessionShape) -> int:
        """One code per band (one more band than edges) and one for "no score"."""
        return len(self.edges) + 2

    @field_validator("edges", check_fields=False)
    @classmethod
    def _increasing(cls, edges: list[float]) -> list[float]:
        if any(b <= a for a, b in zip(edges, edges[1:], strict=False)):
            raise ValueError(f"edges must be strictly increasing, got {edges}")
        return edges


class SetFeature(_Feature):
    """The current set number (the paper's s_set)."""

    kind: Literal["set"]
    """Feature type: current set, one code per set."""

    code: ClassVar[int] = 0

    def cardinality(self, session: SessionShape) -> int:
        """One code per set."""
        return session.n_sets

    def digit(self, session: SessionShape, tolerance: int, s: int) -> int:
        """The code at set ``s``."""
        return s


class ToleranceFeature(_Feature):
    """The patient's exertion tolerance group from the profile (low / average / high)."""

    kind: Literal["tolerance"]
    """Feature type: exertion tolerance, 3 codes."""

    code: ClassVar[int] = 1

    def cardinality(self, session: SessionShape) -> int:
        """One code per tolerance group."""
        return len(TOLERANCES)

    def digit(self, session: SessionShape, tolerance: int, s: int) -> int:
        """The code at set ``s``."""
        return tolerance


class AvgRepsFeature(_PercentBins):
    """Running average of achieved reps over the last sets, as % of goal, in bins."""

    kind: Literal["avg_reps"]
    """Feature type: running-average achieved reps (the paper: window 2, 30-149.9% in 10%)."""

    code: ClassVar[int] = 2
    window: int = Field(default=2, ge=1, le=18)
    """How many past sets to average; before that many exist, the sets done so far."""
    low_pct: float = Field(default=30.0, ge=0.0, le=500.0)
    """Lower edge of the first bin, in % of goal (lower values clamp into it)."""
    high_pct: float = Field(default=150.0, ge=0.0, le=500.0)
    """Upper edge of the last bin, in % of goal (higher values clamp into it)."""
    bin_pct: float = Field(default=10.0, gt=0.0, le=500.0)
    """Width of each bin in % of goal."""
    start_pct: float = Field(default=100.0, ge=0.0, le=500.0)
    """Value used at the first set, before any set is done."""


class LastPEBandFeature(_Bands):
    """The band of the most recent PE the patient reported (code 0: no answer yet)."""

    kind: Literal["last_pe_band"]
    """Feature type: band of the last reported perceived exertion."""

    code: ClassVar[int] = 3
    edges: list[float] = Field(default_factory=lambda: [2.0, 4.0, 6.0], min_length=1)
    """Band edges on the Borg CR10 scale; a PE equal to an edge falls in the upper band."""


class LastCappedFeature(_Feature):
    """Whether the last set ended at the instructed cap (patient did every instructed rep)."""

    kind: Literal["last_capped"]
    """Feature type: 1 when the last set's achieved reps reached the instructed reps."""

    code: ClassVar[int] = 4
    dynamic: ClassVar[bool] = True

    def cardinality(self, session: SessionShape) -> int:
        """Capped or not."""
        return 2


class BeliefCapacityFeature(_PercentBins):
    """The robot's belief about today's capacity: the posterior mean of this set's expected
    baseline (goal x the day's pattern multiplier, x the day's capacity scale in a course),
    as % of goal, in bins.

    The posterior is over the cohort's declared patterns (each drop set and each grid point
    of a range-valued knot a hypothesis, uniform prior per pattern), updated after every set
    from the reps counted (censored at the instruction) and the exertion heard, under the
    patient's baseline noise and the declared perception error: the belief policy's
    inference, as one state digit.
    """

    kind: Literal["belief_capacity"]
    """Feature type: posterior mean of today's capacity, in bins of % of goal."""

    code: ClassVar[int] = 9
    low_pct: float = Field(default=50.0, ge=0.0, le=500.0)
    """Lower edge of the first bin, in % of goal (lower values clamp into it)."""
    high_pct: float = Field(default=130.0, ge=0.0, le=500.0)
    """Upper edge of the last bin, in % of goal (higher values clamp into it)."""
    bin_pct: float = Field(default=5.0, gt=0.0, le=500.0)
    """Width of each bin in % of goal."""
    knot_grid: int = Field(default=KNOT_GRID, ge=1, le=25)
    """Grid points per range-valued pattern knot (midpoints of equal-width bins)."""


class LastSessionPEFeature(_Bands):
    """The band of the previous session's mean heard PE, carried over within a course.

    Code 0: no previous session (every single session outside a course), or no score was
    heard in it. In a course it is the mean exertion the robot heard in the patient's last
    attended session (``physio course``; docs/courses.md).
    """

    kind: Literal["last_session_pe"]
    """Feature type: band of the last session's mean heard perceived exertion."""

    code: ClassVar[int] = 10
    edges: list[float] = Field(default_factory=lambda: [2.0, 3.0, 4.0], min_length=1)
    """Band edges on the Borg CR10 scale; a mean equal to an edge falls in the upper band."""


class LastROMBandFeature(_Feature):
    """The band of the range of motion (ROM) measured in the most recent set that had one
    (code 0: none measured yet).

    Simulated, it is the patient model's ROM (``rom`` in the profile: a declared, assumed
    decline with over-exertion) through its measurement error; live, the ROM the robot
    sends or counts from an IMU recording (docs/runtime.md).
    """

    kind: Literal["last_rom_band"]
    """Feature type: band of the last measured range of motion, in degrees."""

    code: ClassVar[int] = 11
    dynamic: ClassVar[bool] = True
    edges: list[float] = Field(default_factory=lambda: [100.0, 112.0], min_length=1, max_length=10)
    """Band edges in degrees; a ROM equal to an edge falls in the upper band (default: the
    default patient model's full 120 degrees less 16.7% and 6.7%, i.e. PE above 7.8 and
    above 6.1 on that model)."""

    @field_validator("edges")
    @classmethod
    def _increasing(cls, edges: list[float]) -> list[float]:
        if any(b <= a for a, b in zip(edges, edges[1:], strict=False)):
            raise ValueError(f"edges must be strictly increasing, got {edges}")
        return edges

    def cardinality(self, session: SessionShape) -> int:
        """One code per band (one more band than edges) and one for "none measured"."""
        return len(self.edges) + 2


class PhaseFeature(_Layout):
    """Which of the two phases the session is in."""

    kind: Literal["phase"]
    """Feature type: phase index, 2 codes."""

    code: ClassVar[int] = 5
    column: ClassVar[str] = "phase"
    size: ClassVar[int | str] = 2


class ExerciseFeature(_Layout):
    """Which exercise the current set is (the paper's: abduction, flexion, rotation)."""

    kind: Literal["exercise"]
    """Feature type: exercise, one code for each of the paper's three exercises (always)
    and for each other exercise of the plan's blocks."""

    code: ClassVar[int] = 6
    column: ClassVar[str] = "exercise"
    size: ClassVar[int | str] = len(EXERCISES)

    def cardinality(self, session: SessionShape) -> int:
        """The paper's three codes, and one more for each other exercise of the plan (their
        codes follow the paper's, ``ExercisePlan.exercise_codes``)."""
        return max(len(EXERCISES), max((int(c) for c in session.exercise), default=0) + 1)


class BlockFeature(_Layout):
    """Which block of the session the current set belongs to."""

    kind: Literal["block"]
    """Feature type: block index, one code per block."""

    code: ClassVar[int] = 7
    column: ClassVar[str] = "block"
    size: ClassVar[int | str] = "n_blocks"


class SetInBlockFeature(_Layout):
    """Position of the current set within its block."""

    kind: Literal["set_in_block"]
    """Feature type: set within block, one code per set of a block."""

    code: ClassVar[int] = 8
    column: ClassVar[str] = "set_in_block"
    size: ClassVar[int | str] = "sets_per_block"


StateFeature = Annotated[
    SetFeature
    | ToleranceFeature
    | AvgRepsFeature
    | LastPEBandFeature
    | LastCappedFeature
    | BeliefCapacityFeature
    | LastSessionPEFeature
    | LastROMBandFeature
    | PhaseFeature
    | ExerciseFeature
    | BlockFeature
    | SetInBlockFeature,
    Field(discriminator="kind"),
]

# Every state feature class, in the discriminated union's order: the registry of kinds.
STATE_FEATURES: tuple[type[_Feature], ...] = get_args(get_args(StateFeature)[0])


def _paper_features() -> list[StateFeature]:
    return [
        SetFeature(kind="set"),
        ToleranceFeature(kind="tolerance"),
        AvgRepsFeature(kind="avg_reps"),
    ]


class StateSpec(StrictModel):
    """The state the agent observes: a product of discrete features."""

    features: Annotated[list[StateFeature], unique_by("kind", "each feature may appear once")] = (
        Field(default_factory=_paper_features, min_length=1)
    )
    """Features in order (the paper: set, tolerance, avg_reps = 18 x 3 x 12 = 648 states)."""


class ActionSpec(StrictModel):
    """Actions: percentage adjustments of the set's goal reps (the paper: -70% ... +70%)."""

    min: float = Field(default=-0.7, gt=-1.0, le=5.0)
    """Smallest adjustment, as a fraction of goal (-0.7 = 70% fewer reps)."""
    max: float = Field(default=0.7, gt=-1.0, le=5.0)
    """Largest adjustment, as a fraction of goal."""
    step: float = Field(default=0.1, gt=0.0, le=5.0)
    """Spacing of the adjustments (0.1 = 10% steps, 15 actions)."""
    values: list[Annotated[float, Field(gt=-1.0, le=5.0)]] | None = Field(
        default=None, min_length=1, max_length=200
    )
    """Explicit list of adjustments instead of min/max/step."""

    @model_validator(mode="after")
    def _grid(self) -> Self:
        if self.values is not None:
            if any(b <= a for a, b in zip(self.values, self.values[1:], strict=False)):
                raise ValueError("action values must be strictly increasing")
            return self
        if self.max < self.min:
            raise ValueError("max must not be below min")
        n = (self.max - self.min) / self.step
        if abs(n - round(n)) > 1e-6 or round(n) + 1 > 200:
            raise ValueError("max - min must be a whole number (< 200) of steps")
        return self

    def grid(self) -> list[float]:
        """Every action as a fraction, rounded to 6 decimals, in increasing order."""
        if self.values is not None:
            return [round(v, 6) for v in self.values]
        n = int(round((self.max - self.min) / self.step))
        return [round(self.min + i * self.step, 6) for i in range(n + 1)]


class EpsilonSchedule(StrictModel):
    """Linear decay of the exploration rate over a fraction of training."""

    start: float = Field(default=1.0, ge=0.0, le=1.0)
    """Exploration rate at the first step."""
    end: float = Field(default=0.05, ge=0.0, le=1.0)
    """Exploration rate after the decay."""
    decay_fraction: float = Field(default=0.5, gt=0.0, le=1.0)
    """Fraction of the training steps over which epsilon falls from start to end."""


class QLearningSettings(StrictModel):
    """Hyperparameters of tabular Q-learning."""

    steps: int = Field(default=1_000_000, ge=1, le=10_000_000_000)
    """Training set-steps (18 per episode in the standard session)."""
    gamma: float = Field(default=0.9, ge=0.0, le=1.0)
    """Discount factor."""
    learning_rate: float | Literal["inverse_visits"] = "inverse_visits"
    """Step size: a constant, or 1/visits of the (state, action) pair."""
    min_learning_rate: float = Field(default=0.0, ge=0.0, le=1.0)
    """Floor on the 1/visits step size (0 = none)."""
    epsilon: EpsilonSchedule = Field(default_factory=EpsilonSchedule)
    """Exploration schedule (epsilon-greedy)."""

    @field_validator("learning_rate")
    @classmethod
    def _rate(cls, rate: float | str) -> float | str:
        if isinstance(rate, float) and not 0.0 < rate <= 1.0:
            raise ValueError("a constant learning_rate must be in (0, 1]")
        return rate


class PPOSettings(StrictModel):
    """Hyperparameters of stable-baselines3 PPO (defaults: SB3's, 100k steps as in the paper)."""

    steps: int = Field(default=100_000, ge=1, le=1_000_000_000)
    """Total environment timesteps (the paper: 100,000)."""
    learning_rate: float = Field(default=3e-4, gt=0.0, le=1.0)
    """Adam step size."""
    n_steps: int = Field(default=2048, ge=8, le=1_000_000)
    """Rollout length per environment before each update."""
    batch_size: int = Field(default=64, ge=2, le=1_000_000)
    """Minibatch size."""
    n_epochs: int = Field(default=10, ge=1, le=100)
    """Optimisation epochs per update."""
    gamma: float = Field(default=0.99, ge=0.0, le=1.0)
    """Discount factor."""
    gae_lambda: float = Field(default=0.95, ge=0.0, le=1.0)
    """GAE lambda."""
    clip_range: float = Field(default=0.2, gt=0.0, le=1.0)
    """PPO clipping range."""
    ent_coef: float = Field(default=0.0, ge=0.0, le=1.0)
    """Entropy bonus coefficient."""
    net_arch: list[Annotated[int, Field(ge=1, le=4096)]] = Field(
        default_factory=lambda: [64, 64], min_length=1, max_length=8
    )
    """Hidden layer sizes of the policy and value networks."""
    n_envs: int = Field(default=1, ge=1, le=64)
    """Sessions stepped together in the rollout (one batch-kernel call per set for all of
    them); each update sees ``n_steps`` x ``n_envs`` timesteps."""
    observation: Literal["one_hot", "scaled"] = "one_hot"
    """How the discrete state is fed to the network."""


class QLearningAlgorithm(QLearningSettings):
    """Tabular Q-learning, trained entirely inside numba."""

    kind: Literal["q_learning"]
    """Algorithm type: tabular Q-learning."""


class PPOAlgorithm(PPOSettings):
    """Proximal Policy Optimization through stable-baselines3 (CPU)."""

    kind: Literal["ppo"]
    """Algorithm type: PPO."""


class AutoAlgorithm(StrictModel):
    """Tabular Q-learning when the state space is small enough, PPO otherwise."""

    kind: Literal["auto"]
    """Algorithm type: choose by state-space size."""
    tabular_max_states: int = Field(default=20_000, ge=1, le=100_000_000)
    """Largest state space (codes) trained with tabular Q-learning."""
    q_learning: QLearningSettings = Field(default_factory=QLearningSettings)
    """Settings if Q-learning is chosen."""
    ppo: PPOSettings = Field(default_factory=PPOSettings)
    """Settings if PPO is chosen."""


Algorithm = Annotated[
    QLearningAlgorithm | PPOAlgorithm | AutoAlgorithm, Field(discriminator="kind")
]


class TrainSpec(StrictModel):
    """What the policy is trained on: a plan and a cohort of patients and patterns."""

    plan: str | None = None
    """Plan file (relative to this config) whose session is trained on; when absent,
    ``physio run`` trains on the plan being run (with ``course``: the course's last stage)."""
    course: str | None = None
    """Course file (relative to this config) to train on: each training session's context
    (pattern, capacity scale, last session's mean heard PE) is drawn from the course as
    simulated with the heuristic policy at the training seed (every attended session, each
    played on the training plan). The course names the patient and patterns; ``plan``
    defaults to its last stage. Tabular Q-learning only."""
    patients: list[str] = Field(default_factory=lambda: [], max_length=50)
    """Patient files or folders (relative to this config); empty: the plan's cohort."""
    patterns: list[str] = Field(default_factory=lambda: [], max_length=50)
    """Pattern files or folders (relative to this config); empty: the plan's cohort."""
    seed: int = Field(default=0, ge=0, le=2**63 - 1)
    """Training seed; the same seed gives the same policy."""
    noise_sd: float | None = Field(default=None, ge=0.0, le=10.0)
    """Override every patient's baseline noise while training."""
    perception: PerceptionSpec | None = None
    """The robot's perception error while training (rep miscounts, exertion-score error):
    the policy learns from what it would really perceive; omitted: perfect perception."""

    @model_validator(mode="after")
    def _course_cohort(self) -> Self:
        if self.course is not None and (self.patients or self.patterns):
            raise ValueError(
                "a course names its own patient and patterns: leave train.patients and "
                "train.patterns empty when train.course is given"
            )
        return self


class PolicyConfig(StrictModel):
    """A learned policy's state, actions, reward and training algorithm."""

    kind: Literal["policy"]
    """Document type; always ``policy``."""
    name: Slug
    """Identifier of the policy; names its artifact folder."""
    description: str = Field(default="", max_length=4000)
    """What this policy is for, in plain words."""
    state: StateSpec = Field(default_factory=StateSpec)
    """The state the agent observes (default: the paper's)."""
    actions: ActionSpec = Field(default_factory=ActionSpec)
    """The instruction adjustments the agent chooses from (default: the paper's 15)."""
    reward: RewardSpec | str | None = None
    """Reward: inline, or a reward file relative to this config; default the paper's Eq. 2."""
    algorithm: Algorithm = Field(default_factory=lambda: AutoAlgorithm(kind="auto"))
    """How to learn: q_learning, ppo, or auto (by state-space size)."""
    train: TrainSpec = Field(default_factory=TrainSpec)
    """What to train on."""

    @field_validator("train")
    @classmethod
    def _course_learner(cls, train: TrainSpec, info: ValidationInfo) -> TrainSpec:
        # Course contexts are drawn into the tabular learner's episodes; the PPO environment
        # plays fresh single sessions. (auto is checked once the state size is known.)
        if train.course is not None and isinstance(info.data.get("algorithm"), PPOAlgorithm):
            raise ValueError(
                "course: training on a course needs tabular Q-learning (algorithm.kind "
                "q_learning or auto), not ppo"
            )
        return train

"""What a session produces at each step: plain frozen records, no logic.

:class:`~physio_dsl.session.engine.SessionEngine` fills them; front ends (the walkthrough,
the live runtime) show or send them.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..sim.session import SetOutcome

__all__ = [
    "AgentView",
    "Feature",
    "History",
    "Instruction",
    "Limits",
    "PatientReply",
    "Perceived",
    "SafetyEvent",
    "SetRecord",
    "Upcoming",
]


@dataclass(frozen=True)
class Instruction:
    """What the robot does to instruct one set: voice, caption and arm demonstration."""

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
    demonstration: str
    action_string: str
    requested_reps: int = 0  # what the policy or a person asked for, before the limits
    shield: str | None = None  # the safety rule that changed it; None: the limits allowed it
    side: str = "right"  # the affected side the patient exercises
    sensors: str = ""  # where the IMUs go for that side
    animation: str = ""  # the exercise's on-screen animation (its catalogue entry's)

    @property
    def skipped(self) -> bool:
        """True when a safety rule skips this set (it ended the block or the session)."""
        return self.instructed_reps == 0


@dataclass(frozen=True)
class Limits:
    """The reps a person may instruct for a set without confirming: the safety limits'
    range for it (``min_reps`` 0..``max_reps``; both 0 when a rule skips the set)."""

    min_reps: int
    max_reps: int


@dataclass(frozen=True)
class SafetyEvent:
    """A safety rule acting before a set: a rest, the end of a block, or a stop."""

    kind: str  # "rest", "end_block" or "stop"
    rule: str
    seconds: int  # length of a rest (0 for the others)
    utterance: str  # what the robot says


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
    note: str | None = None  # why there are no values (a table's never-visited state)


@dataclass(frozen=True)
class PatientReply:
    """What the patient did and said in one set."""

    achieved_reps: int
    pe_score: float
    pe_label: str
    asked: bool
    question: str | None
    answer: str | None
    source: str  # "simulated", "role-play" or "live"


@dataclass(frozen=True)
class Perceived:
    """What the robot perceived in one set, beside what really happened.

    Only made when the plan declares a perception error (``evaluate.perception``): the
    reps its counter reported and, after the sets it asks about, the score it heard.
    """

    observed_reps: int  # what the rep counter reported
    achieved_reps: int  # what the patient really did
    asked: bool  # the robot asked for the exertion score after this set
    reported_pe: float | None  # the score the robot heard; None: not asked or not understood
    true_pe: float

    @property
    def understood(self) -> bool:
        """True when the robot asked and heard a score."""
        return self.asked and self.reported_pe is not None

    @property
    def reps_text(self) -> str:
        """What the counter reported against the truth: ``robot counted 6 of 7``."""
        return f"robot counted {self.observed_reps} of {self.achieved_reps}"

    @property
    def pe_text(self) -> str | None:
        """``heard 6 · true 5.5``, ``not understood — will ask again``, or None if not asked."""
        if not self.asked:
            return None
        if self.reported_pe is None:
            return "not understood — will ask again"
        return f"heard {_score(self.reported_pe)} · true {_score(self.true_pe)}"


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
class History:
    """Per-set series of the sets done so far, for charts."""

    goal: tuple[int, ...]
    instructed: tuple[int, ...]
    baseline: tuple[int, ...]
    achieved: tuple[int, ...]
    pe: tuple[float, ...]
    cumulative_reward: tuple[float, ...]


@dataclass(frozen=True)
class Upcoming:
    """What comes before the next set (:meth:`SessionEngine.advance`): the sets a safety
    rule skipped (played at once), the rule's event, the rest before the set, and the
    set's instruction; ``instruction`` is None when the session is over."""

    skipped: tuple[SetRecord, ...]
    event: SafetyEvent | None  # the rule that skipped sets (end_block, stop), or a rest
    rest: SafetyEvent | None  # the rest before the next set (a safety rest or the plan's)
    instruction: Instruction | None

    @property
    def stopped(self) -> bool:
        """True when a safety rule ended the session."""
        return self.event is not None and self.event.kind == "stop"

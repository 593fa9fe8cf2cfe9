"""The small records the compiled session kernels take and fill.

Kernel functions take a few of these instead of dozens of loose arrays and scalars.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

__all__ = [
    "KernelModel",
    "SetLog",
    "Cell",
    "Cells",
    "SetInput",
    "SetFacts",
    "QSettings",
]


class SetLog(NamedTuple):
    """Per-set records: [sets] for one session, or [episodes, sets] for a batch."""

    action: np.ndarray  # int64 action index (-1: typed in by a wizard)
    instructed: np.ndarray  # int64
    baseline: np.ndarray  # int64 (hidden from the robot)
    achieved: np.ndarray  # int64 (Eq. 1, or what a role-played patient did)
    pe: np.ndarray  # float64 true PE
    asked: np.ndarray  # int64 1 where the robot asked for exertion
    reward: np.ndarray  # float64
    terms: np.ndarray  # float64 [..., terms] unweighted reward terms
    state: np.ndarray  # int64 state code before the set
    observed: np.ndarray  # int64 reps the robot counted
    reported: np.ndarray  # float64 PE the robot heard (NaN: not asked or not understood)
    requested: np.ndarray  # int64 reps the policy or person asked for, before the shield
    shield: np.ndarray  # int64 safety rule that changed the instruction (0: none)
    guard: np.ndarray  # int64 [..., GUARD_COLUMNS] the shield's running counts (kernels.safety)


class Cell(NamedTuple):
    """One simulated session: patient, pattern, and where its random streams start."""

    patient: int
    pattern: int
    seed: np.uint64
    episode: np.uint64
    noise_sd: float  # < 0: the patient's own noise
    capacity: float  # the day's capacity scale (1.0; a course's fatigue and progress)
    carried_pe: float  # mean PE heard in the last session (NaN: none; outside courses)


class Cells(NamedTuple):
    """A batch of sessions: one (patient, pattern) per episode, numbered from ``offset``."""

    patient: np.ndarray  # int64[E]
    pattern: np.ndarray  # int64[E]
    seed: np.uint64
    offset: int
    noise_sd: float
    capacity: np.ndarray  # float64[E] each session's capacity scale (ones outside courses)
    carried_pe: np.ndarray  # float64[E] last session's mean heard PE (NaN outside courses)


class SetInput(NamedTuple):
    """What the robot instructs for a set, and what a role-played patient says happened."""

    action_index: int  # -1 when the instruction was typed in
    instructed: int
    action: float  # fraction of the goal
    achieved: int  # < 0: from Eq. 1
    pe: float  # NaN: from the patient model
    confirmed: int  # 1: a person confirmed this instruction outside the safety limits
    perceived: int  # 1: achieved and pe are the robot's own count and heard score (live)


class SetFacts(NamedTuple):
    """The per-set quantities a reward term may read (the expression language's names)."""

    achieved: int
    baseline: int
    instructed: int
    goal: int
    pe: float
    action: float
    set_number: int  # 1-based
    n_sets: int
    optimal_pe: float


class QSettings(NamedTuple):
    """Tabular Q-learning settings in kernel form."""

    steps: int
    gamma: float
    lr_constant: float  # <= 0 selects 1/visits
    lr_floor: float
    eps_start: float
    eps_end: float
    eps_decay: float  # steps over which epsilon decays linearly


class KernelModel(NamedTuple):
    """Everything a compiled kernel reads about a model, in one argument."""

    session: Any  # physio_dsl.compile.arrays.SessionArrays
    cohort: Any  # CohortArrays
    reward: Any  # RewardArrays
    state: Any  # StateArrays
    perception: Any  # PerceptionArrays
    safety: Any  # SafetyArrays
    actions: np.ndarray  # float64[A] action fractions of the goal

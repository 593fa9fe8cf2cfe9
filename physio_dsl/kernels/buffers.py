"""The small records the compiled session kernels take and fill.

Kernel functions take a few of these instead of dozens of loose arrays and scalars.
"""

from __future__ import annotations

import math
import typing
from typing import Annotated, Any, NamedTuple

import numpy as np

__all__ = [
    "KernelModel",
    "LogField",
    "SetLog",
    "log_fields",
    "Cell",
    "Cells",
    "Episode",
    "SetInput",
    "SetFacts",
    "QSettings",
]


class LogField(NamedTuple):
    """How one per-set quantity is kept in a :class:`SetLog` and shown in the records."""

    dtype: str  # "int64" or "float64"
    column: str  # the per-set record column it fills ("" for the shield's bookkeeping)
    width: str = ""  # "": one value per set; "terms": one per reward term; "guard": the
    # shield's running counts (kernels.safety.GUARD_COLUMNS)
    fill: float = 0.0  # the value before a set writes it (NaN: a field only some models write)


# SetLog is the one definition of the per-set record: each field's type, and the record
# column it becomes (physio_dsl.sim.records derives the batch arrays, the record table,
# the JSONL, CSV and Parquet logs, the walkthrough's and the live session's logs from it;
# the generated kernels' scratch logs are written out from it too).


class SetLog(NamedTuple):
    """Per-set records: [sets] for one session, or [episodes, sets] for a batch."""

    action: Annotated[np.ndarray, LogField("int64", "action_index")]  # -1: typed in by a person
    instructed: Annotated[np.ndarray, LogField("int64", "instructed_reps")]
    baseline: Annotated[np.ndarray, LogField("int64", "baseline_reps")]  # hidden from the robot
    achieved: Annotated[np.ndarray, LogField("int64", "achieved_reps")]  # Eq. 1, or what was done
    pe: Annotated[np.ndarray, LogField("float64", "pe_score")]  # the true PE
    asked: Annotated[np.ndarray, LogField("int64", "pe_asked")]  # 1 where the robot asked
    reward: Annotated[np.ndarray, LogField("float64", "reward")]
    terms: Annotated[np.ndarray, LogField("float64", "reward_", "terms")]  # unweighted terms
    state: Annotated[np.ndarray, LogField("int64", "state")]  # state code before the set
    observed: Annotated[np.ndarray, LogField("int64", "observed_reps")]  # reps the robot counted
    reported: Annotated[np.ndarray, LogField("float64", "reported_pe")]  # PE heard (NaN: none)
    pain: Annotated[np.ndarray, LogField("int64", "pain")]  # pain heard (kernels.pain codes)
    rom: Annotated[
        np.ndarray, LogField("float64", "rom", "", math.nan)
    ]  # ROM measured, degrees (NaN: none)
    requested: Annotated[np.ndarray, LogField("int64", "requested_reps")]  # before the shield
    shield: Annotated[np.ndarray, LogField("int64", "shield")]  # the rule that changed it (0: none)
    guard: Annotated[np.ndarray, LogField("int64", "", "guard")]  # the shield's running counts
    # The probability with which the behaviour policy chose the logged action (exploring
    # policies only: the records show it when the model explores; 1.0 for a rule).
    propensity: Annotated[np.ndarray, LogField("float64", "propensity", "", 1.0)]


def log_fields() -> dict[str, LogField]:
    """Each :class:`SetLog` field's declaration, in field order."""
    hints = typing.get_type_hints(SetLog, include_extras=True)
    return {name: hints[name].__metadata__[0] for name in SetLog._fields}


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


class Episode(NamedTuple):
    """What a kernel driver knows of a session once it starts (``episode_start``)."""

    sd: float  # the baseline noise
    carried: int  # the state digit carried from the last session (0: none)
    policy_rng: np.uint64  # STREAM_POLICY generator
    perception_rng: np.uint64  # STREAM_PERCEPTION generator
    pain: Any  # (STREAM_PAIN generator, chance of a pain mentioned, of a strong one)
    rom_rng: np.uint64  # STREAM_ROM generator (the robot's ROM measurement error)
    explore_rng: np.uint64  # STREAM_EXPLORE generator
    anchors: Any  # the patient's kernels.model.Anchors
    tolerance: int  # the patient's tolerance code


class SetInput(NamedTuple):
    """What the robot instructs for a set, and what a role-played patient says happened."""

    action_index: int  # -1 when the instruction was typed in
    instructed: int
    action: float  # fraction of the goal
    achieved: int  # < 0: from Eq. 1
    pe: float  # NaN: from the patient model
    confirmed: int  # 1: a person confirmed this instruction outside the safety limits
    perceived: int  # 1: achieved and pe are the robot's own count and heard score (live)
    pain: int  # the pain heard in the answer (kernels.pain code); -1: none told (live:
    # none read; otherwise the patient model's)
    rom: float  # the ROM measured, degrees; NaN: none told (live: none sent; otherwise the
    # patient model's)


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
    rom: float = math.nan  # the set's true range of motion, degrees (NaN: no ROM model)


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

"""The compiled, numbers-only form of a session, cohort, reward, state and action set.

Each is a NamedTuple of int64/float64 arrays and scalars so it can be handed to numba
kernels as is (``physio_dsl.kernels.buffers.KernelModel`` bundles them). Names become
integer codes in :mod:`physio_dsl.compile.tables` and nowhere else.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = [
    "SessionArrays",
    "CohortArrays",
    "RewardArrays",
    "StateArrays",
    "HypothesisArrays",
    "NO_HYPOTHESES",
    "PerceptionArrays",
    "PERFECT_PERCEPTION",
    "SafetyArrays",
    "NO_SAFETY",
    "PAIN_ACTIONS",
    "PAIN_NEVER",
    "CURVE",
    "DROP",
    "POLICY_CODES",
]

from .tables import CURVE, DROP, POLICY_CODES


class SessionArrays(NamedTuple):
    """The session structure, one entry per set in session order."""

    n_sets: int
    goal: np.ndarray  # int64[S] goal reps
    pct_of_goal: np.ndarray  # float64[S] 100 / goal: achieved reps x this = % of goal
    phase: np.ndarray  # int64[S] 0 or 1
    mode: np.ndarray  # int64[S] code in MODES
    exercise: np.ndarray  # int64[S] code in the plan's exercise_codes()
    block: np.ndarray  # int64[S] block index 0..n_blocks-1
    set_in_block: np.ndarray  # int64[S]
    ask_pe: np.ndarray  # int64[S] 1 where the robot asks for exertion after the set
    n_blocks: int
    sets_per_block: int


class CohortArrays(NamedTuple):
    """Patients (P) and performance patterns (K) an episode can be drawn from."""

    tolerance: np.ndarray  # int64[P] code in TOLERANCES
    pe_under1: np.ndarray  # float64[P]
    pe_over1: np.ndarray
    pe_saturation: np.ndarray  # float64[P] rep difference reaching the extreme
    pe_optimal: np.ndarray
    pe_min: np.ndarray
    pe_max: np.ndarray
    noise_sd: np.ndarray  # float64[P]
    pattern_kind: np.ndarray  # int64[K] CURVE or DROP
    n_knots: np.ndarray  # int64[K]
    knot_set: np.ndarray  # float64[K, M] 1-based set of each knot
    knot_low: np.ndarray  # float64[K, M] range the knot's multiplier is drawn from
    knot_high: np.ndarray
    drop_low: np.ndarray  # int64[K] range the drop set is drawn from (DROP only; 1-based)
    drop_high: np.ndarray  # 0 for CURVE patterns: the kernels tell a drop pattern by it
    pain_mentioned: np.ndarray  # float64[P] chance an answer mentions a pain (0: never)
    pain_strong: np.ndarray  # float64[P] chance an answer reports a strong pain
    rom_full: np.ndarray  # float64[P] ROM without over-exertion, degrees (NaN: no ROM model)
    rom_onset: np.ndarray  # float64[P] true PE above which ROM falls
    rom_per_pe: np.ndarray  # float64[P] fraction of rom_full lost per PE point above onset
    rom_sd: np.ndarray  # float64[P] the robot's ROM measurement error, degrees


class RewardArrays(NamedTuple):
    """The numbers of a reward; its formula is generated code (:mod:`..compile.codegen`)."""

    params: np.ndarray  # float64[P] weights, powers, targets, band bounds and alphas
    clip_low: float
    clip_high: float
    n_terms: int


class HypothesisArrays(NamedTuple):
    """Belief hypotheses (H): pattern, knot values, drop set (1-based; 0 for curves), prior.

    Built by :func:`physio_dsl.compile.hypotheses.enumerate_hypotheses`.
    """

    pattern: np.ndarray  # int64[H]
    values: np.ndarray  # float64[H, M] knot multipliers (DROP: before, after)
    drop_at: np.ndarray  # int64[H]
    log_prior: np.ndarray  # float64[H]


NO_HYPOTHESES = HypothesisArrays(
    pattern=np.zeros(0, dtype=np.int64),
    values=np.zeros((0, 1), dtype=np.float64),
    drop_at=np.zeros(0, dtype=np.int64),
    log_prior=np.zeros(0, dtype=np.float64),
)


class StateArrays(NamedTuple):
    """State features (F), their cardinalities and mixed-radix strides.

    Features that do not depend on what happened (set, tolerance, phase, exercise, block,
    set within block) are summed into ``static_code[tolerance, set]`` once, at compile
    time; the kernels add the history features (``*_stride`` is 0 when a feature is absent).
    ``belief_*`` and ``hypotheses`` are the ``belief_capacity`` feature's; ``carried_*`` the
    ``last_session_pe`` feature's (the band of the mean PE carried from the last session);
    ``rom_*`` the ``last_rom_band`` feature's (the band of the last ROM measured).
    """

    kind: np.ndarray  # int64[F]
    card: np.ndarray  # int64[F]
    stride: np.ndarray  # int64[F]
    n_states: int
    static_code: np.ndarray  # int64[3, S]
    avg_stride: int
    pe_stride: int
    capped_stride: int
    avg_window: int
    avg_low: float
    avg_bin: float
    avg_n_bins: int
    avg_start: float
    pe_edges: np.ndarray  # float64[E]
    belief_stride: int
    belief_low: float
    belief_bin: float
    belief_n_bins: int
    hypotheses: HypothesisArrays  # the belief_capacity feature's (none: H = 0)
    carried_stride: int
    carried_edges: np.ndarray  # float64[E] last_session_pe band edges
    rom_stride: int  # the last_rom_band feature's (0: absent)
    rom_edges: np.ndarray  # float64[E] its band edges, degrees


class PerceptionArrays(NamedTuple):
    """The robot's declared perception error as scalars; all zeros is perfect perception."""

    miss_rate: float  # each achieved rep missed by the counter with this probability
    extra_rate: float  # probability of one spurious extra count per set
    pe_bias: float  # added to the true PE
    pe_sd: float  # Gaussian spread added to the true PE
    pe_round: int  # 1: the reported PE is rounded half up to a whole number
    unrecognised_rate: float  # probability that an answer gives no score


PERFECT_PERCEPTION = PerceptionArrays(0.0, 0.0, 0.0, 0.0, 0, 0.0)


class SafetyArrays(NamedTuple):
    """A plan's safety limits as scalars (``physio_dsl.schema.safety``); ``enabled`` 0: none.

    A limit that is not declared holds a value that never binds (-1 for the changes,
    +inf for exertion thresholds, 0 for counts).
    """

    enabled: int
    min_reps: int  # 1 when not declared (no set is instructed fewer than 1 rep)
    min_declared: int  # 1: clamping up to min_reps is logged as the min_reps rule
    max_reps: int
    inc_reps: int  # -1: none
    inc_frac: float  # -1: none
    dec_reps: int
    dec_frac: float
    high_pe: float  # stop_if_pe_at_least; inf: none
    high_pe_ends_block: int  # 1: end_block, 0: rest
    ease_frac: float  # below_percent / 100
    ease_sets: int  # 0: none
    stop_pe: float  # max_sets_at_high_pe.pe_at_least
    stop_sets: int  # 0: none
    pain_at: int  # stop_if_pain as a pain code (1 mentioned, 2 strong); PAIN_NEVER: none
    pain_action: int  # on_pain, an index in PAIN_ACTIONS


# What stop_if_pain does, by its kernel code; and a pain code no answer reaches.
PAIN_ACTIONS: tuple[str, ...] = ("stop", "end_block", "rest")
PAIN_NEVER = 3

NO_SAFETY = SafetyArrays(
    0, 1, 0, 1_000_000, -1, -1.0, -1, -1.0, np.inf, 0, 0.0, 0, np.inf, 0, PAIN_NEVER, 0
)

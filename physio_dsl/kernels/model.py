"""The paper's patient behaviour model as scalar numba functions: numbers in, numbers out.

The reward is not here: it is what a plan declares, so :mod:`physio_dsl.compile.codegen`
writes it as numba source per model. One set is played by ``play_set`` in
:mod:`physio_dsl.kernels.session_template`, the only place these pieces are put together.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from .rng import next_normal_pair, next_uniform

__all__ = [
    "ROUND_EPS",
    "round_half_up",
    "instructed_reps",
    "multiplier",
    "day_multiplier",
    "sample_baselines",
    "achieved_reps",
    "Anchors",
    "patient_anchors",
    "pe_score",
]

# Half-up rounding tolerant to binary representation error: 5 x (1 - 0.3) is
# 3.4999999999999996 in floating point but 3.5 on paper, and must round to 4.
ROUND_EPS = 1e-9


@njit(cache=True, inline="always", error_model="numpy")
def round_half_up(x: float) -> float:
    """Round to the nearest integer, halves upwards."""
    return np.floor(x + 0.5 + ROUND_EPS)


@njit(cache=True, inline="always", error_model="numpy")
def instructed_reps(goal: int, action: float) -> int:
    """Reps the robot instructs: max(1, round_half_up(goal x (1 + action)))."""
    return max(1, int(round_half_up(goal * (1.0 + action))))


@njit(cache=True, inline="always", error_model="numpy")
def multiplier(
    n_knots: int, knot_set: np.ndarray, k: int, knot_value: np.ndarray, s: float
) -> float:
    """Piecewise-linear multiplier of pattern ``k`` at 1-based set ``s``; flat outside the knots.

    ``knot_set`` is [patterns, knots] (indexed here, not sliced: a view per set costs
    reference counting).
    """
    if n_knots == 1 or s <= knot_set[k, 0]:
        return knot_value[0]
    if s >= knot_set[k, n_knots - 1]:
        return knot_value[n_knots - 1]
    for j in range(n_knots - 1):
        x0 = knot_set[k, j]
        x1 = knot_set[k, j + 1]
        if x0 <= s < x1:
            return knot_value[j] + (knot_value[j + 1] - knot_value[j]) * (s - x0) / (x1 - x0)
    return knot_value[n_knots - 1]  # pragma: no cover


@njit(cache=True, inline="always", error_model="numpy")
def day_multiplier(
    n_knots: int,
    knot_set: np.ndarray,
    k: int,
    is_drop: bool,
    drop_at: int,
    knot_value: np.ndarray,
    s: int,
) -> float:
    """Pattern ``k``'s multiplier at 0-based set ``s`` for drawn knot values and drop set.

    Takes the cohort's arrays, not the cohort: an inlined call taking a tuple of arrays
    costs reference counting on each of them per set (3x slower batch sessions).
    """
    if is_drop:
        return knot_value[0] if s + 1 < drop_at else knot_value[1]
    return multiplier(n_knots, knot_set, k, knot_value, float(s + 1))


@njit(cache=True, inline="always", error_model="numpy")
def sample_baselines(
    cohort,
    k: int,
    noise_sd: float,
    goal: np.ndarray,
    state: np.uint64,
    values: np.ndarray,
    out_baseline: np.ndarray,
    out_multiplier: np.ndarray,
    capacity: float = 1.0,
) -> np.uint64:
    """Draw one session's baseline reps for pattern ``k`` into ``out_baseline``.

    ``capacity`` scales the day's multiplier (a course's fatigue and progress across
    sessions; 1.0 in a single session, where it changes nothing: x 1.0 is exact).

    Draw order (mirrored by the pure-Python twin): one uniform per knot value, one uniform
    for the drop set (drop patterns only), then one normal per set.
    """
    state = np.uint64(state)  # a Python int from the caller would be typed int64
    n = cohort.n_knots[k]
    for j in range(n):
        state, u = next_uniform(state)
        lo = cohort.knot_low[k, j]
        values[j] = lo + (cohort.knot_high[k, j] - lo) * u
    drop_at = 0
    # A drop pattern is the one kind with a drop set (1-based, so never 0).
    is_drop = cohort.drop_high[k] > 0
    if is_drop:
        state, u = next_uniform(state)
        lo = cohort.drop_low[k]
        span = cohort.drop_high[k] - lo + 1
        drop_at = lo + min(int(u * span), span - 1)
    n_sets = goal.shape[0]
    z_next = 0.0
    for s in range(n_sets):
        m = day_multiplier(n, cohort.knot_set, k, is_drop, drop_at, values, s)
        # The polar method yields normals in pairs: sets 2i and 2i+1 share one pair.
        if s % 2 == 0:
            state, z, z_next = next_normal_pair(state)
        else:
            z = z_next
        m = m * capacity
        out_multiplier[s] = m
        out_baseline[s] = max(0.0, round_half_up(goal[s] * m + noise_sd * z))
    return state


@njit(cache=True, inline="always", error_model="numpy")
def achieved_reps(instructed: int, baseline: int) -> int:
    """Paper Eq. 1: 1 if baseline < 1; baseline if instructed >= baseline; else instructed."""
    if baseline < 1:
        return 1
    if instructed >= baseline:
        return baseline
    return instructed


class Anchors(NamedTuple):
    """A patient's perceived-exertion anchors (Borg CR10), and how their range of motion
    falls with it (``kernels.rom.true_rom``; NaN ``rom_full``: no ROM model)."""

    under1: float  # PE one rep under the baseline
    over1: float  # PE one rep over the baseline
    saturation: float  # rep difference at which PE reaches its extreme
    optimal: float  # PE at exactly the baseline
    low: float  # PE far under the baseline
    high: float  # PE far over the baseline
    rom_full: float = np.nan  # ROM without over-exertion, degrees
    rom_onset: float = 10.0  # true PE above which ROM falls
    rom_per_pe: float = 0.0  # fraction of rom_full lost per PE point above the onset
    rom_sd: float = 0.0  # the robot's ROM measurement error, degrees


@njit(cache=True, inline="always", error_model="numpy")
def patient_anchors(cohort, p: int) -> Anchors:
    """Patient ``p``'s anchors from the cohort arrays."""
    return Anchors(
        cohort.pe_under1[p],
        cohort.pe_over1[p],
        cohort.pe_saturation[p],
        cohort.pe_optimal[p],
        cohort.pe_min[p],
        cohort.pe_max[p],
        cohort.rom_full[p],
        cohort.rom_onset[p],
        cohort.rom_per_pe[p],
        cohort.rom_sd[p],
    )


@njit(cache=True, inline="always", error_model="numpy")
def pe_score(instructed: int, baseline: int, anchors: Anchors) -> float:
    """Perceived exertion (Borg CR10) from the rep difference and the patient's anchors.

    Over by ``d`` reps: ``over1 + (high - over1) * (d - 1) / (saturation - 1.0)``; under:
    ``under1 - (under1 - low) * (u - 1) / (saturation - 1.0)``. Both sides share one
    division and are then selected, not branched to: the rep difference is random, and a
    branch on it mispredicts often (same operations in the same order, so same values).
    """
    d = instructed - baseline
    over = d > 0
    u = d if over else -d
    span = anchors.high - anchors.over1 if over else anchors.under1 - anchors.low
    q = span * (u - 1) / (anchors.saturation - 1.0)
    above = anchors.over1 + q
    below = anchors.under1 - q
    inner = above if over else below
    extreme = anchors.high if over else anchors.low
    pe = extreme if u >= anchors.saturation else inner
    return anchors.optimal if d == 0 else pe

"""The paper's patient behaviour model and reward, as scalar numba functions.

All functions are pure: numbers in, numbers out. They are the single implementation of
the model used by simulation, training, the gymnasium environment and the TUI.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..compile.arrays import DROP, TERM_EXPRESSION, TERM_PE_DEVIATION, TERM_REPS_RATIO
from .expression import eval_program
from .rng import next_normal_pair, next_uniform

__all__ = [
    "ROUND_EPS",
    "round_half_up",
    "instructed_reps",
    "multiplier",
    "sample_baselines",
    "achieved_reps",
    "pe_score",
    "alpha_for",
    "reward_value",
    "set_reward",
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
def multiplier(n_knots: int, knot_set: np.ndarray, knot_value: np.ndarray, s: float) -> float:
    """Piecewise-linear multiplier at 1-based set ``s``; flat outside the knots."""
    if n_knots == 1 or s <= knot_set[0]:
        return knot_value[0]
    if s >= knot_set[n_knots - 1]:
        return knot_value[n_knots - 1]
    for j in range(n_knots - 1):
        x0 = knot_set[j]
        x1 = knot_set[j + 1]
        if x0 <= s < x1:
            return knot_value[j] + (knot_value[j + 1] - knot_value[j]) * (s - x0) / (x1 - x0)
    return knot_value[n_knots - 1]  # pragma: no cover


@njit(cache=True, error_model="numpy")
def sample_baselines(
    cohort,
    k: int,
    noise_sd: float,
    goal: np.ndarray,
    state: np.uint64,
    values: np.ndarray,
    out_baseline: np.ndarray,
    out_multiplier: np.ndarray,
) -> np.uint64:
    """Draw one session's baseline reps for pattern ``k`` into ``out_baseline``.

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
    if cohort.pattern_kind[k] == DROP:
        state, u = next_uniform(state)
        lo = cohort.drop_low[k]
        span = cohort.drop_high[k] - lo + 1
        drop_at = lo + min(int(u * span), span - 1)
    n_sets = goal.shape[0]
    z_next = 0.0
    for s in range(n_sets):
        if cohort.pattern_kind[k] == DROP:
            m = values[0] if s + 1 < drop_at else values[1]
        else:
            m = multiplier(n, cohort.knot_set[k], values, float(s + 1))
        # The polar method yields normals in pairs: sets 2i and 2i+1 share one pair.
        if s % 2 == 0:
            state, z, z_next = next_normal_pair(state)
        else:
            z = z_next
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


@njit(cache=True, inline="always", error_model="numpy")
def pe_score(
    instructed: int,
    baseline: int,
    under1: float,
    over1: float,
    saturation: float,
    optimal: float,
    pe_min: float,
    pe_max: float,
) -> float:
    """Perceived exertion (Borg CR10) from the rep difference and the profile's anchors."""
    d = instructed - baseline
    if d == 0:
        return optimal
    if d > 0:
        if d >= saturation:
            return pe_max
        return over1 + (pe_max - over1) * (d - 1) / (saturation - 1.0)
    u = -d
    if u >= saturation:
        return pe_min
    return under1 - (under1 - pe_min) * (u - 1) / (saturation - 1.0)


@njit(cache=True, inline="always", error_model="numpy")
def alpha_for(bands: np.ndarray, t: int, n_bands: int, pe: float) -> float:
    """The banded steepness of PE-deviation term ``t`` at ``pe``."""
    for b in range(n_bands):
        upper = bands[t, b, 0]
        if bands[t, b, 1] == 1.0:
            if pe <= upper:
                return bands[t, b, 2]
        elif pe < upper:
            return bands[t, b, 2]
    return bands[t, n_bands - 1, 2]


# The kernels pass the reward's arrays one by one: handing a NamedTuple of arrays to a
# function costs tens of nanoseconds per call in reference counting, more than the maths.
@njit(cache=True, inline="always", error_model="numpy")
def reward_value(
    terms: np.ndarray,
    bands: np.ndarray,
    prog_len: np.ndarray,
    prog_op: np.ndarray,
    prog_arg: np.ndarray,
    clip_low: float,
    clip_high: float,
    achieved: int,
    baseline: int,
    instructed: int,
    goal: int,
    pe: float,
    action: float,
    set_number: int,
    n_sets: int,
    optimal_pe: float,
    variables: np.ndarray,
    stack: np.ndarray,
    terms_out: np.ndarray,
) -> float:
    """The clipped weighted sum of the reward terms; each raw term goes to ``terms_out``."""
    total = 0.0
    for t in range(terms.shape[0]):
        kind = int(terms[t, 0])
        if kind == TERM_REPS_RATIO:
            ratio = achieved / max(baseline, 1)
            power = terms[t, 2]
            value = ratio * ratio if power == 2.0 else ratio**power
        elif kind == TERM_PE_DEVIATION:
            dev = pe - terms[t, 3]
            value = 1.0 - dev * dev / alpha_for(bands, t, int(terms[t, 4]), pe)
        elif kind == TERM_EXPRESSION:
            variables[0] = achieved
            variables[1] = baseline
            variables[2] = instructed
            variables[3] = goal
            variables[4] = pe
            variables[5] = action
            variables[6] = set_number
            variables[7] = n_sets
            variables[8] = optimal_pe
            value = eval_program(prog_op[t], prog_arg[t], prog_len[t], variables, stack)
        else:
            value = 0.0
        terms_out[t] = value
        total += terms[t, 1] * value
    return min(max(total, clip_low), clip_high)


@njit(cache=True, error_model="numpy")
def set_reward(
    reward,
    achieved: int,
    baseline: int,
    instructed: int,
    goal: int,
    pe: float,
    action: float,
    set_number: int,
    n_sets: int,
    optimal_pe: float,
    variables: np.ndarray,
    stack: np.ndarray,
    terms_out: np.ndarray,
) -> float:
    """:func:`reward_value` for callers holding a RewardArrays (Python, per set)."""
    return reward_value(
        reward.terms,
        reward.bands,
        reward.prog_len,
        reward.prog_op,
        reward.prog_arg,
        reward.clip_low,
        reward.clip_high,
        achieved,
        baseline,
        instructed,
        goal,
        pe,
        action,
        set_number,
        n_sets,
        optimal_pe,
        variables,
        stack,
        terms_out,
    )

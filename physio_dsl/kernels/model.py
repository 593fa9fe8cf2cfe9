"""The paper's patient behaviour model and reward, as scalar numba functions.

All functions are pure: numbers in, numbers out. They are the single implementation of
the model used by simulation, training, the gymnasium environment and the TUI.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..compile.arrays import DROP, TERM_EXPRESSION, TERM_PE_DEVIATION, TERM_REPS_RATIO
from .expression import eval_program
from .rng import next_normal, next_uniform

__all__ = [
    "ROUND_EPS",
    "round_half_up",
    "instructed_reps",
    "multiplier",
    "sample_baselines",
    "achieved_reps",
    "pe_score",
    "alpha_for",
    "set_reward",
]

# Half-up rounding tolerant to binary representation error: 5 x (1 - 0.3) is
# 3.4999999999999996 in floating point but 3.5 on paper, and must round to 4.
ROUND_EPS = 1e-9


@njit(cache=True, inline="always")
def round_half_up(x: float) -> float:
    """Round to the nearest integer, halves upwards."""
    return np.floor(x + 0.5 + ROUND_EPS)


@njit(cache=True, inline="always")
def instructed_reps(goal: int, action: float) -> int:
    """Reps the robot instructs: max(1, round_half_up(goal x (1 + action)))."""
    return max(1, int(round_half_up(goal * (1.0 + action))))


@njit(cache=True, inline="always")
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


@njit(cache=True)
def sample_baselines(
    cohort, k: int, noise_sd: float, goal: np.ndarray, state: np.uint64, values: np.ndarray,
    out_baseline: np.ndarray, out_multiplier: np.ndarray,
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
    for s in range(n_sets):
        if cohort.pattern_kind[k] == DROP:
            m = values[0] if s + 1 < drop_at else values[1]
        else:
            m = multiplier(n, cohort.knot_set[k], values, float(s + 1))
        state, z = next_normal(state)
        out_multiplier[s] = m
        out_baseline[s] = max(0.0, round_half_up(goal[s] * m + noise_sd * z))
    return state


@njit(cache=True, inline="always")
def achieved_reps(instructed: int, baseline: int) -> int:
    """Paper Eq. 1: 1 if baseline < 1; baseline if instructed >= baseline; else instructed."""
    if baseline < 1:
        return 1
    if instructed >= baseline:
        return baseline
    return instructed


@njit(cache=True, inline="always")
def pe_score(
    instructed: int, baseline: int, under1: float, over1: float, saturation: float,
    optimal: float, pe_min: float, pe_max: float,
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


@njit(cache=True, inline="always")
def alpha_for(reward, t: int, pe: float) -> float:
    """The banded steepness of PE-deviation term ``t`` at ``pe``."""
    for b in range(reward.n_bands[t]):
        upper = reward.band_upper[t, b]
        if reward.band_inclusive[t, b] == 1:
            if pe <= upper:
                return reward.band_alpha[t, b]
        elif pe < upper:
            return reward.band_alpha[t, b]
    return reward.band_alpha[t, reward.n_bands[t] - 1]


@njit(cache=True)
def set_reward(
    reward, achieved: int, baseline: int, instructed: int, goal: int, pe: float,
    action: float, set_number: int, n_sets: int, optimal_pe: float,
    variables: np.ndarray, stack: np.ndarray, terms_out: np.ndarray,
) -> float:
    """The clipped weighted sum of the reward terms; each raw term goes to ``terms_out``."""
    total = 0.0
    for t in range(reward.kind.shape[0]):
        kind = reward.kind[t]
        if kind == TERM_REPS_RATIO:
            value = (achieved / max(baseline, 1)) ** reward.power[t]
        elif kind == TERM_PE_DEVIATION:
            dev = pe - reward.target[t]
            value = 1.0 - dev * dev / alpha_for(reward, t, pe)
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
            value = eval_program(
                reward.prog_op[t], reward.prog_arg[t], reward.prog_len[t], variables, stack
            )
        else:
            value = 0.0
        terms_out[t] = value
        total += reward.weight[t] * value
    return min(max(total, reward.clip_low), reward.clip_high)

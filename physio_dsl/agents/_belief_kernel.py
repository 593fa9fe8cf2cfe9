"""numba kernel of the belief policy: posterior over hypotheses, predictive, expected reward.

A hypothesis fixes a pattern's multiplier for every set (one grid point per range-valued
knot, one drop set); given it, each set's baseline is ``max(0, round_half_up(mu + sd z))``
with independent standard normal ``z``, so sets are independent and the likelihood of an
observation is the probability that the baseline fell in the interval of baselines that
would have produced what was seen.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..kernels.model import achieved_reps, instructed_reps, pe_score, set_reward

__all__ = ["baseline_cdf", "consistent_interval", "belief_action_values"]

_SQRT2 = math.sqrt(2.0)
_PE_TOL = 1e-9
_LOG_FLOOR = 1e-300  # an observation no hypothesis explains is then ignored, not fatal


@njit(cache=True, inline="always")
def baseline_cdf(edge: float, mu: float, sd: float) -> float:
    """P(mu + sd z < edge): the rounding edge ``j + 0.5`` gives P(baseline <= j)."""
    if sd <= 0.0:
        return 1.0 if mu < edge else 0.0
    return 0.5 * math.erfc(-(edge - mu) / (sd * _SQRT2))


@njit(cache=True)
def consistent_interval(
    instructed: int,
    achieved: int,
    asked: bool,
    pe: float,
    jmax: int,
    under1: float,
    over1: float,
    saturation: float,
    optimal: float,
    pe_min: float,
    pe_max: float,
) -> tuple[int, int]:
    """(lo, hi) of the baselines that give these achieved reps (and PE, when asked).

    ``hi == jmax`` stands for "jmax or more" (a censored set: achieved == instructed). Both
    constraints are intervals (Eq. 1; PE is monotone in the rep difference), so their
    intersection is one too. Returns (1, 0) when nothing fits.
    """
    lo = jmax + 1
    hi = -1
    for j in range(jmax + 1):
        if achieved_reps(instructed, j) != achieved:
            continue
        if asked:
            score = pe_score(instructed, j, under1, over1, saturation, optimal, pe_min, pe_max)
            if abs(score - pe) > _PE_TOL:
                continue
        lo = min(lo, j)
        hi = max(hi, j)
    if hi < 0:
        return 1, 0
    return lo, hi


@njit(cache=True)
def belief_action_values(
    mu: np.ndarray,
    log_prior: np.ndarray,
    sd: float,
    t: int,
    goal: np.ndarray,
    instructed: np.ndarray,
    achieved: np.ndarray,
    pe: np.ndarray,
    asked: np.ndarray,
    under1: float,
    over1: float,
    saturation: float,
    optimal: float,
    pe_min: float,
    pe_max: float,
    reward,
    actions: np.ndarray,
    n_sets: int,
    jmax: int,
    variables: np.ndarray,
    stack: np.ndarray,
    terms: np.ndarray,
    out_posterior: np.ndarray,
    out_values: np.ndarray,
) -> None:
    """Expected reward of each action at set ``t`` under the posterior from sets ``< t``.

    ``mu[h, s]`` is goal x multiplier of hypothesis ``h`` at set ``s``; ``out_posterior``
    gets the normalised posterior over hypotheses.
    """
    n_h = mu.shape[0]
    logw = log_prior.copy()
    for s in range(t):
        lo, hi = consistent_interval(
            instructed[s],
            achieved[s],
            asked[s] == 1,
            pe[s],
            jmax,
            under1,
            over1,
            saturation,
            optimal,
            pe_min,
            pe_max,
        )
        if hi < lo:
            continue
        for h in range(n_h):
            upper = 1.0 if hi >= jmax else baseline_cdf(hi + 0.5, mu[h, s], sd)
            lower = 0.0 if lo <= 0 else baseline_cdf(lo - 0.5, mu[h, s], sd)
            logw[h] += math.log(max(upper - lower, _LOG_FLOOR))
    top = logw.max()
    total = 0.0
    for h in range(n_h):
        out_posterior[h] = math.exp(logw[h] - top)
        total += out_posterior[h]
    for h in range(n_h):
        out_posterior[h] /= total
    # Posterior predictive of this set's baseline, j = 0..jmax (jmax: "or more").
    pred = np.zeros(jmax + 1, dtype=np.float64)
    for h in range(n_h):
        w = out_posterior[h]
        if w < 1e-15:
            continue
        prev = 0.0
        for j in range(jmax):
            cdf = baseline_cdf(j + 0.5, mu[h, t], sd)
            pred[j] += w * (cdf - prev)
            prev = cdf
        pred[jmax] += w * (1.0 - prev)
    g = goal[t]
    for a in range(actions.shape[0]):
        ins = instructed_reps(g, actions[a])
        value = 0.0
        for j in range(jmax + 1):
            if pred[j] < 1e-15:
                continue
            ach = achieved_reps(ins, j)
            score = pe_score(ins, j, under1, over1, saturation, optimal, pe_min, pe_max)
            value += pred[j] * set_reward(
                reward,
                ach,
                j,
                ins,
                g,
                score,
                actions[a],
                t + 1,
                n_sets,
                optimal,
                variables,
                stack,
                terms,
            )
        out_values[a] = value

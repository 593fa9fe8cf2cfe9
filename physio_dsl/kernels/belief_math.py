"""numba kernel of the belief policy: posterior over hypotheses, predictive, expected reward.

A hypothesis fixes a pattern's multiplier for every set (one grid point per range-valued
knot, one drop set); given it, each set's baseline is ``max(0, round_half_up(mu + sd z))``
with independent standard normal ``z``, so sets are independent and the likelihood of an
observation is the probability that the baseline fell in the interval of baselines that
would have produced what was seen. When the robot's perception is noisy (declared rep
miscounts or exertion-score error) a set's likelihood is instead the sum over baselines of
P(baseline) x P(what was counted and heard | what that baseline would have produced).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..kernels.model import achieved_reps, instructed_reps, pe_score, set_reward

__all__ = [
    "baseline_cdf",
    "consistent_interval",
    "binomial_pmf",
    "counted_likelihood",
    "heard_likelihood",
    "belief_action_values",
]

_SQRT2 = math.sqrt(2.0)
_SQRT_2PI = math.sqrt(2.0 * math.pi)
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


@njit(cache=True, inline="always")
def binomial_pmf(k: int, n: int, q: float) -> float:
    """P(k successes of n independent trials with success probability q)."""
    if k < 0 or k > n:
        return 0.0
    if q >= 1.0:
        return 1.0 if k == n else 0.0
    if q <= 0.0:
        return 1.0 if k == 0 else 0.0
    log_c = math.lgamma(n + 1.0) - math.lgamma(k + 1.0) - math.lgamma(n - k + 1.0)
    return math.exp(log_c + k * math.log(q) + (n - k) * math.log(1.0 - q))


@njit(cache=True, inline="always")
def counted_likelihood(observed: int, achieved: int, miss_rate: float, extra_rate: float) -> float:
    """P(the counter reports ``observed`` | ``achieved`` reps done)."""
    keep = 1.0 - miss_rate
    value = (1.0 - extra_rate) * binomial_pmf(observed, achieved, keep)
    if extra_rate > 0.0:
        value += extra_rate * binomial_pmf(observed - 1, achieved, keep)
    return value


@njit(cache=True, inline="always")
def heard_likelihood(heard: float, pe: float, bias: float, sd: float, round_flag: int) -> float:
    """P(the interpreter reports ``heard`` | true ``pe``) (a density for unrounded scores).

    Mirrors :func:`physio_dsl.kernels.sensing.report_pe`: ``clip(round(pe + bias + sd z),
    0, 10)``; the end points of the scale collect everything beyond them.
    """
    mean = pe + bias
    if sd <= 0.0:
        x = math.floor(mean + 0.5 + 1e-9) if round_flag == 1 else mean
        x = min(max(x, 0.0), 10.0)
        return 1.0 if abs(x - heard) <= _PE_TOL else 0.0
    if round_flag == 1:
        upper = 1.0 if heard >= 10.0 else baseline_cdf(heard + 0.5, mean, sd)
        lower = 0.0 if heard <= 0.0 else baseline_cdf(heard - 0.5, mean, sd)
        return upper - lower
    if heard <= 0.0:
        return baseline_cdf(0.0, mean, sd)
    if heard >= 10.0:
        return 1.0 - baseline_cdf(10.0, mean, sd)
    z = (heard - mean) / sd
    return math.exp(-0.5 * z * z) / (sd * _SQRT_2PI)


@njit(cache=True)
def belief_action_values(
    mu: np.ndarray,
    log_prior: np.ndarray,
    sd: float,
    t: int,
    goal: np.ndarray,
    instructed: np.ndarray,
    observed: np.ndarray,
    reported: np.ndarray,
    perception,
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

    ``mu[h, s]`` is goal x multiplier of hypothesis ``h`` at set ``s``; ``observed`` and
    ``reported`` are what the robot counted and heard (NaN: no score heard), through the
    ``perception`` error; ``out_posterior`` gets the normalised posterior over hypotheses.
    """
    n_h = mu.shape[0]
    logw = log_prior.copy()
    miss_rate = perception.miss_rate
    extra_rate = perception.extra_rate
    bias = perception.pe_bias
    pe_sd = perception.pe_sd
    round_flag = perception.pe_round
    exact = miss_rate == 0.0 and extra_rate == 0.0 and bias == 0.0 and pe_sd == 0.0
    exact = exact and round_flag == 0
    like = np.empty(jmax + 1, dtype=np.float64)
    for s in range(t):
        heard = not np.isnan(reported[s])
        if exact:
            # Perfect perception: the consistent baselines form one interval.
            lo, hi = consistent_interval(
                instructed[s],
                observed[s],
                heard,
                reported[s],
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
            continue
        for j in range(jmax + 1):
            ins = instructed[s]
            like[j] = counted_likelihood(observed[s], achieved_reps(ins, j), miss_rate, extra_rate)
            if heard and like[j] > 0.0:
                score = pe_score(ins, j, under1, over1, saturation, optimal, pe_min, pe_max)
                like[j] *= heard_likelihood(reported[s], score, bias, pe_sd, round_flag)
        for h in range(n_h):
            total = 0.0
            prev = 0.0
            for j in range(jmax):
                cdf = baseline_cdf(j + 0.5, mu[h, s], sd)
                total += (cdf - prev) * like[j]
                prev = cdf
            total += (1.0 - prev) * like[jmax]
            logw[h] += math.log(max(total, _LOG_FLOOR))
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

"""The belief policy's likelihoods: how probable what the robot saw is under each baseline.

A hypothesis fixes a pattern's multiplier for every set (one grid point per range-valued
knot, one drop set); given it, each set's baseline is ``max(0, round_half_up(mu + sd z))``
with independent standard normal ``z``, so sets are independent and the likelihood of an
observation is the probability that the baseline fell in the interval of baselines that
would have produced what was seen. When the robot's perception is noisy (declared rep
miscounts or exertion-score error) a set's likelihood is instead the sum over baselines of
P(baseline) x P(what was counted and heard | what that baseline would have produced).
:func:`observe_set` adds one set's log-likelihood to every hypothesis' weight. One
session's posterior (:func:`belief_scratch`, :func:`belief_start`, :func:`belief_observe`)
is shared by the belief policy (``belief_values`` in
:mod:`physio_dsl.kernels.session_template`, which scores the actions with the model's own
set step) and the ``belief_capacity`` state feature (:func:`posterior_mean`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .jit_options import NO_CFUNC
from .model import Anchors, achieved_reps, day_multiplier, pe_score

__all__ = [
    "baseline_cdf",
    "consistent_interval",
    "binomial_pmf",
    "counted_likelihood",
    "heard_likelihood",
    "hypothesis_means",
    "baseline_cap",
    "observe_set",
    "posterior_mean",
    "belief_scratch",
    "belief_start",
    "belief_observe",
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


@njit(cache=True, **NO_CFUNC)
def consistent_interval(
    instructed: int,
    achieved: int,
    asked: bool,
    pe: float,
    jmax: int,
    anchors: Anchors,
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
            score = pe_score(instructed, j, anchors)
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


@njit(cache=True, error_model="numpy", **NO_CFUNC)
def hypothesis_means(cohort, goal: np.ndarray, hyp, mu: np.ndarray) -> None:
    """``mu[h, s]``: goal x hypothesis ``h``'s multiplier at set ``s`` (a HypothesisArrays)."""
    for h in range(hyp.pattern.shape[0]):
        k = hyp.pattern[h]
        is_drop = cohort.drop_high[k] > 0
        for s in range(goal.shape[0]):
            m = day_multiplier(
                cohort.n_knots[k], cohort.knot_set, k, is_drop, hyp.drop_at[h], hyp.values[h], s
            )
            mu[h, s] = goal[s] * m


@njit(cache=True, inline="always")
def baseline_cap(mu_max: float, sd: float, top_instructed: float, saturation: float) -> int:
    """The largest baseline tracked (``jmax``: it stands for "jmax or more").

    Eight noise sds above the highest mean, and at least the largest instruction plus the
    PE saturation, so a censored set ("at least the instruction") is representable.
    """
    return int(math.ceil(max(mu_max + 8.0 * sd, top_instructed) + saturation)) + 2


@njit(cache=True, inline="always", error_model="numpy")
def observe_set(
    perception,
    anchors: Anchors,
    mu: np.ndarray,
    sd: float,
    jmax: int,
    s: int,
    instructed: int,
    observed: int,
    reported: float,
    logw: np.ndarray,
    like: np.ndarray,
) -> None:
    """Add to ``logw[h]`` the log-probability of what the robot saw at set ``s``.

    ``observed`` reps counted and ``reported`` PE heard (NaN: none) after ``instructed``,
    through the declared perception error; ``like`` is scratch of at least jmax + 1.
    """
    n_h = mu.shape[0]
    heard = not np.isnan(reported)
    exact = perception.miss_rate == 0.0 and perception.extra_rate == 0.0
    exact = exact and perception.pe_bias == 0.0 and perception.pe_sd == 0.0
    exact = exact and perception.pe_round == 0
    if exact:
        # Perfect perception: the consistent baselines form one interval.
        lo, hi = consistent_interval(instructed, observed, heard, reported, jmax, anchors)
        if hi < lo:
            return
        for h in range(n_h):
            upper = 1.0 if hi >= jmax else baseline_cdf(hi + 0.5, mu[h, s], sd)
            lower = 0.0 if lo <= 0 else baseline_cdf(lo - 0.5, mu[h, s], sd)
            logw[h] += math.log(max(upper - lower, _LOG_FLOOR))
        return
    for j in range(jmax + 1):
        like[j] = counted_likelihood(
            observed, achieved_reps(instructed, j), perception.miss_rate, perception.extra_rate
        )
        if heard and like[j] > 0.0:
            score = pe_score(instructed, j, anchors)
            like[j] *= heard_likelihood(
                reported, score, perception.pe_bias, perception.pe_sd, perception.pe_round
            )
    for h in range(n_h):
        total = 0.0
        prev = 0.0
        for j in range(jmax):
            cdf = baseline_cdf(j + 0.5, mu[h, s], sd)
            total += (cdf - prev) * like[j]
            prev = cdf
            if prev == 1.0:  # every later term adds exactly 0.0: the same sum, sooner
                break
        total += (1.0 - prev) * like[jmax]
        logw[h] += math.log(max(total, _LOG_FLOOR))


@njit(cache=True, inline="always", error_model="numpy")
def posterior_mean(mu: np.ndarray, logw: np.ndarray, s: int) -> float:
    """The posterior mean of ``mu[:, s]`` under the (unnormalised) log weights."""
    top = -np.inf
    for h in range(logw.shape[0]):
        top = max(top, logw[h])
    weight = 0.0
    total = 0.0
    for h in range(logw.shape[0]):
        w = math.exp(logw[h] - top)
        weight += w
        total += w * mu[h, s]
    return total / weight


# --- one session's posterior: the belief policy's and the belief_capacity feature's ------


@njit(cache=True, inline="always", error_model="numpy")
def belief_scratch(model, hyp, sd_max: float, capacity_max: float):
    """(mu, mu_base, scale, logw, like, mu_max, top_instructed, log_prior) of hypotheses
    ``hyp`` (a ``HypothesisArrays``) on this model's session.

    ``mu[h, s]`` is hypothesis h's mean baseline at set s in the current session (its
    pattern's ``mu_base`` times the session's capacity scale, ``scale[0]``), ``logw`` the
    posterior log weights, ``like`` scratch for noisy perception sized for baseline noise
    up to ``sd_max`` and capacity scales up to ``capacity_max``; empty (H = 0) without
    hypotheses.
    """
    n_h = hyp.pattern.shape[0]
    goals = model.session.goal
    mu_base = np.empty((n_h, goals.shape[0]), dtype=np.float64)
    hypothesis_means(model.cohort, goals, hyp, mu_base)
    mu_max = mu_base.max() if n_h > 0 else 0.0
    top = float(goals.max()) * (1.0 + max(model.actions.max(), 0.0))
    saturation = model.cohort.pe_saturation.max()
    cap = max(capacity_max, 1.0)
    like = np.empty(baseline_cap(mu_max * cap, sd_max, top, saturation) + 1, dtype=np.float64)
    logw = hyp.log_prior.copy()
    return mu_base.copy(), mu_base, np.ones(1), logw, like, mu_max, top, hyp.log_prior


@njit(cache=True, inline="always", error_model="numpy")
def belief_start(model, p: int, sd: float, capacity: float, belief) -> int:
    """Reset the posterior to the prior for a session of patient ``p`` at capacity scale
    ``capacity`` (a course's; 1.0 otherwise), rescaling ``mu`` when the scale changed;
    return its ``jmax``."""
    mu, mu_base, scale, logw, _, mu_max, top, prior = belief
    for h in range(prior.shape[0]):
        logw[h] = prior[h]
    if scale[0] != capacity:  # outside a course never: every session is at 1.0
        for h in range(mu.shape[0]):
            for s in range(mu.shape[1]):
                mu[h, s] = mu_base[h, s] * capacity
        scale[0] = capacity
    return baseline_cap(mu_max * capacity, sd, top, model.cohort.pe_saturation[p])


@njit(cache=True, inline="always", error_model="numpy")
def belief_observe(model, anchors, s: int, log, sd: float, jmax: int, belief):
    """Add set ``s``'s counted reps and heard PE (from ``log``) to the posterior."""
    mu, _, _, logw, like, _, _, _ = belief
    observe_set(
        model.perception,
        anchors,
        mu,
        sd,
        jmax,
        s,
        log.instructed[s],
        log.observed[s],
        log.reported[s],
        logw,
        like,
    )

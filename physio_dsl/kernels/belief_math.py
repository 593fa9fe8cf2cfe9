"""The belief policy's likelihoods: how probable what the robot saw is under each baseline.

A hypothesis fixes a pattern's multiplier for every set (one grid point per range-valued
knot, one drop set); given it, each set's baseline is ``max(0, round_half_up(mu + sd z))``
with independent standard normal ``z``, so sets are independent and the likelihood of an
observation is the probability that the baseline fell in the interval of baselines that
would have produced what was seen. When the robot's perception is noisy (declared rep
miscounts or exertion-score error) a set's likelihood is instead the sum over baselines of
P(baseline) x P(what was counted and heard | what that baseline would have produced).
The posterior and the expected reward of each action are computed by ``belief_values`` in
:mod:`physio_dsl.kernels.session_template`, with the model's own set step.
"""

from __future__ import annotations

import math

from numba import njit

from .model import Anchors, achieved_reps, pe_score

__all__ = [
    "baseline_cdf",
    "consistent_interval",
    "binomial_pmf",
    "counted_likelihood",
    "heard_likelihood",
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

"""Which declared daily pattern explains a logged session best, by likelihood.

The model (docs/model.md): ``baseline_s = max(0, round_half_up(g_s m_s + sd z_s))`` with
``z_s ~ N(0, 1)``, and what a set shows of its baseline follows from Eq. 1 and the PE:

- fewer reps than instructed (``a < i``): the baseline was ``a`` (``a = 1``: 0 or 1,
  Eq. 1's one-rep case);
- all instructed reps and a PE below optimal (beyond the tolerance): the baseline was
  above the instruction (``b >= i + 1``; more reps than asked: ``b >= max(a, i + 1)``);
- all instructed reps and a PE at optimal (within the tolerance) or above: ``b = a``;
- all instructed reps and no PE heard: ``b >= a``.

So each set gives an interval ``[lo, hi]`` of baselines, and its likelihood under a curve
is ``P(lo - 0.5 <= g m + sd z < hi + 0.5)``. The fit does not use the PE anchors, so it
does not depend on the fitted profiles. A curve's ``{low, high}`` ranges and drop-set
ranges are its free parameters, fitted by maximum likelihood on a grid (then refined);
the curve chosen is the one with the lowest BIC (``-2 logL + k ln n``), which for curves
without free parameters is plain likelihood.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
from scipy.special import ndtr

from ..schema.pattern import (
    ConstantCurve,
    DropCurve,
    LinearCurve,
    PerformancePattern,
    PerSetCurve,
    PiecewiseCurve,
    Range,
    SetRange,
)
from .reading import Session

__all__ = ["PatternFit", "baseline_intervals", "fit_pattern", "multipliers"]

GRID = 41
REFINE = 21
MIN_SD = 0.05  # a noise of 0 is handled as this (likelihoods stay finite)


@dataclass(frozen=True)
class PatternFit:
    """The best parameters of one pattern for one session, and how well it fits."""

    pattern: str
    params: dict[str, float | int]
    loglik: float
    bic: float


@dataclass(frozen=True)
class _Param:
    name: str
    low: float
    high: float
    integer: bool


def _free(pattern: PerformancePattern) -> list[_Param]:
    out: list[_Param] = []

    def value(name: str, v: float | Range) -> None:
        if isinstance(v, Range) and v.high > v.low:
            out.append(_Param(name, v.low, v.high, False))

    c = pattern.curve
    if isinstance(c, ConstantCurve):
        value("value", c.value)
    elif isinstance(c, LinearCurve):
        value("start", c.start)
        value("end", c.end)
    elif isinstance(c, PiecewiseCurve):
        for i, k in enumerate(c.knots):
            value(f"knots.{i}.value", k.value)
    elif isinstance(c, DropCurve):
        value("before", c.before)
        value("after", c.after)
        if isinstance(c.at_set, SetRange) and c.at_set.high > c.at_set.low:
            out.append(_Param("at_set", c.at_set.low, c.at_set.high, True))
    return out


def _fixed(v: float | Range) -> float:
    return v.low if isinstance(v, Range) else float(v)


def multipliers(
    pattern: PerformancePattern, params: dict[str, float | int], n: int
) -> np.ndarray | None:
    """The curve's multiplier for sets 1..n with ``params``; None if it cannot cover n sets."""

    def get(name: str, v: float | Range) -> float:
        return float(params[name]) if name in params else _fixed(v)

    c = pattern.curve
    s = np.arange(1, n + 1, dtype=np.float64)
    if isinstance(c, ConstantCurve):
        return np.full(n, get("value", c.value))
    if isinstance(c, LinearCurve):
        start, end = get("start", c.start), get("end", c.end)
        if n == 1:
            return np.array([start])
        return start + (end - start) * (s - 1) / (n - 1)
    if isinstance(c, PiecewiseCurve):
        xs = np.array([k.set for k in c.knots], dtype=np.float64)
        ys = np.array([get(f"knots.{i}.value", k.value) for i, k in enumerate(c.knots)])
        return np.interp(s, xs, ys)
    if isinstance(c, PerSetCurve):
        if len(c.values) != n:
            return None
        return np.array(c.values, dtype=np.float64)
    assert isinstance(c, DropCurve)
    before, after = get("before", c.before), get("after", c.after)
    at = c.at_set
    drop = int(params["at_set"]) if "at_set" in params else (at if isinstance(at, int) else at.low)
    return np.where(s < drop, before, after)


def baseline_intervals(
    session: Session, optimal: float, tolerance: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Set numbers, goals and the [lo, hi] baselines each set allows (hi may be inf)."""
    idx, goal, lo, hi = [], [], [], []
    for r in session.sets:
        a, i = r.achieved, r.instructed
        if a < i:
            low, high = (0.0, 1.0) if a <= 1 else (float(a), float(a))
            if a == 0:
                low = high = 0.0
        elif r.pe is None:
            low, high = float(a), math.inf
        elif r.pe < optimal - tolerance:
            low, high = float(max(a, i + 1)), math.inf
        else:
            low = high = float(a)
        idx.append(r.set)
        goal.append(r.goal)
        lo.append(low)
        hi.append(high)
    return (
        np.array(idx, dtype=np.int64),
        np.array(goal, dtype=np.float64),
        np.array(lo),
        np.array(hi),
    )


def _interval_prob(lo: np.ndarray, hi: np.ndarray, mu: np.ndarray, sd: float) -> np.ndarray:
    """P(lo - 0.5 <= mu + sd z < hi + 0.5), with the floor at 0 (lo = 0: no lower edge)."""
    a = np.where(lo <= 0, -np.inf, (lo - 0.5 - mu) / sd)
    b = np.where(np.isinf(hi), np.inf, (hi + 0.5 - mu) / sd)
    # Upper tail by symmetry, so tiny probabilities keep their precision.
    upper = a > 0
    p = np.where(upper, ndtr(-a) - ndtr(-b), ndtr(b) - ndtr(a))
    return np.maximum(p, 1e-300)


def _loglik(
    pattern: PerformancePattern,
    params: dict[str, float | int],
    n: int,
    sets: np.ndarray,
    goal: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
    sd: float,
) -> float:
    m = multipliers(pattern, params, n)
    if m is None:
        return -math.inf
    mu = goal * m[sets - 1]
    return float(np.log(_interval_prob(lo, hi, mu, sd)).sum())


def _grid(p: _Param, points: int) -> list[float | int]:
    if p.integer:
        return list(range(int(p.low), int(p.high) + 1))
    return list(np.linspace(p.low, p.high, points))


def fit_pattern(
    pattern: PerformancePattern,
    session: Session,
    noise_sd: float,
    optimal: float,
    tolerance: float,
) -> PatternFit:
    """Maximum-likelihood parameters of ``pattern`` for ``session`` (grid, then refined)."""
    sd = max(noise_sd, MIN_SD)
    sets, goal, lo, hi = baseline_intervals(session, optimal, tolerance)
    n = session.n_sets
    free = _free(pattern)

    def ll(params: dict[str, float | int]) -> float:
        return _loglik(pattern, params, n, sets, goal, lo, hi, sd)

    best: dict[str, float | int] = {}
    best_ll = ll(best) if not free else -math.inf
    if free and len(free) <= 2:
        for combo in itertools.product(*(_grid(p, GRID) for p in free)):
            params = {p.name: v for p, v in zip(free, combo, strict=True)}
            v = ll(params)
            if v > best_ll:
                best, best_ll = params, v
    elif free:  # coordinate ascent from the middle of every range
        best = {
            p.name: (int((p.low + p.high) // 2) if p.integer else (p.low + p.high) / 2)
            for p in free
        }
        best_ll = ll(best)
        for _ in range(4):
            for p in free:
                for v in _grid(p, GRID):
                    trial = {**best, p.name: v}
                    t = ll(trial)
                    if t > best_ll:
                        best, best_ll = trial, t
    # Refine the continuous parameters around the best grid point.
    for p in free:
        if p.integer:
            continue
        step = (p.high - p.low) / (GRID - 1)
        centre = float(best[p.name])
        for v in np.linspace(max(p.low, centre - step), min(p.high, centre + step), REFINE):
            trial = {**best, p.name: float(v)}
            t = ll(trial)
            if t > best_ll:
                best, best_ll = trial, t
    clean = {
        k: (int(v) if isinstance(v, int | np.integer) else round(float(v), 4))
        for k, v in best.items()
    }
    k = len(free)
    bic = -2.0 * best_ll + k * math.log(max(len(sets), 1))
    return PatternFit(pattern.id, clean, best_ll, bic)

"""The likelihood of logged sets under a patient's PE anchors, PE noise and baseline noise.

The patient model (docs/model.md): set ``s`` has a hidden baseline
``b = max(0, round_half_up(mu_s + sigma z))``, ``mu_s = goal x multiplier`` of the day's
pattern; the robot instructs ``i`` and counts ``a = 1`` if ``b < 1``, else ``min(i, b)``
(Eq. 1: the reps are censored at the instruction); the patient's PE is
``f(i - b)`` (the anchors' piecewise-linear mapping), heard with Gaussian error of sd
``tau``. A set's likelihood sums over the baselines its count allows:

    L = sum_b  P(b | mu, sigma) * 1[count(b) = a] * N(pe; f(i - b), tau)

(the last factor only where a PE was heard). Fewer reps than instructed pin ``b = a``
(``b`` in {0, 1} for one rep); all of them done allow ``b = i, i + 1, ...``, where
``b >= i + saturation`` all give the scale's minimum and are one term. More reps counted
than instructed (a counting error) read as all of them done.

``f`` is linear in the anchors, so every term's predicted PE is ``c0 + cu u + co o``:
the columns below hold ``c0``, ``cu``, ``co`` and the baseline's rounding interval per
set and term, and :func:`set_loglik` evaluates any parameters over all sets at once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.special import ndtr

from ..schema.patient import PEAnchors
from .reading import Session

__all__ = [
    "SetColumns",
    "build_columns",
    "combine",
    "gap_log_prior",
    "log_pe",
    "log_prior",
    "pe_coefficients",
    "remeaned",
    "set_loglik",
    "session_loglik",
]

_HALF_LOG_2PI = 0.5 * math.log(2.0 * math.pi)


@dataclass(frozen=True)
class SetColumns:
    """Every logged set's possible baselines (``K`` terms, ``valid`` marks the real ones).

    ``pe`` is NaN where no PE was heard; ``mean`` is the set's baseline mean ``mu``.
    """

    session: np.ndarray  # [n] index of the set's session
    mean: np.ndarray  # [n]
    pe: np.ndarray  # [n]
    lower: np.ndarray  # [n, K] the baseline's rounding interval [lower, upper)
    upper: np.ndarray  # [n, K]
    c0: np.ndarray  # [n, K] predicted PE = c0 + cu under_1rep + co over_1rep
    cu: np.ndarray  # [n, K]
    co: np.ndarray  # [n, K]
    valid: np.ndarray  # [n, K] bool
    n_sessions: int
    # The distinct standardised intervals (lower - mu, upper - mu) of all terms, and each
    # term's index into them (-1 where unused): a baseline prior is computed once per
    # distinct interval, and the patterns' means take few distinct values.
    gap_lower: np.ndarray  # [U]
    gap_upper: np.ndarray  # [U]
    gap_index: np.ndarray  # [n, K] int

    @property
    def heard(self) -> np.ndarray:
        """Which sets have a heard PE."""
        return ~np.isnan(self.pe)

    def subset(self, rows: np.ndarray) -> SetColumns:
        """The same columns for the sets ``rows`` (a boolean mask or indices)."""
        return SetColumns(
            self.session[rows],
            self.mean[rows],
            self.pe[rows],
            self.lower[rows],
            self.upper[rows],
            self.c0[rows],
            self.cu[rows],
            self.co[rows],
            self.valid[rows],
            self.n_sessions,
            self.gap_lower,
            self.gap_upper,
            self.gap_index[rows],
        )

    def columns(self, k: int) -> SetColumns:
        """The same sets with only their first ``k`` terms."""
        return SetColumns(
            self.session,
            self.mean,
            self.pe,
            self.lower[:, :k],
            self.upper[:, :k],
            self.c0[:, :k],
            self.cu[:, :k],
            self.co[:, :k],
            self.valid[:, :k],
            self.n_sessions,
            self.gap_lower,
            self.gap_upper,
            self.gap_index[:, :k],
        )


def pe_coefficients(d: int, anchors: PEAnchors) -> tuple[float, float, float]:
    """``(c0, cu, co)`` with ``f(d) = c0 + cu under_1rep + co over_1rep`` (docs/model.md)."""
    sat = anchors.saturation_reps
    if d == 0:
        return anchors.optimal, 0.0, 0.0
    if d >= sat:
        return anchors.maximum, 0.0, 0.0
    if d <= -sat:
        return anchors.minimum, 0.0, 0.0
    t = (abs(d) - 1) / (sat - 1)
    if d > 0:
        return anchors.maximum * t, 0.0, 1.0 - t
    return anchors.minimum * t, 1.0 - t, 0.0


def _baselines(instructed: int, achieved: int, sat: int) -> list[tuple[float, float, int]]:
    """The baselines a count allows, as (lower edge, upper edge, d = instructed - b)."""
    if achieved >= instructed:  # all done: censored at the instruction
        terms = [(b - 0.5, b + 0.5, instructed - b) for b in range(instructed, instructed + sat)]
        terms.append((instructed + sat - 0.5, math.inf, -sat))  # b >= i + sat: the minimum
        if instructed <= 1:  # b = 0 also counts one rep (Eq. 1's one-rep case)
            terms.insert(0, (-math.inf, 0.5, instructed))
        return terms
    if achieved <= 1:  # one rep (or none counted): b = 0 or 1
        return [(-math.inf, 0.5, instructed), (0.5, 1.5, instructed - 1)]
    return [(achieved - 0.5, achieved + 0.5, instructed - achieved)]


def build_columns(
    sessions: list[Session], means: list[np.ndarray], anchors: PEAnchors
) -> SetColumns:
    """The likelihood's columns for every set of ``sessions``; ``means[k][s - 1]`` is set
    ``s``'s baseline mean in session ``k`` (the session's fitted pattern x goal)."""
    sat = anchors.saturation_reps
    k_max = sat + 2
    rows: list[tuple[int, float, float, list[tuple[float, float, int]]]] = []
    for k, (s, mu) in enumerate(zip(sessions, means, strict=True)):
        for r in s.sets:
            pe = math.nan if r.pe is None else float(r.pe)
            terms = _baselines(r.instructed, r.achieved, sat)
            if r.pe is None:  # no PE: the terms' intervals are adjacent, so one is their union
                terms = [(terms[0][0], terms[-1][1], terms[0][2])]
            rows.append((k, float(mu[r.set - 1]), pe, terms))
    n = len(rows)
    lower = np.full((n, k_max), -math.inf)
    upper = np.full((n, k_max), math.inf)
    c0 = np.zeros((n, k_max))
    cu = np.zeros((n, k_max))
    co = np.zeros((n, k_max))
    valid = np.zeros((n, k_max), dtype=bool)
    for j, (_, _, _, terms) in enumerate(rows):
        for t, (lo, hi, d) in enumerate(terms):
            lower[j, t], upper[j, t] = lo, hi
            c0[j, t], cu[j, t], co[j, t] = pe_coefficients(d, anchors)
            valid[j, t] = True
    session = np.array([r[0] for r in rows], dtype=np.int64)
    mean = np.array([r[1] for r in rows])
    return remeaned(
        SetColumns(
            session,
            mean,
            np.array([r[2] for r in rows]),
            lower,
            upper,
            c0,
            cu,
            co,
            valid,
            len(sessions),
            np.zeros(0),
            np.zeros(0),
            np.zeros((n, k_max), dtype=np.int64),
        ),
        np.arange(n),
        mean,
        session,
        len(sessions),
    )


def remeaned(
    cols: SetColumns, rows: np.ndarray, mean: np.ndarray, session: np.ndarray, n_sessions: int
) -> SetColumns:
    """The sets ``rows`` of ``cols`` (indices, repeats allowed) with baseline means ``mean``
    and session indices ``session`` (of ``n_sessions``): what a set says of its baseline is
    the same under any mean, only the standardised intervals change."""
    lower, upper, valid = cols.lower[rows], cols.upper[rows], cols.valid[rows]
    gaps = np.stack([(lower - mean[:, None])[valid], (upper - mean[:, None])[valid]], axis=1)
    unique, inverse = np.unique(np.round(gaps, 9), axis=0, return_inverse=True)
    index = np.full(valid.shape, -1, dtype=np.int64)
    index[valid] = inverse.reshape(-1)
    return SetColumns(
        np.asarray(session, dtype=np.int64),
        np.asarray(mean, dtype=np.float64),
        cols.pe[rows],
        lower,
        upper,
        cols.c0[rows],
        cols.cu[rows],
        cols.co[rows],
        valid,
        n_sessions,
        unique[:, 0].copy(),
        unique[:, 1].copy(),
        index,
    )


def log_prior(cols: SetColumns, noise_sd: float) -> np.ndarray:
    """``log P(b | mu, noise_sd)`` of every set's baseline terms (``-inf`` where unused).

    ``P(lower <= mu + sd z < upper)``, the upper tail taken by symmetry for precision.
    """
    return gap_log_prior(cols, noise_sd)[cols.gap_index]


def gap_log_prior(cols: SetColumns, noise_sd: float) -> np.ndarray:
    """The log prior of each distinct interval, and ``-inf`` last (index -1: unused)."""
    a = cols.gap_lower / noise_sd
    b = cols.gap_upper / noise_sd
    p = np.where(a > 0, ndtr(-a) - ndtr(-b), ndtr(b) - ndtr(a))
    return np.append(np.log(np.maximum(p, 1e-300)), -np.inf)


def log_pe(cols: SetColumns, under_1rep: float, over_1rep: float, pe_sd: float) -> np.ndarray:
    """``log N(pe; f(i - b), pe_sd)`` of every set's baseline terms (0 where none heard)."""
    pred = cols.c0 + cols.cu * under_1rep + cols.co * over_1rep
    z = (cols.pe[:, None] - pred) / pe_sd
    dens = -0.5 * z * z - (math.log(pe_sd) + _HALF_LOG_2PI)
    return np.where(cols.heard[:, None], dens, 0.0)


def combine(prior: np.ndarray, pe: np.ndarray) -> np.ndarray:
    """Each set's ``log sum_b exp(prior + pe)``: its log-likelihood, shape ``[n]``."""
    t = prior + pe
    m = t.max(axis=1)
    return np.log(np.exp(t - m[:, None]).sum(axis=1)) + m


def set_loglik(
    cols: SetColumns, under_1rep: float, over_1rep: float, pe_sd: float, noise_sd: float
) -> np.ndarray:
    """Each set's log-likelihood ``log L`` (see the module docstring), shape ``[n]``."""
    return combine(log_prior(cols, noise_sd), log_pe(cols, under_1rep, over_1rep, pe_sd))


def session_loglik(cols: SetColumns, per_set: np.ndarray) -> np.ndarray:
    """Per-set log-likelihoods summed by session, shape ``[n_sessions]``."""
    return np.bincount(cols.session, weights=per_set, minlength=cols.n_sessions)

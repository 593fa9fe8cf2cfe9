"""A patient's parameters with each session's day left latent: the likelihood summed over days.

A session's sets share one day: a declared pattern with its drawn drop set or range value
(docs/model.md), which no log records. Fitting each session's most likely day first and
the patient around it (``rank_patterns``, then :func:`physio_dsl.fit.mle.fit_group`)
treats a guess as known: where the sets leave the day ambiguous (an exploring policy
instructs far below or above the baseline, so a count says only "at least" or a PE says
only "too many") a wrong or over-fitted day leaves baselines off its means, which the
baseline noise absorbs. Here the day is marginalised, as the simulator draws it: with the
plan's day curves ``h`` (the belief policy's hypotheses, ``compile.hypotheses``: uniform
over patterns, then over each one's drop sets and range grid points) and their prior,

    L_k(theta) = sum_h prior_h prod_{s in k} L_s(theta | mu_h(s))

is session ``k``'s likelihood (``L_s``: :mod:`physio_dsl.fit.likelihood`'s, the baseline
latent and the reps censored at the instruction), and ``theta`` (PE anchors, PE noise,
baseline noise) maximises the weighted sum of ``log L_k`` by EM: the E-step is each
session's posterior over the curves, the M-step ``fit_group`` over every (session, curve)
pair weighted by session weight x posterior (pairs below ``PRUNE`` dropped: they change
no digit and most sessions' sets single out a few curves).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from scipy.special import logsumexp

from ..compile import CompiledModel
from ..compile.hypotheses import enumerate_hypotheses
from ..kernels.belief_math import hypothesis_means
from ..schema.patient import PEAnchors
from ..schema.policy import KNOT_GRID
from .likelihood import SetColumns, build_columns, remeaned, session_loglik, set_loglik
from .mle import GroupParams, fit_group
from .reading import Session

__all__ = [
    "DayColumns",
    "DayFit",
    "DayStep",
    "day_columns",
    "day_posterior",
    "day_step",
    "fit_days",
    "plan_days",
    "refit_days",
]

PRUNE = 1e-6  # posterior below which a (session, curve) pair is left out of an M-step
EM_ITERATIONS = 50
EM_TOLERANCE = 1e-6  # stop when the log-likelihood gains less than this (nats per session)


def plan_days(model: CompiledModel, knot_grid: int = KNOT_GRID) -> tuple[np.ndarray, np.ndarray]:
    """The plan's day curves: each one's per-set baseline mean ``[C, S]`` (goal x the
    model's own multiplier) and log prior ``[C]``, as the belief policy enumerates them."""
    hyp = enumerate_hypotheses(model.cohort, knot_grid)
    goal = model.session.goal
    means = np.empty((hyp.pattern.shape[0], goal.shape[0]), dtype=np.float64)
    hypothesis_means(model.cohort, goal, hyp, means)
    return means, hyp.log_prior.copy()


@dataclass(frozen=True)
class DayColumns:
    """Every session's sets once per day curve: pair ``k * C + h`` is session ``k`` on
    curve ``h`` (``cols.session`` holds the pair)."""

    cols: SetColumns
    log_prior: np.ndarray  # [C]
    n_sessions: int

    @property
    def n_curves(self) -> int:
        return int(self.log_prior.shape[0])


def day_columns(
    sessions: list[Session], means: np.ndarray, log_prior: np.ndarray, anchors: PEAnchors
) -> DayColumns:
    """The likelihood's columns of ``sessions`` under each curve of ``means`` ``[C, S]``
    (``means[h, s - 1]``: set ``s``'s baseline mean on curve ``h``)."""
    n, c = len(sessions), means.shape[0]
    base = build_columns(sessions, [np.zeros(s.n_sets) for s in sessions], anchors)
    set_no = np.array([r.set - 1 for s in sessions for r in s.sets], dtype=np.int64)
    rows = np.tile(np.arange(set_no.shape[0]), c)
    curve = np.repeat(np.arange(c), set_no.shape[0])
    pair = base.session[rows] * c + curve
    cols = remeaned(base, rows, means[curve, set_no[rows]], pair, n * c)
    return DayColumns(cols, np.asarray(log_prior, dtype=np.float64), n)


def day_posterior(dc: DayColumns, p: GroupParams) -> tuple[np.ndarray, np.ndarray]:
    """Each session's posterior over the curves ``[n, C]`` and its log-likelihood ``[n]``."""
    per_set = set_loglik(dc.cols, p.under_1rep, p.over_1rep, p.pe_sd, p.noise_sd)
    joint = session_loglik(dc.cols, per_set).reshape(dc.n_sessions, dc.n_curves)
    joint += dc.log_prior[None, :]
    total = logsumexp(joint, axis=1)
    return np.exp(joint - total[:, None]), total


@dataclass(frozen=True)
class DayFit:
    """A fit's parameters, each session's posterior over the curves and the EM's path."""

    params: GroupParams
    posterior: np.ndarray  # [n, C]
    loglik: float  # the weighted sum of the sessions' log-likelihoods
    iterations: int


def fit_days(
    dc: DayColumns,
    weights: np.ndarray,
    anchors: PEAnchors,
    start: GroupParams,
    posterior: np.ndarray | None = None,
    *,
    local: bool = False,
) -> DayFit:
    """Maximum-likelihood parameters with each session's day latent, by EM from ``start``.

    ``weights`` (one per session) weight each session's likelihood (0 leaves it out; a
    bootstrap count repeats it). ``posterior``: the first E-step's (else computed at
    ``start``). ``local`` searches near ``start`` from the first M-step on (a refit)."""
    weights = np.asarray(weights, dtype=np.float64)
    if posterior is None:
        posterior, _ = day_posterior(dc, start)
    p, last, iterations = start, -math.inf, 0
    while iterations < EM_ITERATIONS:
        w = weights[:, None] * np.where(posterior >= PRUNE, posterior, 0.0)
        first = iterations == 0 and not local
        p = fit_group(dc.cols, w.reshape(-1), anchors, p, cycles=8 if first else 2, local=not first)
        iterations += 1
        posterior, ll = day_posterior(dc, p)
        total = float(weights @ ll)
        if total - last < EM_TOLERANCE * max(float(weights.sum()), 1.0):
            last = total
            break
        last = total
    return DayFit(p, posterior, last, iterations)


@dataclass(frozen=True)
class DayStep:
    """The (session, curve) pairs a fit's posterior leaves possible, with that posterior:
    what one EM step from the fit needs, on any session weights."""

    cols: SetColumns  # the pairs' sets; cols.session indexes the pairs
    session: np.ndarray  # [pairs] each pair's session
    posterior: np.ndarray  # [pairs]


def day_step(dc: DayColumns, posterior: np.ndarray) -> DayStep:
    """The pairs of ``dc`` with ``posterior >= PRUNE`` (a fit's), ready for :func:`refit_days`."""
    keep = np.flatnonzero(posterior.reshape(-1) >= PRUNE)
    compact = np.full(dc.n_sessions * dc.n_curves, -1, dtype=np.int64)
    compact[keep] = np.arange(keep.shape[0])
    rows = np.flatnonzero(compact[dc.cols.session] >= 0)
    sub = dc.cols.subset(rows)
    cols = replace(sub, session=compact[sub.session], n_sessions=int(keep.shape[0]))
    return DayStep(cols, keep // dc.n_curves, posterior.reshape(-1)[keep])


def refit_days(
    step: DayStep, weights: np.ndarray, anchors: PEAnchors, start: GroupParams
) -> GroupParams:
    """One EM step on new session ``weights`` (a bootstrap resample) from the fit ``step``
    and ``start`` came from: the M-step at that fit's posterior, searched near ``start``.

    A resample moves the parameters little, and each session's posterior over the curves
    depends on them less still (its own sets single out its day), so the step lands where
    EM run to convergence would: on 500 logged sessions at epsilon 0.1 the baseline noise
    of 20 resamples differs from the converged refit's by at most 0.0003 reps, against a
    spread of 0.01 over the resamples (docs/ope.md)."""
    w = np.asarray(weights, dtype=np.float64)[step.session] * step.posterior
    return fit_group(step.cols, w, anchors, start, cycles=8, local=True)

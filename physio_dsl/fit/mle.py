"""Maximum-likelihood PE anchors, PE noise and baseline noise, per patient or per cluster.

The likelihood is :mod:`physio_dsl.fit.likelihood`'s, over every logged set. One group's
four parameters (``under_1rep``, ``over_1rep``, the heard PE's sd and the baseline noise)
are fitted by coordinate ascent: each parameter in turn on a grid over its range, then
refined by bounded Brent search (scipy) in the best grid cell. A parameter is searched
only over the sets whose likelihood it changes (``under_1rep``: heard sets that may be
under-exerted; ``over_1rep``: heard sets that may be over-exerted), which is the same
maximum and much less work.

Per cluster (no patient ids needed): a mixture of ``k`` groups over sessions, fitted by
EM. A session belongs to one group (one patient, one day), so its sets share the group;
each session's responsibilities are its posterior over the groups, and each group's
parameters maximise the responsibility-weighted likelihood. The start splits sessions
into ``k`` equal parts by their own over-exertion anchor (least squares over their sets
with a seen difference), the way the groups differ most.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import minimize_scalar
from scipy.special import logsumexp

from ..schema.patient import PEAnchors
from .likelihood import (
    SetColumns,
    combine,
    gap_log_prior,
    log_pe,
    log_prior,
    session_loglik,
    set_loglik,
)

__all__ = ["GroupParams", "MixtureFit", "fit_group", "fit_mixture", "own_over_anchor"]

PE_SD_RANGE = (0.05, 3.0)  # Borg points; the floor keeps exact (simulated) scores finite
NOISE_SD_RANGE = (0.05, 3.0)  # reps
EM_ITERATIONS = 200
EM_TOLERANCE = 1e-7  # stop when the log-likelihood gains less than this fraction of itself
WINDOW = 0.5  # after the first pass, anchors are searched this far around their value


@dataclass(frozen=True)
class GroupParams:
    """One group's fitted parameters."""

    under_1rep: float
    over_1rep: float
    pe_sd: float
    noise_sd: float


class _Problem:
    """The sets, the sessions' weights and the subsets each parameter changes."""

    def __init__(self, cols: SetColumns, weights: np.ndarray, anchors: PEAnchors):
        self.cols, self.anchors = cols, anchors
        w = weights[cols.session]
        keep = w > 0
        self.all = _trim(cols.subset(keep))
        self.w_all = w[keep]
        heard = self.all.heard
        may_u = (self.all.valid & (self.all.cu != 0)).any(axis=1) & heard
        may_o = (self.all.valid & (self.all.co != 0)).any(axis=1) & heard
        self.subsets = {
            "under_1rep": (_trim(self.all.subset(may_u)), self.w_all[may_u]),
            "over_1rep": (_trim(self.all.subset(may_o)), self.w_all[may_o]),
            "pe_sd": (_trim(self.all.subset(heard)), self.w_all[heard]),
            "noise_sd": (self.all, self.w_all),
        }
        # For the baseline noise, a set with one baseline term adds its prior's log: summed
        # by distinct interval, once; only the sets with several terms need the sum over b.
        single = self.all.valid.sum(axis=1) == 1
        self.single = self.all.subset(single).columns(1)
        self.w_single = self.w_all[single]
        self.by_gap = np.bincount(
            self.single.gap_index[:, 0], weights=self.w_single, minlength=len(cols.gap_lower)
        )
        self.multi = _trim(self.all.subset(~single))
        self.w_multi = self.w_all[~single]

    def objective(self, name: str, p: GroupParams) -> Callable[[float], float]:
        """The weighted log-likelihood as a function of parameter ``name`` (the others as in
        ``p``), up to a constant; the part the parameter does not change is computed once."""
        cols, w = self.subsets[name]
        if name == "noise_sd":
            pe = log_pe(self.multi, p.under_1rep, p.over_1rep, p.pe_sd)
            multi, w_multi, by_gap = self.multi, self.w_multi, self.by_gap

            def g(x: float) -> float:
                single = by_gap @ gap_log_prior(multi, float(x))[:-1]
                return float(single + w_multi @ combine(log_prior(multi, float(x)), pe))

            return g
        prior = log_prior(cols, p.noise_sd)

        def f(x: float) -> float:
            q = replace(p, **{name: float(x)})
            return float(w @ combine(prior, log_pe(cols, q.under_1rep, q.over_1rep, q.pe_sd)))

        return f

    def used(self, name: str) -> float:
        return float(self.subsets[name][1].sum())


def _trim(cols: SetColumns) -> SetColumns:
    """Drop trailing columns no set of ``cols`` uses (terms are stored from the left)."""
    return cols.columns(int(cols.valid.sum(axis=1).max()) if len(cols.session) else 1)


def _maximise(f: Callable[[float], float], grid: np.ndarray, now: float) -> float:
    """The best point of ``grid``, refined by bounded Brent search between its neighbours;
    ``now`` (the current value) is kept unless a better one is found, so no step loses."""
    values = np.array([f(x) for x in grid])
    i = int(np.argmax(values))
    best_x, best_v = float(grid[i]), float(values[i])
    now_v = f(now)
    if now_v >= best_v:
        best_x, best_v = now, now_v
    lo, hi = float(grid[max(i - 1, 0)]), float(grid[min(i + 1, len(grid) - 1)])
    if hi > lo:
        res = minimize_scalar(
            lambda x: -f(x), bounds=(lo, hi), method="bounded", options={"xatol": 1e-4}
        )
        if res.success and -float(res.fun) > best_v:
            best_x = float(res.x)
    return best_x


def _anchor_grid(lo: float, hi: float, centre: float | None, pe_sd: float) -> np.ndarray:
    # A step of half the PE noise cannot jump over a peak of the likelihood.
    step = min(max(pe_sd / 2.0, 0.02), 0.1)
    if centre is not None:
        lo, hi = max(lo, centre - WINDOW), min(hi, centre + WINDOW)
    n = max(int(math.ceil((hi - lo) / step)) + 1, 2)
    return np.linspace(lo, hi, n)


def fit_group(
    cols: SetColumns,
    weights: np.ndarray,
    anchors: PEAnchors,
    start: GroupParams,
    *,
    cycles: int = 4,
    local: bool = False,
) -> GroupParams:
    """Maximum-likelihood parameters of one group from ``start``, by coordinate ascent.

    ``weights`` (one per session) weight each session's sets (1 for one patient's own
    sessions, the EM responsibilities for a cluster). ``local`` searches the anchors
    within ``WINDOW`` of their current value (EM's later steps).
    """
    prob = _Problem(cols, weights, anchors)
    p = start
    for cycle in range(cycles):
        before = p
        for name in ("over_1rep", "under_1rep", "pe_sd", "noise_sd"):
            if prob.used(name) <= 0:
                continue
            f = prob.objective(name, p)
            if name == "under_1rep":
                c = p.under_1rep if (local or cycle) else None
                grid = _anchor_grid(anchors.minimum, anchors.optimal, c, p.pe_sd)
            elif name == "over_1rep":
                c = p.over_1rep if (local or cycle) else None
                grid = _anchor_grid(anchors.optimal, anchors.maximum, c, p.pe_sd)
            else:
                lo, hi = PE_SD_RANGE if name == "pe_sd" else NOISE_SD_RANGE
                if local or cycle:  # near the current value, within the range
                    now = p.pe_sd if name == "pe_sd" else p.noise_sd
                    lo, hi = max(lo, now / 1.5), min(hi, now * 1.5)
                grid = np.geomspace(lo, hi, 25 if not (local or cycle) else 9)
            p = replace(p, **{name: _maximise(f, grid, getattr(p, name))})
        if max(abs(a - b) for a, b in zip(_tuple(p), _tuple(before), strict=True)) < 1e-4:
            break
    return p


def _tuple(p: GroupParams) -> tuple[float, float, float, float]:
    return (p.under_1rep, p.over_1rep, p.pe_sd, p.noise_sd)


def own_over_anchor(cols: SetColumns, anchors: PEAnchors) -> np.ndarray:
    """Each session's least-squares ``over_1rep`` from its sets with a seen difference
    (one baseline term, 1 <= d < saturation, a PE heard); NaN where it has none."""
    one = cols.valid.sum(axis=1) == 1
    use = one & cols.heard & (cols.co[:, 0] > 0)
    w = cols.co[use, 0]
    num = np.bincount(
        cols.session[use], weights=w * (cols.pe[use] - cols.c0[use, 0]), minlength=cols.n_sessions
    )
    den = np.bincount(cols.session[use], weights=w * w, minlength=cols.n_sessions)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = num / den
    return np.where(den > 0, np.clip(out, anchors.optimal, anchors.maximum), np.nan)


@dataclass
class MixtureFit:
    """A k-group mixture: each group's parameters, weight and each session's posterior."""

    params: list[GroupParams]
    weights: np.ndarray  # [k] mixing proportions
    responsibilities: np.ndarray  # [sessions, k]
    loglik: float
    iterations: int


def _e_step(
    cols: SetColumns, params: list[GroupParams], mix: np.ndarray
) -> tuple[np.ndarray, float]:
    ll = np.column_stack(
        [
            session_loglik(cols, set_loglik(cols, p.under_1rep, p.over_1rep, p.pe_sd, p.noise_sd))
            for p in params
        ]
    )
    joint = ll + np.log(np.maximum(mix, 1e-300))[None, :]
    total = logsumexp(joint, axis=1)
    return np.exp(joint - total[:, None]), float(total.sum())


def fit_mixture(cols: SetColumns, anchors: PEAnchors, k: int, noise_sd: float) -> MixtureFit:
    """EM over ``k`` groups; the groups are returned in order of ``under_1rep + over_1rep``
    (lowest first: the best tolerance)."""
    n = cols.n_sessions
    own = own_over_anchor(cols, anchors)
    resp = np.full((n, k), 1.0 / k)
    seen = np.flatnonzero(~np.isnan(own))
    if len(seen) >= k:
        order = seen[np.argsort(own[seen], kind="stable")]
        for j, part in enumerate(np.array_split(order, k)):
            resp[part] = 0.0
            resp[part, j] = 1.0
    mid = GroupParams(
        (anchors.minimum + anchors.optimal) / 2,
        (anchors.optimal + anchors.maximum) / 2,
        1.0,
        noise_sd,
    )
    params = [fit_group(cols, resp[:, j], anchors, mid) for j in range(k)]
    mix = resp.mean(axis=0)
    last = -math.inf
    iterations = 0
    while iterations < EM_ITERATIONS:
        iterations += 1
        resp, ll = _e_step(cols, params, mix)
        if ll - last < EM_TOLERANCE * abs(ll):
            last = ll
            break
        last = ll
        mix = resp.mean(axis=0)
        params = [
            fit_group(cols, resp[:, j], anchors, params[j], cycles=1, local=True) for j in range(k)
        ]
    rank = sorted(range(k), key=lambda j: params[j].under_1rep + params[j].over_1rep)
    return MixtureFit([params[j] for j in rank], mix[rank], resp[:, rank], last, iterations)

"""Tabular off-policy estimators of a session's value, in numba: WIS, DR and FQE.

Every estimator takes [sessions, sets] arrays of logged sessions and the index of the
sessions to use (all of them, or a bootstrap resample, possibly with repeats), and
says where the sessions cannot support an estimate (WIS: NaN; the fitted table: -1).
Fitted Q evaluation's estimate is the mean of the fitted values before the first set;
doubly robust corrects the same fitted table. The value is the
expected total reward of a session (the sets are undiscounted: a session has a fixed
number of sets).

- ``ratio[i, t]``: the candidate's probability of the logged action over the behaviour
  policy's (its logged propensity);
- ``x[i, t]``: the logged state as a dense index, ``a[i, t]`` the logged action, ``b[i, t]``
  the action the (deterministic) candidate takes at that logged history;
- fitted Q evaluation regresses, set by set from the last, the reward plus the next set's
  value under the candidate onto (set, state, action) cells: a table of means. Where the
  candidate's (state, action) was never logged at a set, it backs off to that set's mean
  over every state for the action (counted: such a value is confounded by who got that
  action, so the caller refuses when many are needed); where the action was never logged
  at that set at all, there is no estimate.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["wis", "dr", "fqe_table", "kish"]


@njit(cache=True, error_model="numpy")
def kish(weights: np.ndarray) -> float:
    """Kish's effective sample size of non-negative weights, (sum w)^2 / sum w^2 (0: none)."""
    total = 0.0
    squares = 0.0
    for w in weights:
        total += w
        squares += w * w
    return total * total / squares if squares > 0.0 else 0.0


@njit(cache=True, error_model="numpy")
def _advance(rho: np.ndarray, idx: np.ndarray, ratio: np.ndarray, t: int) -> float:
    """Multiply each session's weight by its ratio at set ``t``; return the weights' sum."""
    total = 0.0
    for j in range(idx.shape[0]):
        rho[j] *= ratio[idx[j], t]
        total += rho[j]
    return total


@njit(cache=True, error_model="numpy")
def wis(idx: np.ndarray, reward: np.ndarray, ratio: np.ndarray) -> tuple[float, float]:
    """(estimate, effective sample size) of per-decision weighted importance sampling.

    Set ``t`` contributes the mean of its rewards weighted by each session's product of
    ratios through ``t``; NaN when no session of ``idx`` follows the candidate through
    some set. The sample size is the smallest Kish size over the sets.
    """
    rho = np.ones(idx.shape[0])
    value = 0.0
    ess = np.inf
    for t in range(reward.shape[1]):
        total = _advance(rho, idx, ratio, t)
        if total <= 0.0:
            return np.nan, 0.0
        weighted = 0.0
        for j in range(idx.shape[0]):
            weighted += rho[j] * reward[idx[j], t]
        value += weighted / total
        ess = min(ess, kish(rho))
    return value, ess


@njit(cache=True, error_model="numpy")
def fqe_table(
    idx: np.ndarray,
    reward: np.ndarray,
    x: np.ndarray,
    a: np.ndarray,
    b: np.ndarray,
    n_states: int,
    n_actions: int,
    q: np.ndarray,
    v: np.ndarray,
) -> int:
    """Fit the candidate's Q-table on sessions ``idx``; return how many of the candidate's
    decisions had no logged (set, state, action) cell (-1: an action never logged at a set).

    ``q`` ([sets, states, actions], scratch) gets the fitted means (NaN: never logged);
    ``v[j, t]`` the candidate's value at session ``idx[j]``'s logged history before set
    ``t``: Q at its state and the candidate's action (backed off to the set's mean for
    that action over every state when that pair was never logged).
    """
    n_sets = reward.shape[1]
    n = idx.shape[0]
    sums = np.zeros((n_states, n_actions))
    counts = np.zeros((n_states, n_actions))
    pooled = np.zeros(n_actions)
    pooled_n = np.zeros(n_actions)
    unsupported = 0
    for t in range(n_sets - 1, -1, -1):
        sums[:, :] = 0.0
        counts[:, :] = 0.0
        pooled[:] = 0.0
        pooled_n[:] = 0.0
        for j in range(n):
            i = idx[j]
            target = reward[i, t]
            if t + 1 < n_sets:
                target += v[j, t + 1]
            sums[x[i, t], a[i, t]] += target
            counts[x[i, t], a[i, t]] += 1.0
            pooled[a[i, t]] += target
            pooled_n[a[i, t]] += 1.0
        for k in range(n_states):
            for c in range(n_actions):
                q[t, k, c] = sums[k, c] / counts[k, c] if counts[k, c] > 0.0 else np.nan
        for j in range(n):
            i = idx[j]
            k = x[i, t]
            c = b[i, t]
            if counts[k, c] > 0.0:
                v[j, t] = q[t, k, c]
            elif pooled_n[c] > 0.0:
                v[j, t] = pooled[c] / pooled_n[c]
                unsupported += 1
            else:
                return -1
    return unsupported


@njit(cache=True, error_model="numpy")
def dr(
    idx: np.ndarray,
    reward: np.ndarray,
    ratio: np.ndarray,
    x: np.ndarray,
    a: np.ndarray,
    q: np.ndarray,
    v: np.ndarray,
) -> tuple[float, float]:
    """(estimate, effective sample size) of the weighted doubly robust estimator, over the
    table ``q`` and values ``v`` that :func:`fqe_table` fitted on the same sessions ``idx``.

    Per set: the fitted value under the candidate, weighted by the normalised ratios
    through the set before, plus the reward's surprise over the fitted Q of the logged
    action, weighted through this set (Thomas and Brunskill's weighted DR). Where no
    session follows the candidate any further, the fitted values alone carry the rest.
    """
    n = idx.shape[0]
    rho = np.ones(n)
    before = np.full(n, 1.0 / n)
    now = np.zeros(n)
    value = 0.0
    ess = np.inf
    for t in range(reward.shape[1]):
        total = _advance(rho, idx, ratio, t)
        for j in range(n):
            now[j] = rho[j] / total if total > 0.0 else 0.0
        ess = min(ess, kish(rho))
        for j in range(n):
            i = idx[j]
            fitted = q[t, x[i, t], a[i, t]]
            value += before[j] * v[j, t] + now[j] * (reward[i, t] - fitted)
        for j in range(n):
            before[j] = now[j]
    return value, ess

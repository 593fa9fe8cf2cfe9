"""The history part of the robot's state: running average of reps, last PE band, capped,
and the band of the mean PE carried from the last session (a course).

A state code is mixed radix over the declared features. The features that do not depend
on what happened (set, tolerance, phase, exercise, block, set within block) are summed at
compile time into ``StateArrays.static_code[tolerance, set]``; :func:`dynamic_code` adds
the history features (a stride of 0 means the feature is not declared). A feature's own
code is the state's digit: ``state // stride % cardinality``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["avg_pct", "avg_bin", "band", "dynamic_code", "carried_code"]

_BIN_EPS = 1e-9  # 100 x 7 / 10 must land in the 70% bin, not 69.999...


@njit(cache=True, inline="always", error_model="numpy")
def avg_pct(
    pct_of_goal: np.ndarray, counted: np.ndarray, s: int, window: int, start: float
) -> float:
    """Mean counted reps as % of goal over the last ``window`` sets before set ``s``.

    ``pct_of_goal[j]`` is 100 / goal of set j (a multiply is much cheaper than a divide).
    """
    count = min(s, window)
    if count == 0:
        return start
    total = 0.0
    for j in range(s - count, s):
        total += counted[j] * pct_of_goal[j]
    return total / count


@njit(cache=True, inline="always", error_model="numpy")
def avg_bin(pct: float, low: float, width: float, n_bins: int) -> int:
    """The bin of a percentage, clamped into the first and last bins."""
    b = int(np.floor((pct - low) / width + _BIN_EPS))
    return min(max(b, 0), n_bins - 1)


@njit(cache=True, inline="always", error_model="numpy")
def band(value: float, edges: np.ndarray) -> int:
    """0 for no value yet (NaN: no answer, no ROM measured), else 1 + the number of
    ``edges`` at or below ``value`` (the PE bands and the ROM band)."""
    if np.isnan(value):
        return 0
    code = 1
    for e in range(edges.shape[0]):
        if value >= edges[e]:
            code += 1
    return code


@njit(cache=True, inline="always", error_model="numpy")
def dynamic_code(
    spec, pct_of_goal: np.ndarray, s: int, counted: np.ndarray, instructed: np.ndarray, last_pe
) -> int:
    """The history features' part of the state code at (0-based) set ``s``.

    ``counted`` and ``instructed`` hold what the robot counted and asked for in earlier
    sets; ``last_pe`` is the last score it heard (NaN before any).
    """
    code = 0
    if spec.avg_stride != 0:
        pct = avg_pct(pct_of_goal, counted, s, spec.avg_window, spec.avg_start)
        code += spec.avg_stride * avg_bin(pct, spec.avg_low, spec.avg_bin, spec.avg_n_bins)
    if spec.pe_stride != 0:
        code += spec.pe_stride * band(last_pe, spec.pe_edges)
    # Every array argument is last read here, on every path (``&``, not ``and``; the
    # always-true size test keeps ``pct_of_goal`` alive to this point): an array that dies
    # inside a branch costs reference counting per set that LLVM cannot prune (4x slower
    # state codes). At set 0 the read of set 0 is masked by ``s > 0``.
    last = max(s - 1, 0)
    stride = spec.capped_stride
    capped = (stride != 0) & (s > 0) & (counted[last] >= instructed[last])
    capped = capped & (pct_of_goal.shape[0] > 0)
    return code + stride if capped else code


@njit(cache=True, inline="always", error_model="numpy")
def carried_code(spec, carried_pe: float) -> int:
    """The ``last_session_pe`` feature's part of the state code: the band of the mean PE
    heard in the patient's last session (NaN: none, as outside a course; code 0).

    It is the same at every set of a session, so the drivers compute it once per session
    and ``state_code`` adds it: no work per set, and none at all without the feature (the
    generated module's ``CARRY_ON`` is then False).
    """
    if spec.carried_stride == 0:
        return 0
    return spec.carried_stride * band(carried_pe, spec.carried_edges)

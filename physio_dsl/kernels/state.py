"""Encoding what the robot has observed so far into a discrete state code."""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["feature_code", "encode_state", "avg_reps_pct"]

_SET = 0
_TOLERANCE = 1
_AVG_REPS = 2
_LAST_PE_BAND = 3
_LAST_CAPPED = 4
_PHASE = 5
_EXERCISE = 6
_BLOCK = 7
_SET_IN_BLOCK = 8
_BIN_EPS = 1e-9  # 100 x 7 / 10 must land in the 70% bin, not 69.999...


@njit(cache=True, inline="always")
def avg_reps_pct(spec, goal: np.ndarray, achieved: np.ndarray, s: int) -> float:
    """Mean achieved reps as % of goal over the last ``window`` sets before set ``s``."""
    count = min(s, spec.avg_window)
    if count == 0:
        return spec.avg_start
    total = 0.0
    for j in range(s - count, s):
        total += 100.0 * achieved[j] / goal[j]
    return total / count


@njit(cache=True)
def feature_code(
    spec, f: int, session, s: int, tolerance: int, achieved: np.ndarray,
    instructed: np.ndarray, last_pe: float,
) -> int:
    """Code of feature ``f`` at (0-based) set ``s``; ``last_pe`` is NaN before any answer."""
    kind = spec.kind[f]
    if kind == _SET:
        return s
    if kind == _TOLERANCE:
        return tolerance
    if kind == _AVG_REPS:
        pct = avg_reps_pct(spec, session.goal, achieved, s)
        b = int(np.floor((pct - spec.avg_low) / spec.avg_bin + _BIN_EPS))
        return min(max(b, 0), spec.avg_n_bins - 1)
    if kind == _LAST_PE_BAND:
        if np.isnan(last_pe):
            return 0
        band = 1
        for e in range(spec.pe_edges.shape[0]):
            if last_pe >= spec.pe_edges[e]:
                band += 1
        return band
    if kind == _LAST_CAPPED:
        if s == 0:
            return 0
        return 1 if achieved[s - 1] >= instructed[s - 1] else 0
    if kind == _PHASE:
        return session.phase[s]
    if kind == _EXERCISE:
        return session.exercise[s]
    if kind == _BLOCK:
        return session.block[s]
    return session.set_in_block[s]


@njit(cache=True)
def encode_state(
    spec, session, s: int, tolerance: int, achieved: np.ndarray, instructed: np.ndarray,
    last_pe: float,
) -> int:
    """Mixed-radix state code (first feature slowest) from what has been observed."""
    code = 0
    for f in range(spec.kind.shape[0]):
        code += spec.stride[f] * feature_code(
            spec, f, session, s, tolerance, achieved, instructed, last_pe
        )
    return code

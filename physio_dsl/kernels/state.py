"""Encoding what the robot has observed so far into a discrete state code."""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["feature_code", "encode_state", "avg_pct", "avg_bin", "pe_band", "dynamic_code"]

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


@njit(cache=True, inline="always", error_model="numpy")
def avg_pct(
    pct_of_goal: np.ndarray, achieved: np.ndarray, s: int, window: int, start: float
) -> float:
    """Mean achieved reps as % of goal over the last ``window`` sets before set ``s``.

    ``pct_of_goal[j]`` is 100 / goal of set j (a multiply is much cheaper than a divide).
    """
    count = min(s, window)
    if count == 0:
        return start
    total = 0.0
    for j in range(s - count, s):
        total += achieved[j] * pct_of_goal[j]
    return total / count


@njit(cache=True, inline="always", error_model="numpy")
def avg_bin(pct: float, low: float, width: float, n_bins: int) -> int:
    """The bin of a percentage, clamped into the first and last bins."""
    b = int(np.floor((pct - low) / width + _BIN_EPS))
    return min(max(b, 0), n_bins - 1)


@njit(cache=True, inline="always", error_model="numpy")
def pe_band(last_pe: float, edges: np.ndarray) -> int:
    """0 before any answer, else 1 + the number of edges at or below the PE."""
    if np.isnan(last_pe):
        return 0
    band = 1
    for e in range(edges.shape[0]):
        if last_pe >= edges[e]:
            band += 1
    return band


@njit(cache=True, inline="always", error_model="numpy")
def dynamic_code(
    s: int,
    pct_of_goal: np.ndarray,
    achieved: np.ndarray,
    instructed: np.ndarray,
    last_pe: float,
    avg_stride: int,
    avg_window: int,
    avg_start: float,
    avg_low: float,
    avg_width: float,
    avg_n_bins: int,
    pe_stride: int,
    pe_edges: np.ndarray,
    capped_stride: int,
) -> int:
    """The history features' part of the state code at (0-based) set ``s``."""
    code = 0
    if avg_stride != 0:
        pct = avg_pct(pct_of_goal, achieved, s, avg_window, avg_start)
        code += avg_stride * avg_bin(pct, avg_low, avg_width, avg_n_bins)
    if pe_stride != 0:
        code += pe_stride * pe_band(last_pe, pe_edges)
    if capped_stride != 0 and s > 0 and achieved[s - 1] >= instructed[s - 1]:
        code += capped_stride
    return code


@njit(cache=True, error_model="numpy")
def feature_code(
    spec,
    f: int,
    session,
    s: int,
    tolerance: int,
    achieved: np.ndarray,
    instructed: np.ndarray,
    last_pe: float,
) -> int:
    """Code of feature ``f`` at (0-based) set ``s``; ``last_pe`` is NaN before any answer."""
    kind = spec.kind[f]
    if kind == _SET:
        return s
    if kind == _TOLERANCE:
        return tolerance
    if kind == _AVG_REPS:
        pct = avg_pct(session.pct_of_goal, achieved, s, spec.avg_window, spec.avg_start)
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


@njit(cache=True, error_model="numpy")
def encode_state(
    spec,
    session,
    s: int,
    tolerance: int,
    achieved: np.ndarray,
    instructed: np.ndarray,
    last_pe: float,
) -> int:
    """Mixed-radix state code (first feature slowest) from what has been observed."""
    return spec.static_code[tolerance, s] + dynamic_code(
        s,
        session.pct_of_goal,
        achieved,
        instructed,
        last_pe,
        spec.avg_stride,
        spec.avg_window,
        spec.avg_start,
        spec.avg_low,
        spec.avg_bin,
        spec.avg_n_bins,
        spec.pe_stride,
        spec.pe_edges,
        spec.capped_stride,
    )

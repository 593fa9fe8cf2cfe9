"""The robot's perception of a set: counted reps and the exertion score it heard.

Both draw from the episode's STREAM_PERCEPTION generator only, so the simulated patient
(STREAM_PATIENT) is the same with and without perception error (common random numbers).
Draw order, mirrored by the pure-Python twin: per set, one uniform per achieved rep (only
when ``miss_rate`` > 0), one uniform for an extra count (only when ``extra_rate`` > 0);
then, when the robot asked, one uniform for "not understood" (only when that rate > 0)
and one normal (two uniforms, only when ``sd`` > 0). With zero error nothing is drawn and
the observation is the truth itself.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .model import round_half_up
from .rng import next_normal, next_uniform

__all__ = ["PE_SCALE_MAX", "observe_reps", "report_pe", "perceive", "perceive_exactly"]

# Borg CR10 runs from 0 to 10: an interpreter never reports outside it.
PE_SCALE_MAX = 10.0


@njit(cache=True, inline="always", error_model="numpy")
def observe_reps(
    state: np.uint64, achieved: int, miss_rate: float, extra_rate: float
) -> tuple[np.uint64, int]:
    """(new state, reps the counter reports): each rep missed independently, maybe one extra."""
    observed = achieved
    if miss_rate > 0.0:
        for _ in range(achieved):
            state, u = next_uniform(state)
            if u < miss_rate:
                observed -= 1
    if extra_rate > 0.0:
        state, u = next_uniform(state)
        if u < extra_rate:
            observed += 1
    return state, observed


@njit(cache=True, inline="always", error_model="numpy")
def report_pe(
    state: np.uint64,
    pe: float,
    asked: bool,
    bias: float,
    sd: float,
    round_flag: int,
    unrecognised_rate: float,
) -> tuple[np.uint64, float]:
    """(new state, the score the robot heard): NaN when it did not ask or did not understand.

    The heard score is ``clip(round_half_up(pe + bias + sd z), 0, 10)`` (no rounding when
    ``round_flag`` is 0).
    """
    if not asked:
        return state, np.nan
    if unrecognised_rate > 0.0:
        state, u = next_uniform(state)
        if u < unrecognised_rate:
            return state, np.nan
    x = pe + bias
    if sd > 0.0:
        state, z = next_normal(state)
        x += sd * z
    if round_flag == 1:
        x = round_half_up(x)
    return state, on_scale(x)


@njit(cache=True, inline="always", error_model="numpy")
def on_scale(x: float) -> float:
    """``x`` clipped to the Borg CR10 scale, 0 to 10."""
    return min(max(x, 0.0), PE_SCALE_MAX)


@njit(cache=True, inline="always", error_model="numpy")
def perceive(
    perception, state: np.uint64, achieved: int, pe: float, asked: bool
) -> tuple[np.uint64, int, float]:
    """(new state, reps counted, score heard or NaN) through the declared perception error."""
    state, counted = observe_reps(state, achieved, perception.miss_rate, perception.extra_rate)
    state, heard = report_pe(
        state,
        pe,
        asked,
        perception.pe_bias,
        perception.pe_sd,
        perception.pe_round,
        perception.unrecognised_rate,
    )
    return state, counted, heard


@njit(cache=True, inline="always", error_model="numpy")
def perceive_exactly(
    perception, state: np.uint64, achieved: int, pe: float, asked: bool
) -> tuple[np.uint64, int, float]:
    """:func:`perceive` for an exact perception (no miss, extra count, unrecognised answer,
    spread or rounding): nothing is drawn, the reps counted are the reps achieved and the
    score heard is the PE plus the declared bias on the scale (NaN when not asked)."""
    return state, achieved, on_scale(pe + perception.pe_bias) if asked else np.nan

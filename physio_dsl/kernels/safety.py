"""The safety shield: what a plan's clinical limits allow a set to be instructed.

:func:`shield` is called by the one per-set step (``play_set``) for every set, whoever
chose it — a built-in rule, a learned policy in training or evaluation, or a person in a
walkthrough or a live session — so no path can instruct outside the limits. It reads only
what the robot knows (the reps it instructed and counted, the exertion it heard), never
the hidden truth. ``safety`` is a ``physio_dsl.compile.arrays.SafetyArrays``.

Rule codes are 1 + the index in ``physio_dsl.schema.safety.SHIELD_RULES``; 0 means the
shield changed nothing. A skipped set (block ended, session stopped) is instructed 0.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = [
    "RULE_NONE",
    "RULE_MAX_REPS",
    "RULE_MIN_REPS",
    "RULE_MAX_INCREASE",
    "RULE_MAX_DECREASE",
    "RULE_EASE_OFF",
    "RULE_HIGH_PE",
    "RULE_STOP",
    "RULE_CONFIRMED",
    "shield",
    "rest_due",
    "previous_played",
    "scaled",
]

RULE_NONE = 0
RULE_MAX_REPS = 1
RULE_MIN_REPS = 2
RULE_MAX_INCREASE = 3
RULE_MAX_DECREASE = 4
RULE_EASE_OFF = 5
RULE_HIGH_PE = 6
RULE_STOP = 7
RULE_CONFIRMED = 8

_EPS = 1e-9  # 10 x (1 + 0.2) must allow 12, not 11.999...


@njit(cache=True, inline="always", error_model="numpy")
def previous_played(instructed: np.ndarray, s: int) -> int:
    """The last set before ``s`` that was played (instructed > 0); -1 if none."""
    for t in range(s - 1, -1, -1):
        if instructed[t] > 0:
            return t
    return -1


@njit(cache=True, inline="always", error_model="numpy")
def scaled(reps: int, goal_from: int, goal_to: int) -> int:
    """``reps`` of a set with goal ``goal_from`` carried to goal ``goal_to`` (half up)."""
    if goal_from == goal_to:
        return reps
    return int(math.floor(reps * goal_to / goal_from + 0.5))


@njit(cache=True, inline="always", error_model="numpy")
def rest_due(safety, s: int, reported: np.ndarray) -> bool:
    """True when the robot rests before set ``s``: it heard a high exertion after set s-1
    and the plan's ``on_high_pe`` is ``rest``."""
    return (
        safety.enabled == 1
        and safety.high_pe_ends_block == 0
        and s > 0
        and reported[s - 1] >= safety.high_pe
    )


@njit(cache=True, error_model="numpy")
def shield(safety, session, s: int, requested: int, log) -> tuple[int, int]:
    """(instructed reps, rule code) for set ``s`` when ``requested`` reps were asked for.

    ``log`` holds the earlier sets (``instructed``, ``observed``, ``reported``). The rules
    apply in the order the plan schema documents; the rule logged is the last that changed
    the number.
    """
    if safety.enabled == 0:
        return requested, RULE_NONE
    reported = log.reported
    if safety.stop_sets > 0:
        high = 0
        for t in range(s):
            if reported[t] >= safety.stop_pe:  # NaN (not heard) compares False
                high += 1
        if high >= safety.stop_sets:
            return 0, RULE_STOP
    block = session.block
    if safety.high_pe_ends_block == 1:
        for t in range(s - 1, -1, -1):
            if block[t] != block[s]:
                break
            if reported[t] >= safety.high_pe:
                return 0, RULE_HIGH_PE
    reps = requested
    rule = RULE_NONE
    instructed = log.instructed
    goal = session.goal
    prev = previous_played(instructed, s)
    if prev >= 0:
        base = scaled(instructed[prev], goal[prev], goal[s])
        up = -1
        if safety.inc_reps >= 0:
            up = base + safety.inc_reps
        elif safety.inc_frac >= 0.0:
            up = int(math.floor(base * (1.0 + safety.inc_frac) + _EPS))
        if up >= 0 and reps > up:
            reps = up
            rule = RULE_MAX_INCREASE
        down = -1
        if safety.dec_reps >= 0:
            down = base - safety.dec_reps
        elif safety.dec_frac >= 0.0:
            down = int(math.ceil(base * (1.0 - safety.dec_frac) - _EPS))
        if down >= 0 and reps < down:
            reps = down
            rule = RULE_MAX_DECREASE
        # A rest after high exertion: no more than the previous instruction.
        if rest_due(safety, s, reported) and reps > base:
            reps = base
            rule = RULE_HIGH_PE
    n = safety.ease_sets
    if n > 0 and s >= n:
        short = True
        for t in range(s - n, s):
            if instructed[t] <= 0 or log.observed[t] >= safety.ease_frac * instructed[t]:
                short = False
                break
        if short:
            cap = scaled(log.observed[s - 1], goal[s - 1], goal[s])
            if reps > cap:
                reps = cap
                rule = RULE_EASE_OFF
    if reps > safety.max_reps:
        reps = safety.max_reps
        rule = RULE_MAX_REPS
    if reps < safety.min_reps:
        reps = safety.min_reps
        if safety.min_declared == 1:
            rule = RULE_MIN_REPS
    if reps == requested:
        rule = RULE_NONE
    return reps, rule

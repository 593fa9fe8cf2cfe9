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
    "RULE_PAIN",
    "PAIN_STOP",
    "PAIN_END_BLOCK",
    "PAIN_REST",
    "GUARD_COLUMNS",
    "shield",
    "shield_rules",
    "carry_guard",
    "rest_due",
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
RULE_PAIN = 9

# on_pain as compiled (physio_dsl.compile.arrays.PAIN_ACTIONS).
PAIN_STOP = 0
PAIN_END_BLOCK = 1
PAIN_REST = 2

_EPS = 1e-9  # 10 x (1 + 0.2) must allow 12, not 11.999...


@njit(cache=True, inline="always", error_model="numpy")
def scaled(reps: int, goal_from: int, goal_to: int) -> int:
    """``reps`` of a set with goal ``goal_from`` carried to goal ``goal_to`` (half up)."""
    carried = int(math.floor(reps * goal_to / goal_from + 0.5))
    return reps if goal_from == goal_to else carried


# Columns of ``SetLog.guard``: what the shield needs of the session so far, carried from
# set to set so the shield reads one row, never loops over the log (see shield_rules).
G_HIGH = 0  # sets so far whose heard exertion reached max_sets_at_high_pe.pe_at_least
G_ENDED = 1  # 1: this set's block has been ended by a high exertion
G_PREV = 2  # the last played set's instruction (0: none yet)
G_PREV_GOAL = 3  # that set's goal
G_STREAK = 4  # short sets in a row (counted below ease_off_after.below_percent)
G_PAIN = 5  # 1: pain at stop_if_pain has been heard in a set so far
G_PAIN_BLOCK = 6  # 1: ... heard in this set's block so far
G_PAIN_LAST = 7  # 1: ... heard in this set's answer
GUARD_COLUMNS = 8


@njit(cache=True, inline="always", error_model="numpy")
def rest_due(safety, s: int, log) -> int:
    """The rule that makes the robot rest before set ``s`` (0: none): pain at
    ``stop_if_pain`` heard after set s-1 with ``on_pain: rest`` (RULE_PAIN, named first),
    or a high exertion heard with ``on_high_pe: rest`` (RULE_HIGH_PE)."""
    last = max(s - 1, 0)
    heard = log.reported[last]
    hurt = log.guard[last, G_PAIN_LAST]
    on = (safety.enabled == 1) & (s > 0)
    pe_rest = on & (safety.high_pe_ends_block == 0) & (heard >= safety.high_pe)
    pain_rest = on & (safety.pain_action == PAIN_REST) & (hurt == 1)
    rule = RULE_HIGH_PE if pe_rest else RULE_NONE
    return RULE_PAIN if pain_rest else rule


@njit(cache=True, inline="always", error_model="numpy")
def shield_rules(
    safety,
    s: int,
    requested: int,
    goal: int,
    same_block: bool,
    prev,
    last_heard: float,
    last_counted: int,
    last_goal: int,
) -> tuple[int, int]:
    """(instructed reps, rule code) for set ``s``: the rules on scalars only.

    ``prev`` is the guard row of set s-1 (a tuple; no history at set 0), ``last_*`` what
    the robot heard, counted and aimed for at set s-1. Scalars and selects, one exit, no
    calls: arrays read inside branches, or a call, in the hot loop cost reference counting
    LLVM cannot prune (10x slower simulation).
    """
    has_prev = prev[G_PREV] > 0
    base = scaled(prev[G_PREV], prev[G_PREV_GOAL], goal) if has_prev else requested
    up = base + safety.inc_reps
    if safety.inc_reps < 0:
        up = int(math.floor(base * (1.0 + safety.inc_frac) + _EPS))
    bound_up = has_prev & ((safety.inc_reps >= 0) | (safety.inc_frac >= 0.0))
    down = base - safety.dec_reps
    if safety.dec_reps < 0:
        down = int(math.ceil(base * (1.0 - safety.dec_frac) - _EPS))
    bound_down = has_prev & ((safety.dec_reps >= 0) | (safety.dec_frac >= 0.0))
    reps = requested
    rule = RULE_NONE
    if bound_up & (reps > up):
        reps = up
        rule = RULE_MAX_INCREASE
    if bound_down & (reps < down):
        reps = down
        rule = RULE_MAX_DECREASE
    # A rest after pain or high exertion: no more than the previous instruction (pain
    # named when both).
    rest = (safety.high_pe_ends_block == 0) & (s > 0) & (last_heard >= safety.high_pe)
    pain_rest = (safety.pain_action == PAIN_REST) & (prev[G_PAIN_LAST] == 1)
    if (rest | pain_rest) & has_prev & (reps > base):
        reps = base
        rule = RULE_PAIN if pain_rest else RULE_HIGH_PE
    cap = scaled(last_counted, last_goal, goal)
    if (safety.ease_sets > 0) & (prev[G_STREAK] >= safety.ease_sets) & (reps > cap):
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
    # The skipping rules, the weightiest last (it is the one logged): a stop over the end
    # of a block, pain over exertion.
    ended = (safety.high_pe_ends_block == 1) & same_block & (prev[G_ENDED] == 1)
    if ended:
        reps = 0
        rule = RULE_HIGH_PE
    if (safety.pain_action == PAIN_END_BLOCK) & same_block & (prev[G_PAIN_BLOCK] == 1):
        reps = 0
        rule = RULE_PAIN
    if (safety.stop_sets > 0) & (prev[G_HIGH] >= safety.stop_sets):
        reps = 0
        rule = RULE_STOP
    if (safety.pain_action == PAIN_STOP) & (prev[G_PAIN] == 1):
        reps = 0
        rule = RULE_PAIN
    return reps, rule


@njit(cache=True, inline="always", error_model="numpy")
def shield(safety, session, s: int, requested: int, log) -> tuple[int, int]:
    """(instructed reps, rule code) for set ``s`` when ``requested`` reps were asked for.

    ``log`` holds the earlier sets; the rules apply in the order the plan schema
    documents, and the rule logged is the last that changed the number. Every read is
    unconditional (set 0 reads row 0 and masks it): see :func:`carry_guard`.
    """
    last = max(s - 1, 0)
    later = 1 if s > 0 else 0
    guard = log.guard
    row = (
        guard[last, G_HIGH] * later,
        guard[last, G_ENDED] * later,
        guard[last, G_PREV] * later,
        guard[last, G_PREV_GOAL] * later + (1 - later),
        guard[last, G_STREAK] * later,
        guard[last, G_PAIN] * later,
        guard[last, G_PAIN_BLOCK] * later,
        guard[last, G_PAIN_LAST] * later,
    )
    same_block = (later == 1) & (session.block[last] == session.block[s])
    heard = log.reported[last]
    return shield_rules(
        safety,
        s,
        requested,
        session.goal[s],
        same_block,
        row,
        heard if later == 1 else np.nan,
        log.observed[last],
        session.goal[last],
    )


@njit(cache=True, inline="always", error_model="numpy")
def carry_guard(safety, session, s: int, log, pain: int) -> None:
    """Write set ``s``'s guard row from set s-1's and what set ``s`` gave (after it is
    played; ``pain``: the pain code heard in its answer, -1 for none heard)."""
    # Every array is read unconditionally, then masked: a read inside a branch (even a
    # conditional expression) costs the hot loop reference counting (5x slower).
    last = max(s - 1, 0)
    later = 1 if s > 0 else 0
    g = log.guard
    heard = log.reported[s]
    instructed = log.instructed[s]
    counted = log.observed[s]
    goal = session.goal[s]
    same_block = (later == 1) & (session.block[last] == session.block[s])
    high = g[last, G_HIGH] * later
    was_ended = g[last, G_ENDED] * later
    prev = g[last, G_PREV] * later
    prev_goal = g[last, G_PREV_GOAL] * later + (1 - later)
    streak = g[last, G_STREAK] * later
    played = instructed > 0
    short = played & (counted < safety.ease_frac * instructed)
    g[s, G_HIGH] = high + (1 if heard >= safety.stop_pe else 0)
    g[s, G_ENDED] = 1 if ((same_block & (was_ended == 1)) | (heard >= safety.high_pe)) else 0
    g[s, G_PREV] = instructed if played else prev
    g[s, G_PREV_GOAL] = goal if played else prev_goal
    g[s, G_STREAK] = streak + 1 if short else 0
    hurt = 1 if pain >= safety.pain_at else 0
    pain_seen = g[last, G_PAIN] * later
    pain_block = g[last, G_PAIN_BLOCK] * later
    g[s, G_PAIN] = max(pain_seen, hurt)
    g[s, G_PAIN_BLOCK] = 1 if ((same_block & (pain_block == 1)) | (hurt == 1)) else 0
    g[s, G_PAIN_LAST] = hurt

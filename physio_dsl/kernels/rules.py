"""The built-in policies' rules on the action grid: fixed, heuristic and greedy on a table.

The oracle needs the declared reward, so it lives with the set step in
:mod:`physio_dsl.kernels.session_template`; the random policy is one draw there.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = [
    "HEURISTIC_HIGH_PE",
    "HEURISTIC_LOW_PE",
    "nearest_action",
    "greedy_action",
    "table_action",
    "heuristic_next",
]

# The heuristic's thresholds on the reported Borg CR10 score: at or above "hard" (6) the
# robot eases off one step, at or below "light" (2) it pushes one step.
HEURISTIC_HIGH_PE = 6.0
HEURISTIC_LOW_PE = 2.0


@njit(cache=True, inline="always", error_model="numpy")
def nearest_action(actions: np.ndarray, fraction: float) -> int:
    """Index of the action closest to ``fraction`` (the lower one on a tie)."""
    best = 0
    best_gap = abs(actions[0] - fraction)
    for a in range(1, actions.shape[0]):
        gap = abs(actions[a] - fraction)
        if gap < best_gap - 1e-12:
            best = a
            best_gap = gap
    return best


@njit(cache=True, inline="always", error_model="numpy")
def greedy_action(q_table: np.ndarray, state: int) -> int:
    """argmax over a Q-table row (the first maximum on ties)."""
    row = q_table[state]
    best = 0
    for a in range(1, row.shape[0]):
        if row[a] > row[best]:
            best = a
    return best


@njit(cache=True, inline="always", error_model="numpy")
def table_action(q_table: np.ndarray, state: int) -> int:
    """A learned table's action: greedy, or -1 for a state it never visited in training.

    A trained policy's table marks such states with a row of NaN (no value was ever
    estimated there; see :mod:`physio_dsl.agents.tabular`), and the caller then follows
    the heuristic rule instead of the table's arbitrary first action.
    """
    if np.isnan(q_table[state, 0]):
        return -1
    return greedy_action(q_table, state)


@njit(cache=True, inline="always", error_model="numpy")
def heuristic_next(
    actions: np.ndarray, current: int, goal: int, instructed: int, counted: int, heard: float
) -> int:
    """The clinician-like rule's next action after a set, from what the robot perceived.

    A short set (fewer reps counted than instructed) asks next for about what the patient
    managed; otherwise a heard PE at or above 6 eases off one step and at or below 2 pushes
    one step; with no (understood) answer, ``heard`` is NaN and the instruction stays.
    """
    if counted < instructed:
        return nearest_action(actions, counted / goal - 1.0)
    if not np.isnan(heard):
        if heard >= HEURISTIC_HIGH_PE:
            return max(current - 1, 0)
        if heard <= HEURISTIC_LOW_PE:
            return min(current + 1, actions.shape[0] - 1)
    return current

"""A learned tabular policy: greedy on a Q-table, run by the batch kernel itself.

A state the learner never visited has no value estimate: its row is the table's initial
zeros, whose greedy choice would be the first action (-70% of the goal on the paper's
grid) for no reason. The policy's decision table marks such rows with NaN, and the kernels
(``table_action``) then follow the heuristic rule from the action taken in the last set,
the same clinician-like rule the ``heuristic`` policy uses. This matters when a policy is
run far from what it was trained on (another plan, another cohort).
"""

from __future__ import annotations

import numpy as np

from ..compile import CompiledModel
from ..compile.arrays import HypothesisArrays
from ..errors import PhysioError
from ..sim.session import SessionCore

__all__ = ["TablePolicy", "visited_states"]


def visited_states(q_table: np.ndarray, state_visits: np.ndarray | None) -> np.ndarray:
    """Which states training visited: ``state_visits > 0`` (saved with the table since it
    was recorded), else the rows that are not all zeros (a table saved without counts; a
    visited row keeps exact zeros only if every update's target was exactly 0)."""
    if state_visits is not None:
        return np.asarray(state_visits) > 0
    return np.any(q_table != 0.0, axis=1)


class TablePolicy:
    """Greedy on a Q-table of shape [states, actions] (first maximum on ties); in a state
    not in ``visited`` (default: all visited), the heuristic rule (see the module doc)."""

    def __init__(self, name: str, q_table: np.ndarray, visited: np.ndarray | None = None) -> None:
        if q_table.ndim != 2 or not np.all(np.isfinite(q_table)):
            raise PhysioError("a Q-table must be a finite 2-D array [states, actions]")
        table = np.array(q_table, dtype=np.float64, order="C")
        if visited is not None:
            visited = np.asarray(visited, dtype=bool)
            if visited.shape != (table.shape[0],):
                raise PhysioError(
                    f"visited states: expected {table.shape[0]} flags, got {visited.shape}"
                )
            table[~visited] = np.nan
        self.name = name
        self.kernel_name: str | None = "table"
        # The decision table the kernels read: NaN rows are states never visited.
        self.q_table: np.ndarray | None = table

    def kernel_inputs(
        self, model: CompiledModel
    ) -> tuple[np.ndarray | None, HypothesisArrays | None]:
        """The decision table (NaN rows: states never visited)."""
        return self.q_table, None

    def act(self, core: SessionCore) -> int:
        """The greedy action in the core's current state (the fallback where unvisited)."""
        return core.choose("table", self.q_table)

    def action_values(self, core: SessionCore) -> np.ndarray | None:
        """The Q-values of the current state; None in a state never visited."""
        assert self.q_table is not None
        row = self.q_table[core.state()]
        return None if np.isnan(row[0]) else np.array(row, dtype=np.float64)

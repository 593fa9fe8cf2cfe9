"""A learned tabular policy: greedy on a Q-table, run by the batch kernel itself."""

from __future__ import annotations

import numpy as np

from ..errors import PhysioError
from ..sim.session import SessionCore

__all__ = ["TablePolicy"]


class TablePolicy:
    """Greedy on a Q-table of shape [states, actions] (first maximum on ties)."""

    def __init__(self, name: str, q_table: np.ndarray) -> None:
        if q_table.ndim != 2 or not np.all(np.isfinite(q_table)):
            raise PhysioError("a Q-table must be a finite 2-D array [states, actions]")
        self.name = name
        self.kernel_name: str | None = "table"
        self.q_table: np.ndarray | None = np.ascontiguousarray(q_table, dtype=np.float64)

    def act(self, core: SessionCore) -> int:
        """The greedy action in the core's current state."""
        return core.choose("table", self.q_table)

    def action_values(self, core: SessionCore) -> np.ndarray | None:
        """The Q-values of the current state."""
        assert self.q_table is not None
        return np.array(self.q_table[core.state()], dtype=np.float64)

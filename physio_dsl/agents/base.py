"""What every policy provides: the :class:`Policy` protocol.

It sits below both :mod:`.policies` (built-ins and resolving a policy by name) and
:mod:`.artifacts` (loading trained policy folders), so neither imports the other's module
for it.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from ..sim.session import SessionCore

__all__ = ["Policy"]


@runtime_checkable
class Policy(Protocol):
    """What every policy provides."""

    name: str
    kernel_name: str | None  # "fixed", "random", "heuristic", "oracle", "table", "belief" or None
    q_table: np.ndarray | None

    def act(self, core: SessionCore) -> int:
        """The action index for ``core``'s current set."""
        ...

    def action_values(self, core: SessionCore) -> np.ndarray | None:
        """Per-action values or probabilities for display, or None."""
        ...

"""What every policy provides: the :class:`Policy` protocol.

It sits below both :mod:`.policies` (built-ins and resolving a policy by name) and
:mod:`.artifacts` (loading trained policy folders), so neither imports the other's module
for it.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from ..compile import CompiledModel
from ..compile.arrays import HypothesisArrays
from ..sim.session import SessionCore

__all__ = ["Policy"]


@runtime_checkable
class Policy(Protocol):
    """What every policy provides.

    A policy the batch kernel runs itself names its kernel policy (``kernel_name``) and
    gives the arrays that kernel policy reads (:meth:`kernel_inputs`); a policy with
    ``kernel_name`` None that also has ``act_states(states) -> actions`` (state codes [N]
    to action indices [N], as a neural network acts on a batch) is played set by set in
    batch by the kernels; any other is stepped through :meth:`act`.
    """

    name: str
    kernel_name: str | None  # "fixed", "random", "heuristic", "oracle", "table", "belief" or None
    q_table: np.ndarray | None

    def kernel_inputs(
        self, model: CompiledModel
    ) -> tuple[np.ndarray | None, HypothesisArrays | None]:
        """(Q-table, belief hypotheses) the kernel policy reads on ``model``'s sessions
        (None where it reads none); asked only when ``kernel_name`` is not None."""
        ...

    def act(self, core: SessionCore) -> int:
        """The action index for ``core``'s current set."""
        ...

    def action_values(self, core: SessionCore) -> np.ndarray | None:
        """Per-action values or probabilities for display, or None."""
        ...

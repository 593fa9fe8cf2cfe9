"""Names to integer codes: the one table of each (pattern curves, policies).

State feature kinds carry their own code (``physio_dsl.schema.policy``, ``code``).

The kernels never see a name; the compiler and the code generator translate here.
"""

from __future__ import annotations

__all__ = ["CURVE", "DROP", "POLICY_CODES", "KERNEL_POLICIES"]

# Pattern curve kinds.
CURVE = 0  # piecewise linear through knots (constant, linear, piecewise, per_set)
DROP = 1  # knot 0 before the drop set, knot 1 from it on

# Policies the simulation kernels run themselves.
POLICY_CODES: dict[str, int] = {
    "fixed": 0,
    "random": 1,
    "heuristic": 2,
    "oracle": 3,
    "table": 4,  # greedy on a Q-table (a learned tabular policy)
    "belief": 5,  # the model-based belief policy (its hypotheses passed with it)
}

# The built-in policies a user names (``table`` is how a learned Q-table runs).
KERNEL_POLICIES: tuple[str, ...] = ("fixed", "random", "heuristic", "oracle")

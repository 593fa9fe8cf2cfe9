"""Names to integer codes: the one table of each (patterns, state features, policies).

The kernels never see a name; the compiler and the code generator translate here.
"""

from __future__ import annotations

__all__ = ["CURVE", "DROP", "FEATURE_CODES", "POLICY_CODES", "KERNEL_POLICIES"]

# Pattern curve kinds.
CURVE = 0  # piecewise linear through knots (constant, linear, piecewise, per_set)
DROP = 1  # knot 0 before the drop set, knot 1 from it on

# State feature kinds.
FEATURE_CODES: dict[str, int] = {
    "set": 0,
    "tolerance": 1,
    "avg_reps": 2,
    "last_pe_band": 3,
    "last_capped": 4,
    "phase": 5,
    "exercise": 6,
    "block": 7,
    "set_in_block": 8,
    "belief_capacity": 9,
    "last_session_pe": 10,
}

# Policies the simulation kernels run themselves.
POLICY_CODES: dict[str, int] = {
    "fixed": 0,
    "random": 1,
    "heuristic": 2,
    "oracle": 3,
    "table": 4,  # greedy on a Q-table (a learned tabular policy)
}

# The built-in policies a user names (``table`` is how a learned Q-table runs).
KERNEL_POLICIES: tuple[str, ...] = ("fixed", "random", "heuristic", "oracle")

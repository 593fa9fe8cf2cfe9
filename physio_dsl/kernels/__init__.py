"""numba kernels: arrays in, arrays out; no Python objects inside.

Import this package only where simulation happens: it loads numba.
"""

from __future__ import annotations

from .batch import simulate_records, simulate_returns
from .episode import (
    POLICY_FIXED,
    POLICY_HEURISTIC,
    POLICY_ORACLE,
    POLICY_RANDOM,
    POLICY_TABLE,
)

__all__ = [
    "POLICY_FIXED",
    "POLICY_HEURISTIC",
    "POLICY_ORACLE",
    "POLICY_RANDOM",
    "POLICY_TABLE",
    "simulate_records",
    "simulate_returns",
]

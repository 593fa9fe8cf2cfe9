"""Patient profiles and daily patterns fitted from logged sessions (``physio fit``).

The paper's Table I pipeline (exertion classes, k-means k = 3, groups named by performance)
rebuilt over logs, the PE anchors a ``kind: patient`` file needs, and each session's most
likely declared pattern. docs/fitting.md describes every rule and the round trip.
"""

from __future__ import annotations

from .pipeline import FitResult, FitSettings, fit_logs, load_patterns
from .reading import Session, SetRow, read_logs

__all__ = [
    "FitResult",
    "FitSettings",
    "Session",
    "SetRow",
    "fit_logs",
    "load_patterns",
    "read_logs",
]

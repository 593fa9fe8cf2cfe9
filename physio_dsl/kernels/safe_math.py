"""Safe arithmetic for compiled reward expressions: a reward never turns into NaN.

``x / 0`` is 0, undefined or overflowing powers are 0, ``sqrt`` of a negative number is 0,
``log`` of a non-positive number is ``log(1e-12)`` and ``exp`` saturates at ``exp(700)``:
the semantics documented in :mod:`physio_dsl.schema.expression`, which the generated code
of every ``expression`` reward term calls.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["safe_div", "safe_pow", "safe_sqrt", "safe_exp", "safe_log", "truth"]

_LOG_FLOOR = np.log(1e-12)


@njit(cache=True, inline="always", error_model="numpy")
def safe_div(a: float, b: float) -> float:
    """a / b, and 0 when b is 0."""
    return 0.0 if b == 0.0 else a / b


@njit(cache=True, inline="always", error_model="numpy")
def safe_pow(a: float, b: float) -> float:
    """a ** b, and 0 where that is undefined or not finite."""
    if (a < 0.0 and b != np.floor(b)) or (a == 0.0 and b < 0.0):
        return 0.0
    value = a**b
    if not np.isfinite(value):
        return 0.0
    return value


@njit(cache=True, inline="always", error_model="numpy")
def safe_sqrt(x: float) -> float:
    """sqrt(x), and 0 for x <= 0."""
    return np.sqrt(x) if x > 0.0 else 0.0


@njit(cache=True, inline="always", error_model="numpy")
def safe_exp(x: float) -> float:
    """exp(x) with x capped at 700."""
    return np.exp(min(x, 700.0))


@njit(cache=True, inline="always", error_model="numpy")
def safe_log(x: float) -> float:
    """log(x), and log(1e-12) for x <= 0."""
    return np.log(x) if x > 0.0 else _LOG_FLOOR


@njit(cache=True, inline="always", error_model="numpy")
def truth(flag: bool) -> float:
    """1.0 for true, 0.0 for false (comparisons and logic yield numbers)."""
    return 1.0 if flag else 0.0

"""The tabular learner's schedules: exploration rate and step size by step and visits."""

from __future__ import annotations

from numba import njit

__all__ = ["epsilon_at", "step_size"]


@njit(cache=True, inline="always")
def epsilon_at(step: int, start: float, end: float, decay_steps: float) -> float:
    """Linearly decayed exploration rate at global ``step`` (flat at ``end`` afterwards)."""
    frac = min(1.0, step / decay_steps)
    return start + (end - start) * frac


@njit(cache=True, inline="always")
def step_size(constant: float, visits: int, floor: float) -> float:
    """The constant learning rate, or 1/visits floored (``constant`` <= 0 selects 1/visits)."""
    if constant > 0.0:
        return constant
    return max(1.0 / visits, floor)

"""The structure of a session: each set's place (phase, block, set in block, goal, question).

:func:`session_slots` follows the same rules as the compiler (``ExercisePlan.session_layout``,
``goal_per_set``, ``asks_exertion``), so the engine, the walkthrough and the live runtime
all number and describe sets the same way.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..schema import ExercisePlan

__all__ = ["SetSlot", "session_slots"]


@dataclass(frozen=True)
class SetSlot:
    """One set's place in the session structure (phase → block → set)."""

    set_number: int  # 1-based
    phase: int  # 1-based
    mode: str
    block: int  # 1-based over the session
    exercise: str
    set_in_block: int  # 1-based
    goal_reps: int
    asks_pe: bool
    side: str = "right"  # the affected side: right, left or both


def session_slots(plan: ExercisePlan) -> tuple[SetSlot, ...]:
    """Every set's place in the session, in order (the same rules the compiler follows)."""
    asks = plan.asks_exertion()
    goals = plan.goal_per_set()
    slots = []
    for s, (mode, exercise, block, in_block) in enumerate(plan.session_layout()):
        slots.append(
            SetSlot(
                set_number=s + 1,
                phase=plan.phases.index(mode) + 1,
                mode=mode,
                block=block + 1,
                exercise=exercise,
                set_in_block=in_block + 1,
                goal_reps=goals[s],
                asks_pe=asks[s],
                side=plan.side,
            )
        )
    return tuple(slots)

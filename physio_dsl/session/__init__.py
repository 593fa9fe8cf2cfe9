"""The session engine: one session as the robot lives it, below every front end.

Public API::

    engine = SessionEngine.from_plan("plans/paper_uniform_10.yaml", "average_performer",
                                     "linear", policy="heuristic", seed=1)
    ahead = engine.advance()              # skipped sets, the rest, the next instruction
    engine.instruction.spoken             # "Do 10 reps of assistive abduction with ..."
    if engine.observe(9):                 # the robot counted 9 reps; True: it asks now
        engine.question()                 # "How did you find that exercise?"
    record = engine.answer(4.0, "a bit tiring")   # or engine.play_model() to simulate

The walkthrough (``physio tui``) and the live runtime (``physio serve``) are front ends
over :class:`SessionEngine`; they share nothing else.
"""

from __future__ import annotations

from . import wording
from .cohort import find_patient, find_pattern
from .engine import (
    MAX_INSTRUCTED_REPS,
    MAX_OBSERVED_REPS,
    UNVISITED_NOTE,
    OutsideLimits,
    SessionEngine,
)
from .log import session_records, write_session_log
from .slots import SetSlot, session_slots
from .views import (
    AgentView,
    Feature,
    History,
    Instruction,
    Limits,
    PatientReply,
    Perceived,
    SafetyEvent,
    SetRecord,
    Upcoming,
)

__all__ = [
    "MAX_INSTRUCTED_REPS",
    "MAX_OBSERVED_REPS",
    "UNVISITED_NOTE",
    "AgentView",
    "Feature",
    "History",
    "Instruction",
    "Limits",
    "OutsideLimits",
    "PatientReply",
    "Perceived",
    "SafetyEvent",
    "SessionEngine",
    "SetRecord",
    "SetSlot",
    "Upcoming",
    "find_pattern",
    "find_patient",
    "session_records",
    "session_slots",
    "wording",
    "write_session_log",
]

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
over :class:`SessionEngine`; they share nothing else. What it produces (instructions,
safety events, set records) is in :mod:`.views`, each set's place in :mod:`.slots`, every
sentence the robot says in :mod:`.wording`.
"""

from __future__ import annotations

from . import engine, slots, views, wording
from .cohort import find_patient, find_pattern
from .engine import *  # noqa: F403 (the engine's public names: its __all__)
from .log import session_records, write_session_log

# The engine's names, and what the front ends take beside them.
__all__ = [
    "find_pattern",
    "find_patient",
    "session_records",
    "slots",
    "views",
    "wording",
    "write_session_log",
]
__all__ += engine.__all__

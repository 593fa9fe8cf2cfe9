"""The logged sessions as ``physio fit`` takes them: each played set's instruction, count
and heard score, read by the one reader of session logs (:mod:`physio_dsl.loader.session_logs`,
which lists the formats).

The fit needs a column of the score heard on every set (its cells may be empty: not asked);
it reads no live header (a live log's set lines are all it takes), and leaves out the sets
a safety rule skipped (nothing was played) and the sessions left with no set.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..loader.session_logs import LoggedSession, Needs, read_session_logs

__all__ = ["NEEDS", "SetRow", "Session", "fit_session", "read_logs"]

# What the fit needs of a log beyond each set's number, goal, instruction and count.
NEEDS = Needs(pe=True, by="physio fit")


@dataclass(frozen=True)
class SetRow:
    """One logged set: what the robot asked, counted and heard."""

    set: int
    goal: int
    instructed: int
    achieved: int
    pe: float | None  # None: not asked or not understood


@dataclass
class Session:
    """One logged session: its sets in set order and where it came from."""

    key: str
    file: str
    sets: list[SetRow] = field(default_factory=list)
    recorded_patient: str | None = None
    recorded_pattern: str | None = None
    first_line: int = 1

    @property
    def n_sets(self) -> int:
        """Number of sets of the session (the last set number logged)."""
        return max(s.set for s in self.sets)


def fit_session(logged: LoggedSession) -> Session:
    """``logged`` as the fit takes it: its played sets, its recorded patient and pattern."""
    return Session(
        key=logged.key,
        file=logged.file,
        sets=[
            SetRow(s.set, s.goal, s.instructed, s.counted, s.pe)
            for s in logged.sets
            if not s.skipped
        ],
        recorded_patient=logged.patient,
        recorded_pattern=logged.pattern,
        first_line=logged.first_line,
    )


def read_logs(paths: list[Path]) -> list[Session]:
    """Every session of ``paths`` with a played set (sets in set order); a bad file raises
    InvalidDocument."""
    sessions = (fit_session(s) for s in read_session_logs(paths, NEEDS).sessions)
    return [s for s in sessions if s.sets]

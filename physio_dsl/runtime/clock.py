"""Time for a live session: UTC wall time for the record, a monotonic clock for waiting.

A live log says when each set started and ended and how long each rest was, in UTC; the
rests and the reminders are timed on a monotonic clock (a wall clock can jump). Tests give
a :class:`ManualClock` and move it by hand.
"""

from __future__ import annotations

import time
from datetime import UTC, datetime, timedelta
from typing import Protocol

__all__ = ["Clock", "ManualClock", "SystemClock", "iso"]


def iso(moment: datetime) -> str:
    """``moment`` as ISO 8601 UTC with milliseconds: ``2026-12-23T16:42:45.123Z``."""
    moment = moment.astimezone(UTC)
    return moment.strftime("%Y-%m-%dT%H:%M:%S.") + f"{moment.microsecond // 1000:03d}Z"


class Clock(Protocol):
    """The time now: :meth:`wall` for records, :meth:`mono` (seconds) for waiting."""

    def wall(self) -> datetime:
        """UTC now."""
        ...

    def mono(self) -> float:
        """Seconds on a clock that never goes back."""
        ...


class SystemClock:
    """The machine's clocks."""

    def wall(self) -> datetime:
        """UTC now."""
        return datetime.now(UTC)

    def mono(self) -> float:
        """``time.monotonic()``."""
        return time.monotonic()


class ManualClock:
    """A clock that moves only when told (tests)."""

    def __init__(self, start: datetime | None = None) -> None:
        self._wall = start or datetime(2026, 1, 5, 9, 0, 0, tzinfo=UTC)
        self._mono = 0.0

    def wall(self) -> datetime:
        """The time set."""
        return self._wall

    def mono(self) -> float:
        """Seconds moved so far."""
        return self._mono

    def advance(self, seconds: float) -> None:
        """Move both clocks on by ``seconds``."""
        self._wall += timedelta(seconds=seconds)
        self._mono += seconds

"""A lexicon phrase found in an answer: what the offline reader scores and its rules read."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Cue"]


@dataclass(frozen=True)
class Cue:
    """A lexicon phrase found in the answer, with its value after modifiers."""

    phrase: str
    """The words matched (with any modifier or negation in front)."""
    base: float
    """The phrase's own CR10 value."""
    kind: str
    """``effort``, ``pain``, ``fatigue``, ``need`` or ``neutral``."""
    score: float
    """The value after modifiers and negation."""
    start: int
    """Index of the phrase's first token."""
    end: int
    """Index after its last token."""

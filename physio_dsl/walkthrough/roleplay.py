"""Role-play input: a perceived-exertion score, and the pain said, from what a person
typed as the patient."""

from __future__ import annotations

import functools
import math
from typing import Any

from ..errors import PhysioError
from ..session.engine import check_score

__all__ = ["exertion_from_answer", "pain_from_answer"]


def _number(text: str) -> float | None:
    try:
        value = float(text)
    except ValueError:
        return None
    return None if math.isnan(value) else value


def exertion_from_answer(text: str) -> float:
    """A PE score (0-10) from a typed answer: a number, or words read by the perception code."""
    stripped = text.strip()
    value = _number(stripped)
    if value is not None:
        return check_score(value)
    if not stripped:
        raise PhysioError("type an answer, or a PE score between 0 and 10")
    score = _reading(stripped).score
    if score is None:
        raise PhysioError(f"could not read an exertion score from {stripped!r}: type 0-10")
    return score


def pain_from_answer(text: str) -> str:
    """The pain a typed answer reports (``none``, ``mentioned``, ``strong``): none for a
    number, else what the perception code read."""
    stripped = text.strip()
    if not stripped or _number(stripped) is not None:
        return "none"
    return str(_reading(stripped).pain)


@functools.lru_cache(maxsize=8)
def _reading(text: str) -> Any:
    """The recogniser's reading of ``text``: one per answer, though both the score and the
    pain are asked of it (the TUI's dialog, then the runner)."""
    # Imported when words are typed: the recogniser's tables load only then.
    from ..perception import interpret_exertion

    return interpret_exertion(text)

"""Role-play input: a perceived-exertion score, and the pain said, from what a person
typed as the patient."""

from __future__ import annotations

import math
from typing import Any

from ..errors import PhysioError
from ..schema.borg import on_borg_scale

__all__ = ["exertion_from_answer", "exertion_interpreter_available", "pain_from_answer"]


def exertion_from_answer(text: str) -> float:
    """A PE score (0-10) from a typed answer: a number, or words read by the perception code."""
    stripped = text.strip()
    try:
        value = float(stripped)
    except ValueError:
        value = math.nan
    if not math.isnan(value):
        if not on_borg_scale(value):
            raise PhysioError(f"a PE score must be between 0 and 10, got {stripped}")
        return value
    if not stripped:
        raise PhysioError("type an answer, or a PE score between 0 and 10")
    try:
        from ..perception import interpret_exertion  # type: ignore[attr-defined]
    except ImportError:
        raise PhysioError(
            "no exertion interpreter is installed (physio_dsl.perception.interpret_exertion): "
            "type a PE score between 0 and 10 instead"
        ) from None
    result: Any = interpret_exertion(stripped)
    score = _score_of(result)
    if score is None or not on_borg_scale(score):
        raise PhysioError(f"could not read an exertion score from {stripped!r}: type 0-10")
    return score


def pain_from_answer(text: str) -> str:
    """The pain a typed answer reports (``none``, ``mentioned``, ``strong``): none for a
    number or when no interpreter is installed, else what the perception code read."""
    stripped = text.strip()
    try:
        float(stripped)
    except ValueError:
        pass
    else:
        return "none"
    try:
        from ..perception import interpret_exertion  # type: ignore[attr-defined]
    except ImportError:
        return "none"
    pain = getattr(interpret_exertion(stripped), "pain", None)
    return pain if pain in ("mentioned", "strong") else "none"


def exertion_interpreter_available() -> bool:
    """True when ``physio_dsl.perception.interpret_exertion`` can be imported."""
    try:
        from ..perception import interpret_exertion  # type: ignore[attr-defined]  # noqa: F401
    except ImportError:
        return False
    return True


def _score_of(result: Any) -> float | None:
    """The number in whatever the interpreter returns: a float, or an object with a score."""
    if result is None:
        return None
    if isinstance(result, int | float):
        return float(result)
    for name in ("score", "pe", "pe_score", "value"):
        value = getattr(result, name, None)
        if isinstance(value, int | float):
            return float(value)
    return None

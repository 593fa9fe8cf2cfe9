"""What an exertion interpreter returns, and what an interpreter is.

The interpreters (:mod:`.offline`, :mod:`.hybrid`, :mod:`.llm`, :mod:`.fallback`) and the
dispatcher that picks one by name (:mod:`.exertion`) all import these two types from here,
so the dispatcher can import the interpreters without a cycle.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal, Protocol, runtime_checkable

__all__ = ["ExertionInterpreter", "ExertionReading"]


@dataclass(frozen=True)
class ExertionReading:
    """What an answer says about perceived exertion."""

    score: float | None
    """Borg CR10 score, 0-10 (whole numbers, or .5); ``None`` when the answer is off-topic."""
    evidence: list[str] = field(default_factory=list)
    """The cues the score was read from, in plain words (empty when off-topic)."""
    source: str = ""
    """The interpreter that read it (``rules``, ``embed``, ``llm``): after a fallback, the
    one that took over."""
    pain: Literal["none", "mentioned", "strong"] = "none"
    """Pain the answer reports, apart from exertion: ``none``, ``mentioned`` ("a twinge in
    the shoulder") or ``strong`` ("a sharp pain", "my knee is killing me"). Pain does not
    raise the score by itself (:mod:`.pain`)."""
    body_part: str | None = None
    """The body part named with the pain ("shoulder", "lower back"), if any."""

    def to_json(self, text: str) -> dict[str, object]:
        """``{"text", "score", "evidence", "source", "pain", "body_part"}`` for machine
        output."""
        return {
            "text": text,
            "score": self.score,
            "evidence": list(self.evidence),
            "source": self.source,
            "pain": self.pain,
            "body_part": self.body_part,
        }


@runtime_checkable
class ExertionInterpreter(Protocol):
    """Anything that scores an answer: the offline rules, an LLM, a test double."""

    @property
    def name(self) -> str:
        """What the interpreter is called (``rules``, ``embed``, ``llm``)."""
        ...

    def interpret(self, text: str) -> ExertionReading:
        """Score one answer."""
        ...

"""Read a recogniser's n-best list: the reading most of its hypotheses agree on wins.

A speech recogniser that is unsure of a word ("four" or "for", "hard" or "heart") gives its
best transcript and a few alternatives, each with a confidence. Every hypothesis is read;
readings within a point of each other agree, and so do two off-topic readings. The
hypothesis whose reading has the most support (the summed confidence of the hypotheses
that agree with it; without confidences, 1, 1/2, 1/3, ... by rank) gives the reading, ties
going to the better-ranked one. So "I would say a floor" heard beside "I would say a four"
and "I'd say a four" reads 4, although the first hypothesis alone says nothing, and one
stray alternative ("where's my knife") does not outvote an off-topic answer heard the same
way twice.

When no reading has more than half the support (the recogniser could not tell "five" from
"nine"), the answer is read as unusable (``score`` ``None``), so the robot asks again; the
worst pain any hypothesis reported is kept. The voting is about what was said, not how sure
the recogniser was overall: a transcript below the session's ``min_confidence`` is still
asked again by the live session.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

from .pain import PAIN_LEVELS
from .reading import ExertionInterpreter, ExertionReading

__all__ = ["Hypothesis", "interpret_nbest", "vote"]

Hypothesis = tuple[str, float | None]
"""A transcript and the recogniser's confidence in it (0-1, or ``None`` when not given)."""


def _agree(a: float | None, b: float | None) -> bool:
    if a is None or b is None:
        return a is None and b is None
    return abs(a - b) <= 1.0


def _weights(confidences: Sequence[float | None]) -> list[float]:
    """The recogniser's confidences when it gave them all, else 1, 1/2, 1/3 ... by rank."""
    if confidences and all(c is not None for c in confidences):
        return [float(c) for c in confidences if c is not None]
    return [1.0 / (rank + 1) for rank in range(len(confidences))]


def vote(readings: Sequence[ExertionReading], weights: Sequence[float]) -> tuple[int, float]:
    """The index of the reading with the most support, and its share of all the weight
    (see the module doc)."""
    support = [
        sum(w for other, w in zip(readings, weights, strict=True) if _agree(r.score, other.score))
        for r in readings
    ]
    best = max(support)
    total = sum(weights)
    return next(i for i, s in enumerate(support) if s == best), (best / total if total else 1.0)


def interpret_nbest(
    hypotheses: Sequence[Hypothesis], interpreter: ExertionInterpreter
) -> ExertionReading:
    """The reading the n-best list agrees on (best hypothesis first).

    The evidence says how many hypotheses agreed, and which one was read when it was not
    the first.
    """
    if not hypotheses:
        raise ValueError("an n-best list needs at least one hypothesis")
    readings = []
    for text, _ in hypotheses:
        reading = interpreter.interpret(text)
        readings.append(
            reading if reading.source else dataclasses.replace(reading, source=interpreter.name)
        )
    if len(readings) == 1:
        return readings[0]
    weights = _weights([c for _, c in hypotheses])
    won, share = vote(readings, weights)
    chosen = readings[won]
    if share <= 0.5:
        # The hypotheses disagree: ask again rather than guess. Pain heard in any of them
        # is kept (the strongest), for the safety rules.
        worst = max(readings, key=lambda r: PAIN_LEVELS.index(r.pain))
        return ExertionReading(None, [], chosen.source, worst.pain, worst.body_part)
    if chosen.score is None:
        return chosen  # off-topic: no cues to show
    agreeing = sum(_agree(chosen.score, r.score) for r in readings)
    note = f"n-best: {agreeing} of {len(readings)} hypotheses agree"
    if won:
        note += f"; read from {hypotheses[won][0]!r}"
    return dataclasses.replace(chosen, evidence=[*chosen.evidence, note])

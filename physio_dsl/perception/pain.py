"""Pain, read apart from exertion: none, mentioned or strong, and the body part named.

Pain is not exertion. "A twinge in the shoulder" says something hurt, not that the exercise
was hard; a plan's safety rule can stop on strong pain while the score stays what the
patient said about the effort. The reader works on the cues the rules found (the pain
kind of the lexicon, after modifiers and negation):

- **none**: no pain cue, or every pain cue denied ("no pain", "didn't hurt at all"), or said
  of something else ("the traffic was a pain", dropped by the rules before this), or a
  sign of effort rather than pain ("my heart is pounding");
- **strong**: a pain word that is strong by itself (``strong_pain`` in the lexicon: sharp,
  stabbing, shooting, agony, "killing me", "pulled a muscle") or a pain cue raised to 7 or
  more ("very painful", "really hurts", "hurts like hell");
- **mentioned**: any other pain cue ("a twinge", "a bit sore", "my knee hurts", "not too
  painful"), or a body part complained of with no known word ("my shoulder is barking").

The body part is the one named nearest to the pain cue, with "lower" or "upper" kept
("lower back").
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

from .cues import Cue
from .lexicon import lexicon
from .text import CLAUSE_BREAKS, CONTRAST_WORDS, DEGREE_AFTER, SENTENCE_ENDS, span_around

__all__ = [
    "PAIN_LEVELS",
    "PainLevel",
    "PainReading",
    "is_pain",
    "pain_level",
    "read_pain",
    "without_pain",
]

PainLevel = Literal["none", "mentioned", "strong"]
PAIN_LEVELS: tuple[PainLevel, ...] = ("none", "mentioned", "strong")

_DENIED_AT = 2.5
"""A pain cue scored at or below this has been denied ("no pain" 2); "not too sore" (3) is
some pain."""
_STRONG_AT = 7.0
# Parts whose pounding or burning is effort (the heart, the lungs), unless pain is said.
_EFFORT_PARTS = frozenset({"heart", "lungs", "pulse", "breath", "breathing"})
_SAID_PAIN = frozenset(
    {"pain", "painful", "hurt", "hurts", "hurting", "ache", "aches", "aching", "sore"}
)
_EXCLAMATIONS = frozenset({"ooh", "oooh", "eek"})
_PAIN_NOUNS = frozenset({"pain", "ache", "aches", "pains", "discomfort", "soreness"})
_SEVERE = frozenset(
    {"terrible", "awful", "horrible", "severe", "unbearable", "bad", "intense", "dreadful"}
)
_GENERIC_PARTS = frozenset({"muscle", "muscles", "joint", "joints", "side"})
_QUALIFIERS = frozenset({"lower", "upper"})


@dataclass(frozen=True)
class PainReading:
    """How much pain an answer reports, and where."""

    level: PainLevel = "none"
    body_part: str | None = None
    """The body part named with the pain ("shoulder", "lower back"), if any."""
    evidence: str | None = None
    """The words it was read from, in plain words."""


def is_pain(tokens: Sequence[str], cue: Cue) -> bool:
    """A pain cue that reports pain: not denied, and not a sign of effort ("my heart is
    pounding")."""
    if cue.kind != "pain" or cue.score <= _DENIED_AT:
        return False
    part = _nearest_part(tokens, cue)
    if part is not None and part in _EFFORT_PARTS:
        return any(w in _SAID_PAIN for w in cue.phrase.split())
    if cue.phrase.split()[-1] in _EXCLAMATIONS:
        return part is not None  # "ooh, my back"; not "ooh, 6 I think"
    return True


def pain_level(cue: Cue) -> PainLevel:
    """``strong`` or ``mentioned`` for a cue that reports pain (see :func:`is_pain`)."""
    strong_words = lexicon().strong_pain
    words = cue.phrase.split()  # the lexicon phrase, after any modifiers before it
    if cue.score >= _STRONG_AT or any(
        " ".join(words[k:]) in strong_words for k in range(len(words))
    ):
        return "strong"
    return "mentioned"


def _sensation_of_a_part(tokens: Sequence[str], cue: Cue) -> bool:
    """A sensation that is pain when a body part is named with it ("my arms are burning")."""
    if cue.kind == "pain" or cue.phrase.split()[-1] not in lexicon().pain_sensations:
        return False
    if cue.score <= _DENIED_AT or cue.phrase.split()[0] in lexicon().negators:
        return False
    start, end = span_around(tokens, cue.start, CLAUSE_BREAKS | CONTRAST_WORDS)
    return any(t in lexicon().body_parts for t in tokens[start:end])


def _said_pain(cue: Cue) -> bool:
    """The cue names pain itself (pain, hurt, ache, sore), not a sensation (tight, clicks)."""
    return any(w in _SAID_PAIN for w in cue.phrase.split())


def _described_severe(tokens: Sequence[str], cue: Cue) -> bool:
    """A pain named as a thing and called severe in its clause: "the pain in my back is
    terrible", "a really bad ache"."""
    if cue.phrase.split()[-1] not in _PAIN_NOUNS:
        return False
    start, end = span_around(tokens, cue.start, CLAUSE_BREAKS | CONTRAST_WORDS)
    for k in range(start, end):
        if tokens[k] in _SEVERE and "not" not in tokens[max(start, k - 2) : k]:
            return True
    return False


def read_pain(
    tokens: Sequence[str], cues: Sequence[Cue], complaint: str | None = None
) -> PainReading:
    """The pain in an answer from its cues (those about the exercise and the patient).

    ``complaint``: a body part complained of with no known word ("my shoulder is
    barking"), read as mentioned pain when no pain cue is found.
    """
    hurts = [c for c in cues if is_pain(tokens, c) or _sensation_of_a_part(tokens, c)]
    if any(_said_pain(c) and not is_pain(tokens, c) for c in cues if c.kind == "pain"):
        # "it clicked but didn't hurt", "a bit stiff, no pain": denied, only a sensation left
        hurts = [c for c in hurts if _said_pain(c)]
        complaint = None
    if not hurts:
        if complaint is not None and complaint not in _EFFORT_PARTS:
            return PainReading("mentioned", complaint, f"'my {complaint}' complained of")
        return PainReading()
    worst = max(hurts, key=lambda c: (pain_level(c) == "strong", c.score))
    level = pain_level(worst)
    severe = [c for c in hurts if _described_severe(tokens, c)]
    if level != "strong" and severe:
        worst, level = severe[0], "strong"
    part = _nearest_part(tokens, worst)
    if part is None:
        part = next((p for c in hurts if (p := _nearest_part(tokens, c))), None)
    where = f" ({part})" if part else ""
    return PainReading(level, part, f"'{worst.phrase}'{where}: pain {level}")


def _nearest_part(tokens: Sequence[str], cue: Cue) -> str | None:
    """The body part named nearest to ``cue`` in its sentence, else in the answer."""
    parts = lexicon().body_parts
    for start, end in (span_around(tokens, cue.start, SENTENCE_ENDS), (0, len(tokens))):
        found = [
            (min(abs(k - cue.start), abs(k - (cue.end - 1))), k)
            for k in range(start, end)
            if tokens[k] in parts
        ]
        specific = [f for f in found if tokens[f[1]] not in _GENERIC_PARTS]
        if specific or found:
            _, k = min(specific or found)
            word = tokens[k]
            if k > 0 and tokens[k - 1] in _QUALIFIERS:
                return f"{tokens[k - 1]} {word}"
            return word
    return None


_STOP_WORDS = frozenset({"stop", "stopped", "quit"})
_REASON_GAP = 3
"""How many words may stand between a stop and the pain that made it ("had to stop because
it hurt", "it hurt so much i had to stop")."""


def _stopped_for_pain(tokens: Sequence[str], cues: Sequence[Cue], pain: set[int]) -> set[int]:
    """The words of a stop said with a pain beside it, in one clause ("i had to stop it hurt
    so much"): the pain made the patient stop, so the stop is the pain's, not the effort's."""
    out: set[int] = set()
    if not pain:
        return out
    for cue in cues:
        if cue.kind == "pain" or not _STOP_WORDS & set(cue.phrase.split()):
            continue
        lo, hi = cue.end - len(cue.phrase.split()), cue.end
        near = [k for k in pain if hi <= k < hi + _REASON_GAP or lo - _REASON_GAP <= k < lo]
        between = range(min([lo, *near]), max([hi, *near]))
        if near and not any(tokens[k] in CONTRAST_WORDS | SENTENCE_ENDS for k in between):
            out |= set(range(lo, hi))
    return out


def _joining_words(tokens: Sequence[str], drop: set[int]) -> set[int]:
    """The small words that joined each run of pain words to the rest: those just before
    it ("easy and also a twinge"), else those just after it ("a twinge and it was easy"),
    so "heavy and a bit sore but it was moderate" keeps its "but"."""
    out: set[int] = set()
    for k in sorted(drop):
        if k - 1 in drop:
            continue  # not the start of a run
        end = k
        while end + 1 in drop:
            end += 1
        before = k - 1
        while before >= 0 and tokens[before] in _DANGLING and tokens[before] != "just":
            out.add(before)
            before -= 1
        if k - 1 in out:
            continue
        after = end + 1
        while after < len(tokens) and tokens[after] in _DANGLING and tokens[after] != "just":
            out.add(after)
            after += 1
    return out


_ATTACHED = frozenset({"my", "the", "in", "a", "an", "of", "his", "her", "both", "left", "right"})
_AFTER_SOFTENERS = (
    ("a", "bit"),
    ("a", "little"),
    ("a", "lot"),
    ("quite", "a", "lot"),
    ("a", "tiny", "bit"),
)
_BE = frozenset({"is", "was", "are", "were"})
"""Before a degree said of the pain: "the pain in my knee is really bad"."""
_DANGLING = frozenset({"and", "but", "though", "just", "with", "also", ","})


def without_pain(
    tokens: Sequence[str], cues: Sequence[Cue], *, sensations: bool = False
) -> list[str]:
    """``tokens`` with their pain words taken out: each pain cue with its modifiers, the
    softener after it, the body part named with it and the small words between ("it was
    fine but a twinge in the shoulder" -> "it was fine"). What the answer would be without
    its pain, to check that pain alone does not move the score. ``sensations``: take out
    the sensations said of a body part too ("my neck is a bit stiff")."""
    drop: set[int] = set()
    for cue in cues:
        hurts = is_pain(tokens, cue) or (sensations and _sensation_of_a_part(tokens, cue))
        if not hurts:
            continue
        first = max(0, cue.end - len(cue.phrase.split()))
        span = set(range(first, cue.end))
        for after in (*_AFTER_SOFTENERS, *(tuple(d) for d in DEGREE_AFTER)):
            if tuple(tokens[cue.end : cue.end + len(after)]) == after:
                span |= set(range(cue.end, cue.end + len(after)))
        parts = [
            k
            for k in range(max(0, first - 4), min(len(tokens), cue.end + 4))
            if tokens[k] in lexicon().body_parts
        ]
        for k in parts:
            lo, hi = min(k, first), max(k + 1, cue.end)
            span |= set(range(lo, hi))
        while first > 0 and min(span) > 0 and tokens[min(span) - 1] in _ATTACHED:
            span.add(min(span) - 1)
        end = max(span) + 1
        if end < len(tokens) and tokens[end] in _BE:
            for degree in DEGREE_AFTER:  # "the pain in my knee is really bad": how much
                if tokens[end + 1 : end + 1 + len(degree)] == degree:
                    span |= set(range(end, end + 1 + len(degree)))
        drop |= span
    drop |= _stopped_for_pain(tokens, cues, drop)
    drop |= _joining_words(tokens, drop)
    kept = [t for k, t in enumerate(tokens) if k not in drop]
    while kept and kept[-1] in _DANGLING - {"just"}:
        kept.pop()
    while kept and kept[0] in _DANGLING - {"just"}:
        kept.pop(0)
    return kept

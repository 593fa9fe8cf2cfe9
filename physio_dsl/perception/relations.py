"""How cues relate to each other: comparisons with a stated reference, denials taken back,
symptoms that add up, and mild pain waved away.

The rules in :mod:`.offline` score each cue on its own and combine them. Some answers say
how one thing stands to another, and the words around the cues decide the score:

- **A comparison with its reference described** ("Last set was a 4, this one felt a good
  bit harder" 6; "Easier than last time, which was a real struggle" 4; "Harder than
  yesterday, and yesterday was already tough" 7): the reference's own value (a rating, or
  the cues of the clause that names it), two points up or down; one point for "a bit",
  "slightly"; three for "even", "much", "far", "way".
- **A denial taken back** ("Not the hardest thing I've done but close" 8; "It didn't kill
  me, but it wasn't far off" 8): near the top, not the "not hard" of a plain denial.
- **Symptoms that add up** (of one kind: "My arms are trembling and I'm out of breath" 8; "Heart's
  pounding and my arms ache all over" 8): two separate strong body signals joined by "and"
  are two points over the stronger (at most 9).
- **Mild pain waved away** ("a bit sore but fine", "a bit achy, nothing major", "a slight
  pull, the rest was ok"): discomfort the patient dismisses straight after is 3.
"""

from __future__ import annotations

from collections.abc import Sequence

from .cues import Cue
from .numbers import Rating
from .text import CLAUSE_BREAKS, CONTRAST_WORDS

__all__ = [
    "denial_taken_back",
    "dismissed_mild_pain",
    "reference_comparison",
    "symptoms_add_up",
]


_UP = frozenset({"harder", "tougher", "worse", "heavier", "tiring", "more", "stronger", "tireder"})
_DOWN = frozenset({"easier", "lighter", "better", "gentler", "less", "simpler"})
_NOT_AS = frozenset({"bad", "hard", "tough", "difficult", "heavy", "tiring", "painful"})
_REFERENCE = frozenset(
    {
        "last",
        "yesterday",
        "before",
        "first",
        "previous",
        "earlier",
        "usual",
        "already",
        "monday",
        "tuesday",
        "wednesday",
        "thursday",
        "friday",
        "saturday",
        "sunday",
    }
)
_REFERENCE_PAIRS = frozenset({("that", "one"), ("which", "was"), ("that", "was")})
_BIG = frozenset({"even", "much", "far", "way", "lot", "loads", "lots", "significantly"})
_SMALL = frozenset({"bit", "slightly", "little", "touch", "tad", "marginally"})
_JOINERS = frozenset({"and", "when", "which", "whereas", "while"})


def _clauses(tokens: Sequence[str]) -> list[tuple[int, int]]:
    """Spans split at punctuation, contrast words and joiners ("and", "when", "which")."""
    spans: list[tuple[int, int]] = []
    start = 0
    for k, word in enumerate(tokens):
        if word in CLAUSE_BREAKS or word in CONTRAST_WORDS or (word in _JOINERS and k > start):
            if k > start:
                spans.append((start, k))
            start = k if word in _JOINERS else k + 1
    if start < len(tokens):
        spans.append((start, len(tokens)))
    return spans


def _direction(tokens: Sequence[str], start: int, end: int) -> tuple[int, int] | None:
    """(+1 harder / -1 easier, index of the comparative) in tokens[start:end], if it compares."""
    for k in range(start, end):
        word = tokens[k]
        nxt = tokens[k + 1] if k + 1 < end else ""
        if (
            word in ("not", "nowhere")
            and nxt in ("as", "near")
            and any(t in _NOT_AS for t in tokens[k + 2 : min(end, k + 4)])
        ):
            return -1, k  # "not as bad as last week"
        compares = (
            nxt in ("than", "compared")
            or any(t in _REFERENCE for t in tokens[k + 1 : end])
            or k == end - 1
        )
        if word in _UP and compares and word not in ("more", "tiring"):
            return 1, k
        if word in _DOWN and compares and word != "less":
            return -1, k
    return None


def _reference_here(tokens: Sequence[str], start: int, end: int) -> bool:
    span = tokens[start:end]
    return any(t in _REFERENCE for t in span) or bool(
        set(zip(span, span[1:], strict=False)) & _REFERENCE_PAIRS
    )


def reference_comparison(
    tokens: Sequence[str], cues: Sequence[Cue], ratings: Sequence[Rating]
) -> tuple[float, str] | None:
    """(score, evidence) for a comparison whose reference is described, else ``None``."""
    spans = _clauses(tokens)
    found = None
    for start, end in spans:
        hit = _direction(tokens, start, end)
        if hit is not None:
            found = (start, end, *hit)
            break
    if found is None:
        return None
    c_start, c_end, sign, at = found
    for start, end in spans:
        if (start, end) == (c_start, c_end) or not _reference_here(tokens, start, end):
            continue
        here = [r for r in ratings if start <= r.start < end]
        said = [c for c in cues if start <= c.start < end and not _compares(tokens, c)]
        if here:
            value, what = here[-1].value, f"rating '{here[-1].phrase}'"
        elif said:
            top = max(said, key=lambda c: abs(c.score - 3.0))
            value, what = top.score, f"'{top.phrase}'"
        else:
            continue
        before = set(tokens[max(c_start, at - 3) : at])
        step = 3.0 if before & _BIG else 1.0 if before & _SMALL - {"good"} else 2.0
        if "good" in before:  # "a good bit harder": more than a bit
            step = 2.0
        score = min(9.0, max(0.5, value + sign * step))  # past the top is a 9, not a 10
        word = tokens[at]
        return score, f"{word} than the reference {what} = {value:g}: {sign * step:+g}"
    return None


def _compares(tokens: Sequence[str], cue: Cue) -> bool:
    last = cue.phrase.split()[-1]
    return last in _UP or last in _DOWN or "as" in cue.phrase.split()


_TAKEN_BACK = (("but", "close"), ("but", "nearly"), ("but", "almost"), ("far", "off"))


def denial_taken_back(tokens: Sequence[str], cues: Sequence[Cue]) -> tuple[float, str] | None:
    """ "Not the hardest ... but close", "didn't kill me, but it wasn't far off": 8."""
    pairs = set(zip(tokens, tokens[1:], strict=False))
    if not pairs & set(_TAKEN_BACK):
        return None
    denied = [c for c in cues if c.base > 3 and c.score < c.base and c.phrase.startswith("not")]
    strong = bool(denied) and max(c.base for c in denied) >= 6
    if strong or ("kill" in tokens and "not" in tokens):
        return 8.0, "a denial taken back ('but close', 'not far off') = 8"
    return None


_SIGNAL_MIN = 5.0


def symptoms_add_up(tokens: Sequence[str], cues: Sequence[Cue]) -> tuple[float, str] | None:
    """Two or more separate strong body signals (pain, fatigue) joined by "and"."""
    body = [c for c in cues if c.kind in ("pain", "fatigue") and c.score >= _SIGNAL_MIN]
    if len({c.kind for c in body}) > 1:
        return None  # pain with tiredness: the rules' second-kind point already adds it
    if len(body) < 2 or any(t in CONTRAST_WORDS for t in tokens):
        return None
    if any(c.score < 3 for c in cues):
        return None
    first, second = body[0], body[1]
    if "and" not in tokens[first.end : second.start]:
        return None
    top = max(c.score for c in body)
    score = min(9.0, top + 1.0 + min(1.0, len(body) - 1.0))
    return score, f"'{first.phrase}' and '{second.phrase}': symptoms adding up = {score:g}"


_DISMISSALS = frozenset(
    {"fine", "ok", "okay", "alright", "nothing", "otherwise", "mostly", "rest", "major"}
)


def dismissed_mild_pain(tokens: Sequence[str], cues: Sequence[Cue]) -> tuple[float, str] | None:
    """Mild pain (a softened pain cue, 3.5-4.5) followed by a dismissal: 3."""
    pain = [c for c in cues if c.kind == "pain" and 3.0 < c.score <= 4.5]
    if not pain or any(c.score > 4.5 for c in cues):
        return None
    tail = tokens[pain[-1].end :]
    if not any(t in _DISMISSALS for t in tail):
        return None
    return 3.0, f"'{pain[-1].phrase}' (pain), then waved away = 3"

"""Read what a speech recogniser wrote: hesitations, stutters, misheard CR10 words, repairs.

A transcript is not prose. It has hesitations ("um", "uh", "you know"), stutters ("it was
it was hard", "a a six"), words the recogniser heard wrong ("it was quite heart", "very
lite", "extremely week", "peace of cake") and self-corrections ("a five no sorry a six").
The rules (:mod:`.offline`) read tokens; this module turns a transcript's tokens into the
tokens the speaker meant, by three general mechanisms:

- :func:`strip_disfluencies` drops hesitation sounds and "you know", and collapses a word
  or phrase said twice in a row ("it was it was" -> "it was"), except the intensifiers and
  the words a repeat gives a meaning to ("very very hard", "so so");
- :func:`fix_misheard` replaces a form listed under ``words`` in ``data/confusions.yaml``
  ("heart": "hard", "mother rate": "moderate") only where the word meant fits: after a
  degree word, a linking verb or a word asking for a rating ("quite heart", "it felt
  moderator", "i'd say modern rate"), where it completes a phrase of the lexicon ("heart
  work" -> "hard work"), or as a whole short answer ("mother rate"). A form that is an
  everyday word ("like", "wrong") must also end its clause ("very like", not "very like a
  five"). "My heart is pounding" keeps its heart;
- :func:`after_repair` keeps what follows the last self-correction ("no sorry", "I mean",
  "actually", "make that", "scratch that", or a bare "no"/"well" before a restatement),
  when both sides say something about the exercise.

Number words a recogniser writes as other words ("a for", "about a to", "maybe a ate") are
read by :mod:`.numbers`, in rating positions only.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import lru_cache

from .confusions import confusions
from .lexicon import lexicon
from .numbers import RATING_LEADS, find_ratings, number_value
from .text import CLAUSE_BREAKS, FILLERS

__all__ = ["HESITATIONS", "after_repair", "clean_transcript", "fix_misheard", "strip_disfluencies"]

HESITATIONS = frozenset(
    {"um", "umm", "ummm", "uh", "uhh", "uhm", "er", "erm", "errm", "hmm", "hmmm", "hm", "mm"}
    | {"mmm", "ehm", "em", "ah", "ahh"}
)
"""Sounds that carry no word: dropped wherever they stand."""

# A repeat of these is meant: "very very hard" is harder than "very hard", "so so" is
# middling, "ow ow" is a cry.
_REPEAT_MEANT = frozenset({"so", "no", "ow", "ouch", "bye", "ha", "hah", "harder", "more"})
_YOU_KNOW_KEPT_AFTER = frozenset({"do", "did", "does", "would", "if", "don", "not", "you"})


def strip_disfluencies(tokens: Sequence[str]) -> list[str]:
    """``tokens`` without hesitation sounds, "you know" and stutters."""
    lex = lexicon()
    out: list[str] = []
    for k, token in enumerate(tokens):
        if token in HESITATIONS:
            continue
        if (
            token == "you"
            and tokens[k + 1 : k + 2] == ["know"]
            and not (out and out[-1] in _YOU_KNOW_KEPT_AFTER)
            and tokens[k + 2 : k + 3] != ["what"]  # "you know what, it was hard": kept whole
        ):
            continue
        if token == "know" and k > 0 and tokens[k - 1] == "you" and (not out or out[-1] != "you"):
            continue
        out.append(token)
    return _collapse_repeats(out, lex.intensifiers.keys() | _REPEAT_MEANT)


def _collapse_repeats(tokens: list[str], kept: set[str] | frozenset[str]) -> list[str]:
    """A run of one to three words said twice in a row, said once: "it was it was" ->
    "it was", "i i am" -> "i am"; not "very very", "so so"."""
    out = list(tokens)
    size = 3
    while size >= 1:
        k = 0
        while k + 2 * size <= len(out):
            first = out[k : k + size]
            if (
                first == out[k + size : k + 2 * size]
                and not any(t in CLAUSE_BREAKS for t in first)
                and not (size == 1 and first[0] in kept)
            ):
                del out[k + size : k + 2 * size]
                continue
            k += 1
        size -= 1
    return out


# Words after which a description follows: "it was quite heart", "felt moderator", "a bit
# saw", "i am exhaust it".
_LINKING = frozenset(
    {
        "was",
        "is",
        "are",
        "were",
        "am",
        "be",
        "been",
        "felt",
        "feel",
        "feels",
        "feeling",
        "found",
        "seemed",
        "seems",
        "got",
        "getting",
        "bit",
        "little",
        "fairly",
        "quite",
        "pretty",
        "rather",
        "somewhat",
        "slightly",
    }
)


_EXERCISE = frozenset({"it", "that", "this"})
_DEGREE_WORDS = frozenset(
    {"bit", "little", "fairly", "quite", "pretty", "rather", "somewhat", "slightly"}
)
_DETERMINERS = frozenset({"the", "my", "your", "his", "her", "our", "their", "this", "that"})


def fix_misheard(tokens: Sequence[str]) -> list[str]:
    """``tokens`` with the misheard scale words of ``data/confusions.yaml`` replaced where
    the word meant fits."""
    heard = confusions().words
    if not heard:
        return list(tokens)
    longest = max(len(h) for h in heard)
    out = list(tokens)
    k = 0
    while k < len(out):
        for size in range(min(longest, len(out) - k), 0, -1):
            meant = heard.get(tuple(out[k : k + size]))
            if meant is None:
                continue
            candidate = [*out[:k], *meant, *out[k + size :]]
            if _fits(candidate, k, len(meant), everyday=tuple(out[k : k + size])):
                out = candidate
                k += len(meant) - 1
                break
        k += 1
    return out


_SHORT = 5
"""An answer of at most this many words, all but the misheard ones fillers or hedges, is a
short answer: the misheard word stands where the rating does ("mother rate", "um wrong i
think")."""
_SHORT_TAILS = frozenset({"really", "i", "think", "guess", "maybe", "probably", "then"})


def _fits(tokens: list[str], start: int, size: int, everyday: tuple[str, ...] = ()) -> bool:
    """The words at tokens[start:start+size] fit where they stand: after a degree word, a
    linking verb, a word asking for a rating or a body part, inside a lexicon phrase of two
    words or more, or as the start or end of a short answer. ``everyday``: the heard form;
    when it is an everyday word ("like", "wrong") it must also end its clause."""
    lex = lexicon()
    prev = tokens[start - 1] if start > 0 else ""
    if prev in _DETERMINERS:
        return False  # "the heart", "my heart": a noun where it stands
    meant = tokens[start : start + size]
    end = start + size
    nxt = tokens[end] if end < len(tokens) else ""
    if size == 1 and (meant[0] in lex.intensifiers or meant[0] in lex.attenuators):
        # "vary hard", "vary heart": a degree word fits before a cue or a misheard one
        return nxt in _cue_words() or (nxt,) in confusions().words
    if everyday in confusions().everyday_words:
        rest = tokens[end:]
        if rest and rest[0] not in CLAUSE_BREAKS and not set(rest) <= _SHORT_TAILS:
            return False  # "very like a five", "like i said": the word itself
        said_of = tokens[start - 2] if start > 1 else ""
        verb = prev in _LINKING and prev not in _DEGREE_WORDS
        if verb and said_of not in _EXERCISE:
            return False  # "i was hired": said of the patient; "it felt like": of the set
    if prev in _LINKING or prev in lex.intensifiers or prev in lex.attenuators:
        return True
    if prev in RATING_LEADS and prev not in ("a", "an"):
        return True  # "i'd say modern rate", "maybe wrong"
    others = [t for k, t in enumerate(tokens) if not start <= k < end and t not in CLAUSE_BREAKS]
    if len(others) + size <= _SHORT and set(others) <= _SHORT_TAILS | FILLERS:
        return True  # "mother rate", "um wrong i think": the whole answer
    if prev in lex.body_parts and prev != "heart":  # "my knee hertz", not "my heart pounds"
        return True
    end = start + size
    for first in range(max(0, start - lex.max_phrase + 1), start + 1):
        for last in range(max(end, first + 2), min(len(tokens), first + lex.max_phrase) + 1):
            if " ".join(tokens[first:last]) in lex.cues:
                return True
    return False


def clean_transcript(tokens: Sequence[str]) -> list[str]:
    """The tokens the speaker meant: disfluencies stripped, misheard words fixed."""
    return fix_misheard(strip_disfluencies(tokens))


# Self-corrections: what follows replaces what came before.
_REPAIRS: tuple[tuple[str, ...], ...] = (
    ("no", "sorry"),
    ("sorry", "no"),
    ("sorry",),
    ("i", "mean"),
    ("i", "meant"),
    ("no", "wait"),
    ("wait", "no"),
    ("wait",),
    ("actually", "no"),
    ("no", "actually"),
    ("or", "actually"),
    ("or", "no"),
    ("or", "rather"),
    ("scratch", "that"),
    ("make", "that"),
    ("correction",),
    ("on", "second", "thought"),
    ("on", "second", "thoughts"),
    ("let", "me", "rethink"),
    ("actually",),
)
# These correct only when the speaker restates (a number for a number, the same cue word,
# or a new clause: "seven no eight", "light no very light", "hard no it was okay").
_RESTATING = (("no",), ("nope",), ("nah",), ("well", "no"), ("well",))
_CLAUSE_START = frozenset({"it", "i", "that", "this", "more", "make", "probably", "maybe"})


def after_repair(
    tokens: Sequence[str], says: Callable[[list[str]], bool]
) -> tuple[list[str], str | None]:
    """What follows the last self-correction, and the words of the correction.

    ``says(tokens)`` tells whether some tokens say something about the exercise (a rating or
    a cue). A correction counts when what comes before it says something (or holds a bare
    number: "I said four but actually five") and what follows says something. Returns the
    tokens unchanged and ``None`` when there is no such correction.
    """
    words = list(tokens)
    for at in range(len(words) - 1, 0, -1):
        for marker in (*_REPAIRS, *_RESTATING):
            end = at + len(marker)
            if tuple(words[at:end]) != marker:
                continue
            before, after = words[:at], words[end:]
            while after and after[0] in CLAUSE_BREAKS:
                after = after[1:]
            if not after or not says(after):
                continue
            if not (says(before) or _has_number(before)):
                continue
            if marker in _RESTATING and not _restates(before, after):
                continue
            return after, " ".join(marker)
    return words, None


def _has_number(tokens: Sequence[str]) -> bool:
    return any(number_value(t) is not None for t in tokens)


def _restates(before: list[str], after: list[str]) -> bool:
    """What follows a bare "no" or "well" says the same kind of thing again: a rating after
    a number, a cue word said before, or a new clause ("no it was okay")."""
    lex = lexicon()
    if any(r.start < 2 for r in find_ratings(after)):
        return _has_number(before) or bool(find_ratings(before))
    if after[0] in _CLAUSE_START:
        return True
    content = {t for t in before if t not in lex.function_words and t not in CLAUSE_BREAKS}
    return any(t in content and t in _cue_words() for t in after[:3])


@lru_cache(maxsize=1)
def _cue_words() -> frozenset[str]:
    """Every word of a lexicon cue."""
    return frozenset(w for phrase in lexicon().cues for w in phrase.split())

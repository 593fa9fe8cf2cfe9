"""Typo-tolerant reading: a misspelt word is read as the lexicon word it is one slip from.

Answers come from speech recognition or are typed, so "exhuasted", "difficlt", "verry",
"sooo", "comfortabel" and "knackerd" turn up. :func:`correct` maps such a token onto the
interpreter's vocabulary (every word of a lexicon phrase, the modifiers, the body parts, the
number words) when

- it is not a word in its own right: an English word is never "corrected" ("tried" is not
  "tired", "painfully" is not "painful", "sure" is not "sore"); the English words that are
  within reach of the vocabulary are listed in :mod:`._english_near` (generated from the
  SCOWL word lists, see :func:`near_words`);
- it is at least four letters long, keeps its first letter, and is one edit away
  (insertion, deletion, substitution or a swap of two neighbours), or two for words of eight
  letters or more;
- the nearest vocabulary word is the only one at that distance.

Letters held for effect are squeezed first ("sooo" -> "so", "easyyyy" -> "easy", "fiine" ->
"fine"). Everything is deterministic and runs in microseconds: candidates come from a
deletion index (the SymSpell idea), then are checked with the Damerau-Levenshtein distance.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from functools import lru_cache

from ._english_near import ENGLISH_NEAR
from .lexicon import (
    ATTENUATORS,
    BODY_PARTS,
    CUES,
    EXERCISE_WORDS,
    EXERTION_VERBS,
    HEDGES,
    INTENSIFIERS,
    NEGATORS,
    OFF_TOPIC_WORDS,
)

__all__ = ["VOCABULARY", "correct", "damerau_levenshtein", "near_words"]

_NUMBER_WORDS = (
    "zero",
    "one",
    "two",
    "three",
    "four",
    "five",
    "six",
    "seven",
    "eight",
    "nine",
    "ten",
)
_MIN_LEN = 4
_LONG = 8
_RUN = re.compile(r"([a-z])\1{2,}")


# Small words inside phrases ("hard to tell", "out of breath"): known, but never the word a
# slip is taken for ("telly" is not "tell").
_FUNCTION_TEXT = (
    "about after again all also and any are back been before being but can could did does "
    "down each even ever every from gets give going have here into just keep kept know like "
    "made make many more must need next only other over same should some such take "
    "than that them then there these they thing this those through tell told want was "
    "well were what when will with would your you"
)
_FUNCTION_WORDS = frozenset(_FUNCTION_TEXT.split())
# Everyday words the word lists lack; known, so never corrected.
_ALSO_TEXT = (
    "telly footy brekkie cuppa mum nan nana nanna grandad grandma granny gran mam mammy "
    "da pint pints ya yeah yep yup nope okay alright gonna wanna robot tbh lol"
)
_ALSO_KNOWN = frozenset(_ALSO_TEXT.split())


def _vocabulary() -> frozenset[str]:
    words: set[str] = set(_NUMBER_WORDS)
    for phrase in CUES:
        words.update(phrase.split())
    words.update(INTENSIFIERS, ATTENUATORS, NEGATORS, BODY_PARTS)
    words.update(("scale", "effort", "exercise", "really", "pretty", "little", "tired"))
    return frozenset(w for w in words if w.isalpha() and w not in _FUNCTION_WORDS)


VOCABULARY: frozenset[str] = _vocabulary()
"""Words a misspelling is read as: the content words of the lexicon."""
_KNOWN = (
    VOCABULARY
    | _FUNCTION_WORDS
    | _ALSO_KNOWN
    | OFF_TOPIC_WORDS
    | EXERCISE_WORDS
    | EXERTION_VERBS
    | frozenset(w for phrase in (*CUES, *HEDGES) for w in phrase.split())
)


def _deletes(word: str, depth: int) -> set[str]:
    out = {word}
    frontier = {word}
    for _ in range(depth):
        frontier = {w[:i] + w[i + 1 :] for w in frontier for i in range(len(w))}
        out |= frontier
    return out


def _index() -> dict[str, list[str]]:
    index: dict[str, list[str]] = {}
    for word in sorted(VOCABULARY):
        if len(word) < _MIN_LEN - 1:
            continue
        for variant in _deletes(word, 2):
            index.setdefault(variant, []).append(word)
    return index


_INDEX = _index()


def damerau_levenshtein(a: str, b: str) -> int:
    """Edits (insert, delete, substitute, swap neighbours) that turn ``a`` into ``b``."""
    prev2: list[int] = []
    prev = list(range(len(b) + 1))
    for i, ca in enumerate(a, 1):
        cur = [i] + [0] * len(b)
        for j, cb in enumerate(b, 1):
            cost = 0 if ca == cb else 1
            cur[j] = min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost)
            if i > 1 and j > 1 and ca == b[j - 2] and a[i - 2] == cb:
                cur[j] = min(cur[j], prev2[j - 2] + 1)
        prev2, prev = prev, cur
    return prev[-1]


def _nearest(token: str) -> str | None:
    """The one vocabulary word within reach of ``token``, ignoring the English-word guard."""
    reach = 2 if len(token) >= _LONG else 1
    candidates: set[str] = set()
    for variant in _deletes(token, reach):
        candidates.update(_INDEX.get(variant, ()))
    best: list[tuple[int, str]] = []
    for word in candidates:
        if word[0] != token[0] or abs(len(word) - len(token)) > reach:
            continue
        d = damerau_levenshtein(token, word)
        if d <= reach:
            best.append((d, word))
    if not best:
        return None
    # Nearest first; among equals, the longer (a dropped letter is the commonest slip:
    # "realy" is "really" rather than "real").
    best.sort(key=lambda c: (c[0], -len(c[1]), c[1]))
    if len(best) > 1 and best[1][0] == best[0][0] and len(best[1][1]) == len(best[0][1]):
        return None  # two equally near words of one length: leave it
    return best[0][1]


def _squeeze(token: str) -> str | None:
    """A vocabulary word the token is once letters held for effect are cut back."""
    if _RUN.search(token):
        for size in (r"\1\1", r"\1"):
            squeezed = _RUN.sub(size, token)
            if squeezed in VOCABULARY:
                return squeezed
        token = _RUN.sub(r"\1\1", token)
    # One doubled letter too many: "fiine", "hardd", "painfull".
    for i in range(1, len(token)):
        if token[i] == token[i - 1]:
            single = token[:i] + token[i + 1 :]
            if single in VOCABULARY:
                return single
    return None


@lru_cache(maxsize=4096)
def correct(token: str) -> str:
    """``token`` as the vocabulary word it misspells, or unchanged.

    Example:
        ``correct("exhuasted")`` is ``"exhausted"``; ``correct("tried")`` stays ``"tried"``.
    """
    if not token.isalpha() or token in _KNOWN:
        return token
    if token in ENGLISH_NEAR and not _RUN.search(token):
        return token
    squeezed = _squeeze(token)
    if squeezed is not None:
        return squeezed
    if len(token) < _MIN_LEN:
        return token
    return _nearest(token) or token


def near_words(english: Iterable[str]) -> list[str]:
    """The words of an English word list that :func:`correct` would otherwise change.

    This is how :mod:`._english_near` is made (``python -m
    physio_dsl.perception.spelling /usr/share/dict/american-english
    /usr/share/dict/british-english``): any real word within reach of the vocabulary is
    kept as itself.
    """
    out = set()
    for raw in english:
        word = raw.strip().lower()
        if len(word) < _MIN_LEN or not word.isalpha() or not word.isascii():
            continue
        if word in _KNOWN:
            continue
        if _nearest(word) is not None or _squeeze(word) is not None:
            out.add(word)
    return sorted(out)


_SCOWL_NOTICE = """SCOWL (Spell Checker Oriented Word Lists), by Kevin Atkinson; the words
kept here are a subset of its output. Its notice (see /usr/share/doc/wamerican/copyright
for the lists it is built from):

  Copyright 2000-2011 by Kevin Atkinson

  Permission to use, copy, modify, distribute and sell these word
  lists, the associated scripts, the output created from the scripts,
  and its documentation for any purpose is hereby granted without fee,
  provided that the above copyright notice appears in all copies and
  that both that copyright notice and this permission notice appear in
  supporting documentation. Kevin Atkinson makes no representations
  about the suitability of this array for any purpose. It is provided
  "as is" without express or implied warranty.
"""

if __name__ == "__main__":  # pragma: no cover - regenerates _english_near.py
    import sys
    import textwrap

    words: set[str] = set()
    for name in sys.argv[1:]:
        with open(name, encoding="utf-8", errors="ignore") as f:
            words.update(f.read().split())
    near = near_words(words)
    body = textwrap.fill(" ".join(near), width=92)
    print(
        '"""English words one slip from the interpreter\'s vocabulary: never corrected.\n\n'
        "Generated by ``python -m physio_dsl.perception.spelling`` from the SCOWL word lists\n"
        "(Debian's wamerican and wbritish); regenerate after adding words to the lexicon.\n\n"
        + _SCOWL_NOTICE
        + '"""\n\n'
        "from __future__ import annotations\n\n"
        '__all__ = ["ENGLISH_NEAR"]\n\n'
        '_WORDS = """\n' + body + '\n"""\n\n'
        "ENGLISH_NEAR: frozenset[str] = frozenset(_WORDS.split())"
    )

"""Typo-tolerant reading: a misspelt word is read as the lexicon word it is one slip from.

Answers come from speech recognition or are typed, so "exhuasted", "difficlt", "verry",
"sooo", "comfortabel" and "knackerd" turn up. :func:`correct` maps such a token onto the
interpreter's vocabulary (every word of a lexicon phrase, the modifiers, the body parts, the
number words) when

- it is not a word in its own right: an English word is never "corrected" ("tried" is not
  "tired", "painfully" is not "painful", "sure" is not "sore"); the English words that are
  within reach of the vocabulary are listed in ``data/english_near.txt`` (generated from
  the SCOWL word lists, see :func:`near_words`);
- it is at least four letters long, keeps its first letter, and is one edit away
  (insertion, deletion, substitution or a swap of two neighbours), or two for words of eight
  letters or more;
- the nearest vocabulary word is the only one at that distance.

Letters held for effect are squeezed first ("sooo" -> "so", "easyyyy" -> "easy", "fiine" ->
"fine"). Everything is deterministic and runs in microseconds: candidates come from a
deletion index (the SymSpell idea), then are checked with the Damerau-Levenshtein distance.
The vocabulary and the index are built from the lexicon on the first correction.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass
from functools import lru_cache

from ._data import data_file, data_lines
from .lexicon import lexicon

__all__ = ["correct", "damerau_levenshtein", "near_words", "vocabulary"]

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
_ENGLISH_NEAR = "english_near.txt"


@dataclass(frozen=True)
class _Speller:
    """What :func:`correct` reads: the vocabulary, the words never corrected, the index."""

    vocabulary: frozenset[str]
    known: frozenset[str]
    english_near: frozenset[str]
    index: dict[str, list[str]]


@lru_cache(maxsize=1)
def _speller() -> _Speller:
    """Built from the lexicon on first use (about 0.1 s), then kept."""
    lex = lexicon()
    words: set[str] = set(_NUMBER_WORDS)
    for phrase in lex.cues:
        words.update(phrase.split())
    words.update(lex.intensifiers, lex.attenuators, lex.negators, lex.body_parts)
    words.update(("scale", "effort", "exercise", "really", "pretty", "little", "tired"))
    vocab = frozenset(w for w in words if w.isalpha() and w not in lex.function_words)
    known = (
        vocab
        | lex.function_words
        | lex.known_words
        | lex.off_topic_words
        | lex.exercise_words
        | lex.exertion_verbs
        | frozenset(w for phrase in (*lex.cues, *lex.hedges) for w in phrase.split())
    )
    return _Speller(vocab, known, frozenset(data_lines(_ENGLISH_NEAR)), _index(vocab))


def vocabulary() -> frozenset[str]:
    """Words a misspelling is read as: the content words of the lexicon."""
    return _speller().vocabulary


def _deletes(word: str, depth: int) -> set[str]:
    out = {word}
    frontier = {word}
    for _ in range(depth):
        frontier = {w[:i] + w[i + 1 :] for w in frontier for i in range(len(w))}
        out |= frontier
    return out


def _index(vocab: frozenset[str]) -> dict[str, list[str]]:
    index: dict[str, list[str]] = {}
    for word in sorted(vocab):
        if len(word) < _MIN_LEN - 1:
            continue
        for variant in _deletes(word, 2):
            index.setdefault(variant, []).append(word)
    return index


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
    index = _speller().index
    candidates: set[str] = set()
    for variant in _deletes(token, reach):
        candidates.update(index.get(variant, ()))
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
    vocab = _speller().vocabulary
    if _RUN.search(token):
        for size in (r"\1\1", r"\1"):
            squeezed = _RUN.sub(size, token)
            if squeezed in vocab:
                return squeezed
        token = _RUN.sub(r"\1\1", token)
    # One doubled letter too many: "fiine", "hardd", "painfull".
    for i in range(1, len(token)):
        if token[i] == token[i - 1]:
            single = token[:i] + token[i + 1 :]
            if single in vocab:
                return single
    return None


@lru_cache(maxsize=4096)
def correct(token: str) -> str:
    """``token`` as the vocabulary word it misspells, or unchanged.

    Example:
        ``correct("exhuasted")`` is ``"exhausted"``; ``correct("tried")`` stays ``"tried"``.
    """
    speller = _speller()
    if not token.isalpha() or token in speller.known:
        return token
    if token in speller.english_near and not _RUN.search(token):
        return token
    squeezed = _squeeze(token)
    if squeezed is not None:
        return squeezed
    if len(token) < _MIN_LEN:
        return token
    return _nearest(token) or token


def near_words(english: Iterable[str]) -> list[str]:
    """The words of an English word list that :func:`correct` would otherwise change.

    This is how ``data/english_near.txt`` is made (``python -m
    physio_dsl.perception.spelling /usr/share/dict/american-english
    /usr/share/dict/british-english``): any real word within reach of the vocabulary is
    kept as itself.
    """
    known = _speller().known
    out = set()
    for raw in english:
        word = raw.strip().lower()
        if len(word) < _MIN_LEN or not word.isalpha() or not word.isascii():
            continue
        if word in known:
            continue
        if _nearest(word) is not None or _squeeze(word) is not None:
            out.add(word)
    return sorted(out)


def _write_english_near(lists: list[str]) -> None:
    """Rewrite ``data/english_near.txt`` from the word lists, keeping its comment header
    (what made it, and the SCOWL notice its licence asks every copy to carry)."""
    words: set[str] = set()
    for name in lists:
        with open(name, encoding="utf-8", errors="ignore") as f:
            words.update(f.read().split())
    target = data_file(_ENGLISH_NEAR)
    header = [ln for ln in target.read_text(encoding="utf-8").splitlines() if ln.startswith("#")]
    with open(str(target), "w", encoding="utf-8") as f:
        f.write("\n".join([*header, *near_words(words)]) + "\n")


if __name__ == "__main__":  # pragma: no cover - regenerates data/english_near.txt
    import sys

    _write_english_near(sys.argv[1:])

"""Normalise a spoken answer into tokens: lower case, contractions expanded, punctuation kept.

Punctuation stays as tokens because it bounds negation ("no pain, felt good": the "no" does
not reach "good") and marks an answer that is only a number ("Oh, nine.").
"""

from __future__ import annotations

import re

from .lexicon import BODY_PARTS, CUES

__all__ = ["SENTENCE_ENDS", "CLAUSE_BREAKS", "CONTRAST_WORDS", "FILLERS", "tokenize"]

SENTENCE_ENDS = frozenset({".", "!", "?", ";", ":"})
CLAUSE_BREAKS = SENTENCE_ENDS | {","}
CONTRAST_WORDS = frozenset({"but", "though", "although", "however", "yet"})
FILLERS = frozenset(
    {
        "oh",
        "um",
        "umm",
        "uh",
        "er",
        "erm",
        "ah",
        "hmm",
        "hm",
        "well",
        "yeah",
        "yes",
        "so",
        "like",
        "i",
        "would",
        "say",
        "think",
        "it",
        "was",
        "that",
        "is",
        "a",
        "an",
        "or",
        "and",
        "just",
        "maybe",
        "probably",
        "about",
        "around",
        "honestly",
        "okay",
        "ok",
    }
)

_CONTRACTIONS = (
    (r"\bcan't\b", "can not"),
    (r"\bcannot\b", "can not"),
    (r"\bwon't\b", "will not"),
    (r"\bshan't\b", "shall not"),
    (r"n't\b", " not"),
    (r"\bi'm\b", "i am"),
    (r"'re\b", " are"),
    (r"'ve\b", " have"),
    (r"'ll\b", " will"),
    (r"'d\b", " would"),
    (
        r"\b(it|that|there|what|he|she|everything|" + "|".join(sorted(BODY_PARTS)) + r")'s\b",
        r"\1 is",
    ),
)
_TOKEN = re.compile(r"\d+(?:\.\d+)?|[a-z]+|[.,!?;:/]")


_NUMBER_WORDS = frozenset(
    ["zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten"]
)
_ISH = re.compile(r"\b([a-z]+|\d+)-?ish\b")


def _split_ish(match: re.Match[str]) -> str:
    stem = match.group(1)
    if stem.isdigit() or stem in _NUMBER_WORDS or stem in CUES:
        return f"{stem} ish"
    return match.group(0)


def tokenize(text: str) -> list[str]:
    """Split an answer into lower-case words, numbers and punctuation marks.

    Example:
        ``tokenize("I'd say about a 6/10.")`` gives
        ``['i', 'would', 'say', 'about', 'a', '6', '/', '10', '.']``.
    """
    s = text.lower().replace("\u2019", "'").replace("\u2018", "'")
    for pattern, repl in _CONTRACTIONS:
        s = re.sub(pattern, repl, s)
    s = re.sub(r"(?<=[a-z])-(?=[a-z])", " ", s)  # "so-so", "worn-out"
    s = _ISH.sub(_split_ish, s)  # "sixish", "4-ish", "heavyish"; not "english", "rubbish"
    return _TOKEN.findall(s)

"""Normalise a spoken answer into tokens: lower case, contractions expanded, punctuation kept.

Punctuation stays as tokens because it bounds negation ("no pain, felt good": the "no" does
not reach "good") and marks an answer that is only a number ("Oh, nine.").
"""

from __future__ import annotations

import re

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
    (r"\b(it|that|there|what|he|she|arm|shoulder|elbow|wrist)'s\b", r"\1 is"),
)
_TOKEN = re.compile(r"\d+(?:\.\d+)?|[a-z]+|[.,!?;:/]")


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
    return _TOKEN.findall(s)

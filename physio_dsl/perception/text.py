"""Normalise a spoken answer into tokens: lower case, contractions expanded, punctuation kept.

Punctuation stays as tokens because it bounds negation ("no pain, felt good": the "no" does
not reach "good") and marks an answer that is only a number ("Oh, nine.").
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from functools import lru_cache

from .lexicon import lexicon
from .spelling import correct

__all__ = [
    "SENTENCE_ENDS",
    "CLAUSE_BREAKS",
    "CONTRAST_WORDS",
    "DEGREE_AFTER",
    "FILLERS",
    "span_around",
    "tokenize",
]

SENTENCE_ENDS = frozenset({".", "!", "?", ";", ":"})
CLAUSE_BREAKS = SENTENCE_ENDS | {","}
CONTRAST_WORDS = frozenset({"but", "though", "although", "however", "yet"})
# After a cue, these say how much of it: "sore as hell", "aching like mad", "hurts so bad".
DEGREE_AFTER: tuple[list[str], ...] = (
    ["so", "much"],
    ["very", "much"],
    ["big", "time"],
    ["as", "hell"],
    ["as", "anything"],
    ["like", "mad"],
    ["like", "crazy"],
    ["like", "hell"],
    ["like", "anything"],
    ["really", "bad"],
    ["so", "bad"],
    ["real", "bad"],
)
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


@lru_cache(maxsize=1)
def _contractions() -> tuple[tuple[str, str], ...]:
    """Contractions and their expansions; "knee's" needs the lexicon's body parts."""
    parts = "|".join(sorted(lexicon().body_parts))
    return (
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
        (r"\b(it|that|there|what|he|she|everything|" + parts + r")'s\b", r"\1 is"),
    )


# The same contractions typed without the apostrophe: "didnt", "wasnt", "im", "its ok".
_BARE_CONTRACTIONS = (
    (
        r"\b(did|does|do|was|were|is|are|could|would|should|has|have|had|must|need|might)nt\b",
        r"\1 not",
    ),
    (r"\bcant\b", "can not"),
    (r"\bwont\b", "will not"),
    (r"\baint\b", "is not"),
    (r"\bim\b", "i am"),
    (r"\bive\b", "i have"),
    (r"\bid\b", "i would"),
    (r"\b(it|that|there|what)s\b", r"\1 is"),
    (r"\b(you|they|we)re\b", r"\1 are"),
)
_TOKEN = re.compile(r"\d+(?:\.\d+)?|[a-z]+|[.,!?;:/]")


_NUMBER_WORDS = frozenset(
    ["zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten"]
)
_ISH = re.compile(r"\b([a-z]+|\d+)-?ish\b")


def _split_ish(match: re.Match[str]) -> str:
    stem = match.group(1)
    if stem.isdigit() or stem in _NUMBER_WORDS or stem in lexicon().cues:
        return f"{stem} ish"
    return match.group(0)


def tokenize(text: str) -> list[str]:
    """Split an answer into lower-case words, numbers and punctuation marks.

    Example:
        ``tokenize("I'd say about a 6/10.")`` gives
        ``['i', 'would', 'say', 'about', 'a', '6', '/', '10', '.']``.
    """
    s = text.lower().replace("\u2019", "'").replace("\u2018", "'")
    s = re.sub(r"(?<=[a-z])'nt\b", "nt", s)  # "was'nt", "did'nt": typed as said
    for pattern, repl in _contractions():
        s = re.sub(pattern, repl, s)
    for pattern, repl in _BARE_CONTRACTIONS:
        s = re.sub(pattern, repl, s)
    s = re.sub(r"(?<=[a-z])-(?=[a-z])", " ", s)  # "so-so", "worn-out"
    s = re.sub(r"\bnot even\b", "not", s)  # "didn't even break a sweat"
    s = re.sub(r"(\d)\s*%", r"\1 percent", s)  # "80%"
    s = s.replace("per cent", "percent")
    s = _ISH.sub(_split_ish, s)  # "sixish", "4-ish", "heavyish"; not "english", "rubbish"
    spoken = lexicon().spoken_forms  # "outta", "tbh": read as the words they stand for
    tokens: list[str] = []
    for token in _TOKEN.findall(s):
        expanded = spoken.get(token)
        if expanded is not None:
            tokens.extend(expanded)
        else:
            tokens.append(correct(token))
    return _merge_much(tokens)


_MUCH_BEFORE = frozenset({"too", "very", "so"})


def _merge_much(tokens: list[str]) -> list[str]:
    """ "too much tired", "very much hard" (non-native English) mean "too tired", "very
    hard": the "much" is dropped when a one-word cue follows."""
    cues = lexicon().cues
    out: list[str] = []
    for k, token in enumerate(tokens):
        if (
            token == "much"
            and out[-1:]
            and out[-1] in _MUCH_BEFORE
            and k + 1 < len(tokens)
            and tokens[k + 1] in cues
        ):
            continue
        out.append(token)
    return out


def span_around(tokens: Sequence[str], i: int, stops: frozenset[str]) -> tuple[int, int]:
    """(start, end) of the run of tokens around ``i`` that holds none of ``stops``.

    With :data:`SENTENCE_ENDS` that is the sentence of token ``i``; with
    :data:`CLAUSE_BREAKS`, its clause.
    """
    start = i
    while start > 0 and tokens[start - 1] not in stops:
        start -= 1
    end = i
    while end < len(tokens) and tokens[end] not in stops:
        end += 1
    return start, end

"""Find a patient's own rating in an answer: "about a six", "7 out of 10", "six or seven".

A number counts as a rating only in a rating context, so "I did 6 reps", "another one" and
"at 3 o'clock" are not ratings: it must be over a scale ("out of ten", "/10"), follow a
rating word ("about", "maybe", "give it", "a six"), or be the whole clause ("Oh, nine.").
"""

from __future__ import annotations

from dataclasses import dataclass

from ..schema.borg import on_borg_scale
from .confusions import confusions
from .lexicon import lexicon
from .text import CLAUSE_BREAKS, FILLERS, span_around

__all__ = ["RATING_LEADS", "Rating", "find_ratings", "number_value"]

WORD_NUMBERS: dict[str, float] = {
    "zero": 0,
    "nil": 0,
    "nought": 0,
    "none": 0,
    "one": 1,
    "two": 2,
    "three": 3,
    "four": 4,
    "five": 5,
    "six": 6,
    "seven": 7,
    "eight": 8,
    "nine": 9,
    "ten": 10,
    "eleven": 11,
    "twelve": 12,
    "fifteen": 15,
    "twenty": 20,
    "thirty": 30,
    "forty": 40,
    "fifty": 50,
    "sixty": 60,
    "seventy": 70,
    "eighty": 80,
    "ninety": 90,
    "hundred": 100,
}
RATING_WORDS = frozenset(
    {
        "about",
        "around",
        "maybe",
        "probably",
        "say",
        "give",
        "rate",
        "rated",
        "rating",
        "score",
        "call",
        "roughly",
        "approximately",
        "perhaps",
        "possibly",
        "guess",
        "think",
        "solid",
        "a",
        "an",
        "level",
        "between",
        "nearly",
        "almost",
        "like",
        "put",
        "mark",
        "marks",
        "reckon",
        "solidly",
        "definitely",
        "easily",
        "least",
        "most",
        "scale",
        "with",
        "number",
        "than",
        "over",
        "under",
        "below",
        "above",
    }
)
# After a number, these make it a rating: "seven on your scale", "an 8 from me".
_AFTER_RATING = (
    ("on", "the", "scale"),
    ("on", "your", "scale"),
    ("on", "that", "scale"),
    ("on", "this", "scale"),
    ("on", "my", "scale"),
    ("from", "me"),
    ("for", "me"),
    ("for", "that"),
    ("for", "this"),
    ("i", "reckon"),
    ("i", "guess"),
    ("i", "think"),
    ("at", "most"),
    ("at", "least"),
    ("at", "a", "push"),
    ("at", "the", "most"),
    ("at", "the", "very", "most"),
    ("at", "the", "outside"),
    ("and", "no", "more"),
    ("if", "that"),
    ("no", "question"),
    ("no", "doubt"),
    ("tops",),
    ("max",),
    ("ish",),
    ("or", "so"),
)
# A number followed by one of these is a count or a time, not a rating.
UNITS = frozenset(
    {
        "reps",
        "rep",
        "repetitions",
        "repetition",
        "times",
        "time",
        "minutes",
        "minute",
        "mins",
        "seconds",
        "second",
        "secs",
        "o",
        "oclock",
        "clock",
        "am",
        "pm",
        "sets",
        "set",
        "more",
        "years",
        "year",
        "kg",
        "kilos",
        "pounds",
        "days",
        "day",
        "weeks",
        "hours",
        "hour",
        "of",
        "people",
        "children",
        "grandchildren",
        "thing",
        "things",
        "bit",
        "exercises",
        "at",
    }
)
# "one" is mostly a pronoun: "another one", "the last one", and after a cue word: "a tough
# one", "an easy one".
_ONE_BEFORE = frozenset(
    {
        "another",
        "this",
        "that",
        "the",
        "last",
        "first",
        "next",
        "each",
        "every",
        "no",
        "any",
        "which",
        "one",
        "single",
        "other",
    }
)
_SCALES = (5.0, 10.0, 20.0, 100.0)
_BELOW = frozenset({"under", "below", "less"})
_ABOVE = frozenset({"over", "above", "more"})


@dataclass(frozen=True)
class Rating:
    """A rating the patient gave, already on the 0-10 scale."""

    value: float
    """The rating, 0-10 (a range such as "six or seven" is its middle)."""
    phrase: str
    """The words it was read from."""
    start: int
    """Index of its first token."""
    end: int
    """Index after its last token."""


def number_value(token: str) -> float | None:
    """The value of a number token (digits or a word up to twenty), else ``None``."""
    if token[0].isdigit():
        return float(token)
    return WORD_NUMBERS.get(token)


# What speech recognition writes for a number word ("ate out of ten", "maybe a ate") is in
# ``data/confusions.yaml`` (:mod:`.confusions`). A form is read only in a rating position
# (:func:`_rating_slot`), so "ate lunch", "for me" and "too hard" stay words. Its everyday
# forms need a lead that asks for a number ("a for", "say won", "about a to"), not just any
# rating word; alone in a clause, only after words that hedge it ("for, I think", "well, to";
# not "I'd like to", "I won"). Its common forms ("then") need "a" or a scale.
_COUNTS = {"couple": 2.0}  # "a couple out of ten"; "I did a couple" is a count
_HEDGING = frozenset({"oh", "well", "yeah", "yes", "so", "okay", "ok", "maybe", "probably", "just"})
RATING_LEADS = frozenset(
    {"a", "an", "say", "about", "around", "maybe", "probably", "perhaps", "give", "rate"}
    | {"rated", "call", "score", "roughly", "approximately", "solid"}
)
_TAILS = (
    ("i", "think"),
    ("i", "guess"),
    ("i", "suppose"),
    ("i", "reckon"),
    ("i", "would", "say"),
    ("or", "so"),
    ("ish",),
    ("maybe",),
    ("probably",),
    ("really",),
    ("then",),
    ("tops",),
    ("max",),
    ("at", "most"),
    ("at", "a", "push"),
    ("at", "best"),
)


def _rating_slot(tokens: list[str], i: int) -> bool:
    """The homophone at ``i`` stands where a rating would: before a scale ("ate out of
    ten"), or after a lead that asks for a number and at the end of its clause ("maybe a
    ate", "i'd say a for", "a fore or so"), or as the partner of a number in a range
    ("three or for"), or as the whole clause ("Tree.")."""
    if _scale(tokens, i + 1) is not None:
        return True
    heard = confusions()
    if tokens[i] in _COUNTS or tokens[i] in heard.before_scale:
        return False  # "a couple out of ten"; "I did a couple" is a count; "a fine" is fine
    j = i + 1
    ends = j >= len(tokens) or tokens[j] in CLAUSE_BREAKS
    ends = ends or any(tuple(tokens[j : j + len(t)]) == t for t in _TAILS)
    ends = ends or (
        tokens[j : j + 1] in (["or"], ["to"])
        and j + 1 < len(tokens)
        and number_value(tokens[j + 1]) is not None
    )
    if not ends:
        return False
    prev = tokens[i - 1] if i > 0 else ""
    if tokens[i] in heard.common:
        return prev in ("a", "an")  # "a then"; not "and then", "about then"
    if prev in ("or", "to", "and") and i > 1 and number_value(tokens[i - 2]) is not None:
        return True  # "three or for"
    if tokens[j : j + 1] in (["or"], ["to"]) and j + 1 < len(tokens):
        partner = j + 1
        if number_value(tokens[partner]) is not None and (
            partner + 1 >= len(tokens) or tokens[partner + 1] in CLAUSE_BREAKS
        ):
            return True  # "to or three"
    if (
        prev in ("a", "an")
        and tokens[i] in heard.everyday
        and not _asks_for_a_rating(tokens, i - 1)
    ):
        return False  # "my grandson planted a tree": a thing, not a score
    if prev in RATING_LEADS or (prev in ("a", "an", "it") and tokens[i - 2 : i - 1] == ["like"]):
        return True
    if tokens[i] not in heard.everyday and prev in RATING_WORDS:
        return True
    start, end = span_around(tokens, i, CLAUSE_BREAKS)
    if tokens[i] in heard.everyday:  # "for, I think", "um, to": nothing but a hedge before it
        return all(t in _HEDGING for t in tokens[start:i])
    others = [t for k, t in enumerate(tokens[start:end], start) if k != i]
    return all(t in FILLERS for t in others)


# Before "a" + an everyday form, these keep it a rating: "it was a for", "i'd say a to",
# "felt like a won"; any other word makes it a thing ("planted a tree", "won a free").
_BEFORE_ARTICLE = frozenset({"felt", "feel", "feels", "found", "seemed", "rate", "call", "go"})


def _asks_for_a_rating(tokens: list[str], article: int) -> bool:
    """The words before the article at ``article`` ask for a rating (or there are none)."""
    before = tokens[article - 1] if article > 0 else ""
    return (
        not before
        or before in CLAUSE_BREAKS
        or before in RATING_WORDS
        or before in FILLERS
        or before in _BEFORE_ARTICLE
    )


def _read_number(tokens: list[str], i: int) -> tuple[float, int] | None:
    """A number at ``i`` (with "and a half" / "point five"), and the index after it."""
    value = number_value(tokens[i])
    if value is None:
        heard = _COUNTS.get(tokens[i], confusions().numbers.get(tokens[i]))
        if heard is not None and _rating_slot(tokens, i):
            value = heard
    if value is None:
        return None
    j = i + 1
    if tokens[j : j + 3] == ["and", "a", "half"]:
        value, j = value + 0.5, j + 3
    elif tokens[j : j + 2] == ["point", "five"]:
        value, j = value + 0.5, j + 2
    return value, j


def _scale(tokens: list[str], j: int) -> tuple[float, int] | None:
    """A scale after a number: "out of ten", "/10"; returns (scale, index after)."""
    if tokens[j : j + 2] in (["out", "of"], ["out", "a"]) and j + 2 < len(tokens):
        k = j + 2  # "out a ten": the recogniser's "out of"
    elif tokens[j : j + 1] in (["over"], ["from"], ["of"]) and j + 1 < len(tokens):
        k = j + 1  # "7 over 10", "six from ten"
    elif tokens[j : j + 1] == ["/"] and j + 1 < len(tokens):
        k = j + 1
    else:
        return None
    scale = number_value(tokens[k])
    if scale is None and confusions().numbers.get(tokens[k]) == 10.0:
        scale = 10.0  # "out of then", "out of tin": ten misheard where only a scale stands
    return (scale, k + 1) if scale in _SCALES else None


def _rating_after(tokens: list[str], j: int) -> bool:
    """A rating phrase follows: "a three at a push", "seven at most"."""
    return any(tuple(tokens[j : j + len(a)]) == a for a in _AFTER_RATING)


# A number right after these is a count ("I did eight", "managed ten"); one that ends its
# clause after these is the answer ("halfway so five", "I'd go six").
_COUNT_VERBS = frozenset({"did", "done", "managed", "finished", "completed", "counted"})
_CONCLUDING = frozenset({"so", "then", "go", "yeah", "well"})


def _in_context(tokens: list[str], i: int, j: int) -> bool:
    start, end = span_around(tokens, i, CLAUSE_BREAKS)
    before = tokens[max(start, i - 3) : i]
    if i > 0 and tokens[i - 1] in _COUNT_VERBS:
        return False  # "I did eight", "managed ten": a count
    if any(w in RATING_WORDS for w in before):
        return True
    if j == end and i > start and tokens[i - 1] in _CONCLUDING:
        return True  # "halfway, so five", "I'd go six": the answer, last
    rest = tokens[j : min(end, j + 2)]
    if rest and rest[0] in {"maybe", "probably", "i", "or", "to", "ish"}:
        return True
    if _rating_after(tokens, j):
        return True
    # The whole clause is the number, give or take fillers: "Oh, nine." "Six or seven."
    others = [t for k, t in enumerate(tokens[start:end], start) if not (i <= k < j)]
    return all(t in FILLERS or number_value(t) is not None for t in others)


def find_ratings(tokens: list[str]) -> list[Rating]:
    """Every rating in ``tokens``; "X or Y", "X to Y" and "between X and Y" give one."""
    cues = lexicon().cues
    found: list[Rating] = []
    i = 0
    while i < len(tokens):
        read = _read_number(tokens, i)
        if read is None:
            i += 1
            continue
        value, j = read
        word = tokens[i]
        nxt = tokens[j] if j < len(tokens) else ""
        prev = tokens[i - 1] if i > 0 else ""
        scale = _scale(tokens, j)
        if tokens[j : j + 1] == ["percent"] and value <= 100:
            # "about 60 percent", "80%": a share of the most they could do
            value, j, scale = value / 10.0, j + 1, (100.0, j + 1)
        elif scale is not None:
            # "eleven out of ten" is the top of the scale, said with feeling
            value, j = min(10.0, value * 10.0 / scale[0]), scale[1]
        elif (
            (nxt in UNITS and not _rating_after(tokens, j))
            or value > 10
            or (word == "one" and (prev in _ONE_BEFORE or prev in cues))
        ):
            i = j
            continue
        if scale is None and not _in_context(tokens, i, j):
            i = j
            continue
        # A range: "six or seven", "3 to 4", "between a 3 and a 4".
        k = j
        if k < len(tokens) and tokens[k] in {"or", "to", "and"}:
            k2 = k + 1 + (tokens[k + 1 : k + 2] in (["a"], ["an"]))
            other = _read_number(tokens, k2) if k2 < len(tokens) else None
            if other is not None and other[0] <= 10 and abs(other[0] - value) <= 3:
                value, j = (value + other[0]) / 2, other[1]
        before = tokens[max(0, i - 4) : i]
        if any(w in ("not", "no") for w in before):
            pass  # "no more than a four": at most four
        elif any(w in _BELOW for w in before):
            value -= 0.5  # "less than a 2", "under 3"
        elif any(w in _ABOVE for w in before):
            value += 0.5  # "more than a 7", "over 8"
        if on_borg_scale(value):
            lead = i  # show the hedge too: "about a six", not just "six"
            while lead > max(0, i - 3) and tokens[lead - 1] in RATING_WORDS:
                lead -= 1
            found.append(Rating(value, " ".join(tokens[lead:j]), i, j))
        i = j
    return found

"""Recogniser confusions of CR10 numbers and words (issue 26): a validated data file, read
only where a rating stands; and the other transcript rules of this round (hedges before a
cue, requests, pain read apart). Inputs are written by hand, not taken from a labelled set."""

from __future__ import annotations

from pathlib import Path

import pytest

from physio_dsl.errors import InvalidDocument
from physio_dsl.perception import OfflineInterpreter
from physio_dsl.perception._data import data_file
from physio_dsl.perception.confusions import confusions, load_confusions
from physio_dsl.perception.speech import fix_misheard
from physio_dsl.perception.text import tokenize

RULES = OfflineInterpreter()
SHIPPED = data_file("confusions.yaml").read_text(encoding="utf-8")


def score(text: str) -> float | None:
    return RULES.interpret(text).score


def _problem(tmp_path: Path, old: str, new: str) -> str:
    assert old in SHIPPED, old
    path = tmp_path / "confusions.yaml"
    path.write_text(SHIPPED.replace(old, new, 1), encoding="utf-8")
    with pytest.raises(InvalidDocument) as info:
        load_confusions(path)
    return str(info.value)


def test_the_shipped_file_maps_each_number_word_from_its_sounds() -> None:
    heard = confusions()
    # One form per number, from its sound: a homophone or a rhyme.
    expected = {"won": 1, "to": 2, "tree": 3, "for": 4, "fife": 5, "sex": 6, "heaven": 7}
    expected |= {"ate": 8, "nein": 9, "tin": 10}
    assert {f: heard.numbers[f] for f in expected} == expected
    assert heard.words[("mother", "rate")] == ("moderate",)
    assert heard.words[("some", "what")] == ("somewhat",)
    assert {"for", "to", "won"} <= heard.everyday and "then" in heard.common


@pytest.mark.parametrize(
    ("old", "new", "said"),
    [
        ("  six: [sex,", "  six: [seven, sex,", "'seven' is a number word"),
        ("  six: [sex,", "  six: [for, sex,", "'for' is also listed under numbers: four"),
        ("  hart: hard\n", "  hart: hart\n", "means itself"),
        ("common: [then]", "common: [then, thence]", "'thence'"),
        ("common: [then]", "common: [then, for]", "both everyday and common"),
        ("before_scale: [fine]", "before_scale: [fine, then]", "both common and before_scale"),
        ("  ten: [", "  eleven: [", "eleven"),
        ("  wheat: weak\n", "  wheat: weak\n  for: four\n", "'for'"),
    ],
)
def test_a_bad_confusion_is_rejected_naming_it(
    tmp_path: Path, old: str, new: str, said: str
) -> None:
    assert said in _problem(tmp_path, old, new)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("um i'd say a fore", 4),  # after "a", "i'd say"
        ("about a too i think", 2),  # after "about a", before a hedge
        ("maybe a won", 1),
        ("like a ate", 8),  # after "like a"
        ("nein out of ten", 9),  # before a scale
        ("ten out of then", 10),  # the scale itself misheard
        ("hmm tree", 3),  # the whole short answer
        ("sex i think", 6),
        ("a hive out of ten", 5),
        ("a fine out of ten", 5),  # "fine" only before a scale
        ("about a fine", 3),  # elsewhere it is the word of the scale: moderate
        ("probably a mine", 9),
        ("for no wait a five", 5),  # a repair after a misheard number
        ("six out a ten", 6),  # the scale's "of" misheard
    ],
)
def test_misheard_numbers_in_rating_positions(text: str, expected: float) -> None:
    assert score(text) == expected


@pytest.mark.parametrize(
    "text",
    [
        "my grandson planted a tree",  # "a tree" after a verb: a thing
        "and then what do we do",  # "then" only after "a" or before a scale
        "i won the raffle yesterday",
        "what is that for",
        "the dog was sick",
        "is it mine",
    ],
)
def test_misheard_number_forms_elsewhere_stay_words(text: str) -> None:
    assert score(text) is None


@pytest.mark.parametrize(
    ("heard", "meant"),
    [
        ("mother rate", "moderate"),  # a short answer
        ("i would say modern rate", "i would say moderate"),  # after a rating lead
        ("very like", "very light"),  # an everyday form at the end of its clause
        ("it felt like", "it felt light"),
        ("pretty wrong", "pretty strong"),
        ("it was very hired", "it was very hard"),
        ("max a mall", "maximal"),
        ("knot thing at all", "nothing at all"),  # completes a lexicon phrase
        ("mode rate", "moderate"),
        ("it was sum what hard", "it was somewhat hard"),
    ],
)
def test_misheard_scale_words_are_fixed_where_they_fit(heard: str, meant: str) -> None:
    assert fix_misheard(tokenize(heard)) == meant.split()


@pytest.mark.parametrize(
    "kept",
    [
        "very like a five",  # "like" before more words is itself
        "i like it",
        "something went wrong",
        "i was hired",
        "moderately hard",  # "moderately" says how hard
        "the mother rang",
    ],
)
def test_everyday_forms_are_left_where_they_are_words(kept: str) -> None:
    assert fix_misheard(tokenize(kept)) == kept.split()


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("not sure moderate maybe", 3),  # "not sure" hedges, it does not deny "moderate"
        ("i don't know moderate i guess", 3),
        ("i don't know, it wasn't hard", 2),  # a denial after the hedge still denies
    ],
)
def test_a_hedge_before_a_cue_does_not_deny_it(text: str, expected: float) -> None:
    assert score(text) == expected


@pytest.mark.parametrize("text", ["can we stop", "could we have a break", "can i have a drink"])
def test_a_request_is_no_exertion(text: str) -> None:
    assert score(text) is None


@pytest.mark.parametrize(
    ("text", "expected"), [("i need a break", 6), ("can we stop i am exhausted", 7)]
)
def test_a_need_said_or_a_cue_beside_a_request_still_counts(text: str, expected: float) -> None:
    assert score(text) == expected

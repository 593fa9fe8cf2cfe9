"""Exertion from what a recogniser writes (issue 26): hesitations and stutters, misheard CR10
words, number homophones in rating positions only, self-corrections, n-best voting.

Expected scores are the CR10 values of the words meant, worked out by hand from the
lexicon's anchors (hard 5, very hard 7, very light 1, moderate 3, somewhat hard 4)."""

from __future__ import annotations

import pytest

from physio_dsl.perception import interpret_exertion
from physio_dsl.perception.nbest import interpret_nbest, vote
from physio_dsl.perception.offline import OfflineInterpreter
from physio_dsl.perception.reading import ExertionReading
from physio_dsl.perception.speech import after_repair, fix_misheard, strip_disfluencies
from physio_dsl.perception.text import tokenize

RULES = OfflineInterpreter()


def score(text: str) -> float | None:
    return RULES.interpret(text).score


@pytest.mark.parametrize(
    ("heard", "meant"),
    [
        ("um it was uh hard", "it was hard"),
        ("it was it was hard", "it was hard"),
        ("i i am tired", "i am tired"),
        ("a a six", "a six"),
        ("you know it was fine", "it was fine"),
    ],
)
def test_hesitations_and_stutters_are_dropped(heard: str, meant: str) -> None:
    assert strip_disfluencies(tokenize(heard)) == meant.split()


@pytest.mark.parametrize(
    "kept", ["very very hard", "so so", "do you know the time", "you know what it was hard"]
)
def test_meant_repeats_and_questions_are_kept(kept: str) -> None:
    assert strip_disfluencies(tokenize(kept)) == kept.split()


@pytest.mark.parametrize(
    ("heard", "meant"),
    [
        ("it was quite heart", "it was quite hard"),  # after a degree word
        ("it felt moderator", "it felt moderate"),  # after a linking verb
        ("it was heart work", "it was hard work"),  # completes a lexicon phrase
        ("vary heart", "very hard"),  # a degree word before a misheard cue
        ("extremely week", "extremely weak"),
        ("peace of cake", "piece of cake"),
    ],
)
def test_misheard_words_are_fixed_where_the_word_fits(heard: str, meant: str) -> None:
    assert fix_misheard(tokenize(heard)) == meant.split()


@pytest.mark.parametrize(
    "kept", ["my heart is pounding", "the heart of it", "a week ago", "i saw the nurse"]
)
def test_a_misheard_form_is_left_where_it_is_a_word(kept: str) -> None:
    assert fix_misheard(tokenize(kept)) == kept.split()


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("i'd say a for", 4),
        ("about a to", 2),
        ("maybe a ate", 8),
        ("i would say won", 1),
        ("ate out of ten", 8),
        ("a tree out of ten", 3),
        ("three or for", 3.5),  # a range with a misheard partner: the middle
        ("to or three", 2.5),
        ("for, i think", 4),
    ],
)
def test_number_homophones_in_rating_positions(text: str, expected: float) -> None:
    assert score(text) == expected


@pytest.mark.parametrize(
    "text",
    ["i'd like to", "i won", "what's that for", "me too", "i ate before", "i did a couple"],
)
def test_homophones_elsewhere_are_words(text: str) -> None:
    assert score(text) is None


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("a five no sorry a six", 6),
        ("seven i mean six", 6),
        ("four actually make that five", 5),
        ("i said four but actually five", 5),
        ("it was hard no actually it was okay", 3),  # okay: moderate
        ("light no very light", 1),  # restated: "no" corrects
        ("it was very hard well hard not very hard", 5),
    ],
)
def test_a_self_correction_takes_the_later_reading(text: str, expected: float) -> None:
    reading = RULES.interpret(text)
    assert reading.score == expected
    assert reading.evidence[0].startswith("read after the correction")


def test_no_before_a_cue_is_a_negation_not_a_correction() -> None:
    says = lambda tokens: bool(RULES.interpret(" ".join(tokens)).score is not None)  # noqa: E731
    words, marker = after_repair(tokenize("hard no pain"), says)
    assert marker is None and words == ["hard", "no", "pain"]


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("hmm yeah no it was it was very easy", 1),  # "no" before a clause: an answer
        ("no pain felt good pretty easy", 2),  # "no" is used up by "pain"
        ("uh no nothing i didn't feel anything at all", 0.5),
    ],
)
def test_negation_in_unpunctuated_transcripts(text: str, expected: float) -> None:
    assert score(text) == expected


def test_two_hypotheses_agreeing_outvote_the_first() -> None:
    hyps = [("i would say a floor", 0.4), ("i would say a four", 0.35), ("i'd say a four", 0.25)]
    reading = interpret_nbest(hyps, RULES)
    assert reading.score == 4  # 0.6 of the weight reads 4, 0.4 reads nothing
    assert "n-best: 2 of 3 hypotheses agree" in reading.evidence[-1]
    assert "read from 'i would say a four'" in reading.evidence[-1]


def test_a_stray_alternative_does_not_outvote_an_off_topic_answer() -> None:
    hyps = [("where is my wife", 0.5), ("where is my knife", 0.3), ("wear is my wife", 0.2)]
    assert interpret_nbest(hyps, RULES).score is None


def test_hypotheses_that_disagree_are_asked_again() -> None:
    # 5 (0.45) against 9 (0.4) and "fine" 3 (0.15): no reading has half the weight.
    hyps = [("about a five", 0.45), ("about a nine", 0.4), ("about a fine", 0.15)]
    assert interpret_nbest(hyps, RULES).score is None


def test_without_confidences_the_rank_weighs() -> None:
    readings = [ExertionReading(5.0), ExertionReading(8.0), ExertionReading(8.0)]
    # by rank 1, 1/2, 1/3: the 5 has 1 of 11/6, the two 8s together 5/6 of it
    won, share = vote(readings, [1.0, 0.5, 1 / 3])
    assert won == 0 and share == pytest.approx(6 / 11)
    fours = [("four", None), ("four", None), ("four", None)]
    assert interpret_exertion("eight", "rules", alternatives=fours).score == 4  # 1 vs 1.08


def test_one_hypothesis_is_read_as_it_is() -> None:
    assert interpret_exertion("about a six", "rules", alternatives=[]).score == 6
    alone, read = interpret_nbest([("about a six", None)], RULES), RULES.interpret("about a six")
    assert (alone.score, alone.evidence, alone.source) == (read.score, read.evidence, "rules")

"""The offline interpreter on wording it was not written from: typos, dialects, non-native
phrasing, denials, and off-topic chatter with strong words in it."""

from __future__ import annotations

import pytest

from physio_dsl.perception import interpret_exertion
from physio_dsl.perception.spelling import correct, damerau_levenshtein, vocabulary
from physio_dsl.perception.text import tokenize


def score(text: str) -> float | None:
    return interpret_exertion(text).score


@pytest.mark.parametrize(
    ("typed", "meant"),
    [
        ("exhuasted", "exhausted"),
        ("dificult", "difficult"),
        ("verry", "very"),
        ("knackerd", "knackered"),
        ("comfortabel", "comfortable"),
        ("soooo", "so"),
        ("tiiired", "tired"),
        ("painfull", "painful"),
        ("strenous", "strenuous"),
    ],
)
def test_a_slip_is_read_as_the_word_meant(typed: str, meant: str) -> None:
    assert correct(typed) == meant


@pytest.mark.parametrize(
    "word", ["tried", "sure", "painfully", "hardly", "lights", "your", "cant", "more", "weeks"]
)
def test_a_real_word_is_never_corrected(word: str) -> None:
    assert correct(word) == word


def test_the_vocabulary_and_the_distance() -> None:
    assert {"exhausted", "knackered", "shoulder", "seven"} <= vocabulary()
    assert damerau_levenshtein("exhuasted", "exhausted") == 1  # a swap is one slip
    assert damerau_levenshtein("hard", "hard") == 0
    assert damerau_levenshtein("easy", "eazy") == 1


@pytest.mark.parametrize(
    ("text", "tokens"),
    [
        ("didnt hurt", ["did", "not", "hurt"]),
        ("im beat", ["i", "am", "beat"]),
        ("its ok", ["it", "is", "ok"]),
        ("seven outta ten", ["seven", "out", "of", "ten"]),
        ("hard af", ["hard", "as", "hell"]),
    ],
)
def test_typed_forms_are_normalised(text: str, tokens: list[str]) -> None:
    assert tokenize(text) == tokens


@pytest.mark.parametrize(
    ("text", "low", "high"),
    [
        # typos and missing apostrophes
        ("Realy tough", 6, 8),
        ("wasnt that bad tbh", 2, 4),
        ("Exausted now", 6, 8),
        ("a bit tierd", 3, 5),
        ("Sooo easy", 0.5, 2),
        # regional fatigue and ease idioms
        ("I'm completely banjaxed.", 7, 9),
        ("Buggered, to be honest.", 6, 8),
        ("I'm cooked after that one.", 6, 8),
        ("Ah sure it was grand.", 2, 4),
        ("Fresh as a daisy, could go again.", 0.5, 2),
        ("That nearly did me in.", 7, 9),
        # non-native phrasing
        ("For me was very heavy.", 6, 8),
        ("It is little bit difficult for me.", 3, 5),
        ("No difficult, is easy.", 1, 3),
        ("My knee is paining.", 4, 6),
        # intensity words
        ("Crazy hard.", 6, 8),
        ("Mildly tiring.", 3, 5),
        ("Hard as hell.", 6, 8),
        # denials
        ("Tough? Not really.", 2, 3),
        ("Not hard, not easy.", 3, 3),
        ("Didn't even break a sweat.", 0.5, 2),
        ("I can't say it didn't hurt.", 4, 6),  # a denied denial
        ("I wouldn't say it wasn't hard.", 4, 5),
        # contrast: what follows "but" counts most
        ("Sore, but it was easy enough.", 2, 2),  # the pain read apart: easy
        # numbers in speech-recognition spelling, and scales
        ("ate out of ten", 8, 8),
        ("6 over 10", 6, 6),
        ("I'd go with 7.", 7, 7),
        ("Sevn out of ten.", 7, 7),
        # two neighbouring ratings left open, and a correction
        ("Maybe a 6, maybe a 7.", 6.5, 6.5),
        ("Six. No, seven.", 7, 7),
        ("A three at a push.", 3, 3),
        ("A couple out of ten.", 2, 2),
        ("About 60 percent.", 6, 6),
        ("80%", 8, 8),
        ("Less than a 2.", 1, 2),
        ("No more than a four.", 4, 4),
        ("Number five.", 5, 5),
        ("Light to moderate.", 2, 3),
        ("Two at the very most.", 2, 2),
        ("Four and no more.", 4, 4),
        ("Very weak, hardly felt it.", 0.5, 1),  # the CR10 word, not the patient
        ("I'm so done.", 6, 8),
        ("I need a proper rest.", 6, 8),
        # "nowhere near" and "barely" deny
        ("Nowhere near my limit.", 1, 3),
        ("It barely hurt.", 1, 3),
        # comparisons with something else named are still about the exercise
        ("Easier than walking the dog.", 1, 3),
        # inflected cue words
        ("My calf is throbbing.", 4, 6),
        ("The tiredness is setting in.", 4, 6),
    ],
)
def test_unseen_wording_lands_near_the_label(text: str, low: float, high: float) -> None:
    value = score(text)
    assert value is not None and low <= value <= high, (text, value)


@pytest.mark.parametrize(
    "text",
    [
        "The match last night was terrible.",
        "Our rugby team were brutal on Saturday.",
        "My granddaughter is exhausting, she never sits still.",
        "The traffic coming in was a nightmare.",
        "Dreadful weather, it's awful out there.",
        "My son has a really hard job.",
        "That film was so heavy.",
        "It's hard to find a parking space here.",
        "The crossword was too easy today.",
        "Are you tired, robot?",
        "The neighbour's cat is a pain.",
        "It's been a hard week.",
        "I'm so tired of the news.",
        "Lovely to see you.",
        "Is that machine broken?",
        "Easy come, easy go.",
    ],
)
def test_strong_words_about_something_else_are_off_topic(text: str) -> None:
    assert score(text) is None


@pytest.mark.parametrize(
    ("text", "low", "high"),
    [
        ("That was harder than a game of golf.", 4, 6),
        ("Knackered. My grandson would have loved it though.", 6, 8),
        ("These exercises are a nightmare, worse than the traffic.", 5, 7),
        ("It was hard to keep going.", 4, 6),
        ("Easier this week.", 1, 3),
        ("Tired, I had a long day.", 4, 6),
        ("Tiring, but the weather is lovely.", 4, 6),
        ("I'm shattered, time for a cup of tea.", 6, 8),
        ("The robot made it easy.", 1, 3),
        ("My wife says I look exhausted.", 6, 8),
    ],
)
def test_the_exercise_named_with_other_things_still_counts(
    text: str, low: float, high: float
) -> None:
    value = score(text)
    assert value is not None and low <= value <= high, (text, value)

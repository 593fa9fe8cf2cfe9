"""The offline exertion interpreter against the paper's examples and the CR10 anchors."""

from __future__ import annotations

import pytest

from physio_dsl.errors import PhysioError
from physio_dsl.perception import ExertionReading, interpret_exertion, make_interpreter
from physio_dsl.perception.numbers import find_ratings
from physio_dsl.perception.offline import round_score
from physio_dsl.perception.text import tokenize


def score(text: str) -> float | None:
    return interpret_exertion(text).score


@pytest.mark.parametrize(
    ("text", "paper"),
    [
        ("That felt fine.", 3),
        ("That was a little difficult.", 4),
        ("Still painful and I could do with a drink.", 7),
    ],
)
def test_the_papers_examples(text: str, paper: float) -> None:
    reading = interpret_exertion(text)
    assert reading.score is not None and abs(reading.score - paper) <= 1
    assert reading.evidence


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("Nothing at all.", 0),
        ("Very, very light.", 0.5),
        ("Very light.", 1),
        ("Light.", 2),
        ("Moderate.", 3),
        ("Somewhat hard.", 4),
        ("Hard.", 5),
        ("Very hard.", 7),
        ("Maximal.", 10),
    ],
)
def test_cr10_verbal_anchors(text: str, expected: float) -> None:
    assert score(text) == expected


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("about a six", 6),
        ("7 out of 10", 7),
        ("I'd give it a 4/10", 4),
        ("Maybe five.", 5),
        ("Oh, nine.", 9),
        ("8", 8),
        ("six or seven", 6.5),
        ("between a 3 and a 4", 3.5),
        ("four and a half", 4.5),
        ("15 out of 20", 7.5),
        ("a two, really easy", 2),
        ("first I thought a three, no, say a five", 5),
    ],
)
def test_numbers_in_words_and_digits(text: str, expected: float) -> None:
    assert score(text) == expected


@pytest.mark.parametrize(
    "text",
    ["I did 6 reps", "can I do another one", "see you at 3 o'clock", "12 more minutes"],
)
def test_numbers_that_are_not_ratings(text: str) -> None:
    assert find_ratings(tokenize(text)) == []


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("a little tired", 4),
        ("a bit hard", 4),
        ("really hard", 7),
        ("extremely hard", 9),
        ("very very hard", 8),
        ("quite easy", 2),
        ("very easy", 1),
        ("extremely easy", 0.5),
        ("too easy", 1),
        ("very painful", 7),
    ],
)
def test_intensity_modifiers(text: str, expected: float) -> None:
    assert score(text) == expected


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("not too bad", 3),
        ("It wasn't hard.", 2),
        ("not too hard", 3),
        ("That wasn't too difficult.", 3),
        ("It didn't hurt at all.", 2),
        ("Not easy.", 4),
        ("No pain, felt good.", 2),
        ("nothing too strenuous", 3),
    ],
)
def test_negation(text: str, expected: float) -> None:
    assert score(text) == expected


@pytest.mark.parametrize(
    ("text", "low", "high"),
    [
        ("That was painful.", 5, 7),
        ("I'm exhausted.", 6, 8),
        ("I'm tired.", 4, 6),
        ("I need a rest.", 5, 7),
        ("I need a drink.", 4, 6),
        ("I could do more.", 1, 2),
        ("I could keep going for ages.", 0.5, 2),
        ("I can't do any more.", 7, 9),
    ],
)
def test_pain_and_fatigue_cues(text: str, low: float, high: float) -> None:
    value = score(text)
    assert value is not None and low <= value <= high


def test_a_second_kind_of_strain_adds_up() -> None:
    painful, drink = score("It's painful."), score("I need a drink.")
    both = score("It's painful and I need a drink.")
    assert painful is not None and drink is not None and both is not None
    assert both > max(painful, drink)


def test_but_sets_a_milder_cue_against_a_harder_one() -> None:
    assert score("Challenging.") == 5
    assert score("Challenging but manageable.") == 4


@pytest.mark.parametrize(
    "text",
    [
        "What time is it?",
        "Where is my wife?",
        "ksshh krrrr",
        "[inaudible]",
        "",
        "   ",
        "Is it raining outside?",
        "uh hmm",
    ],
)
def test_off_topic_answers_give_none(text: str) -> None:
    reading = interpret_exertion(text)
    assert reading == ExertionReading(None, [])


def test_evidence_names_the_cue_used() -> None:
    reading = interpret_exertion("It was very hard.")
    assert reading.score == 7
    assert reading.evidence == ["'very hard' (effort) = 7"]
    rating = interpret_exertion("I'd say about a six")
    assert rating.evidence == ["rating 'say about a six' = 6"]


def test_scores_stay_on_the_cr10_grid() -> None:
    assert [round_score(v) for v in (-1, 0, 0.2, 0.74, 0.76, 2.5, 9.6, 14)] == [
        0,
        0,
        0.5,
        0.5,
        1,
        3,
        10,
        10,
    ]


def test_custom_interpreter_object_and_unknown_name() -> None:
    class Always:
        name = "always"

        def interpret(self, text: str) -> ExertionReading:
            return ExertionReading(6.0, [f"len {len(text)}"])

    assert interpret_exertion("abc", Always()) == ExertionReading(6.0, ["len 3"])
    with pytest.raises(PhysioError, match="unknown exertion interpreter 'gpt'"):
        make_interpreter("gpt")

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


def test_pain_beside_a_need_adds_nothing_to_it() -> None:
    # Pain is read apart (issue 26): beside words of their own it adds nothing to them;
    # alone it is all there is, and read as the effort.
    painful, drink = score("It's painful."), score("I need a drink.")
    both = score("It's painful and I need a drink.")
    assert painful is not None and drink is not None
    assert both == drink


def test_a_second_kind_of_strain_adds_up() -> None:
    tough, drink = score("That was tough."), score("I need a drink.")
    both = score("That was tough and I need a drink.")
    assert tough is not None and drink is not None and both is not None
    assert both > max(tough, drink)


def test_but_sets_a_milder_cue_against_a_harder_one() -> None:
    assert score("Challenging.") == 4  # the scale's "somewhat hard"
    assert score("Challenging but manageable.") == 4  # still over moderate
    assert score("Tiring but manageable.") == 4
    assert score("Easy at first but hard by the end.") == 5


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
    assert (reading.score, reading.evidence) == (None, [])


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

    # A reading names the interpreter that read it.
    assert interpret_exertion("abc", Always()) == ExertionReading(6.0, ["len 3"], "always")
    with pytest.raises(PhysioError, match="unknown exertion interpreter 'gpt'"):
        make_interpreter("gpt")


# --- Wider understanding (issue 11). Hand-written development sentences, none of them from
# either labelled answers file; expected scores follow the CR10 anchors.


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("Extremely weak.", 0.5),
        ("Barely noticeable.", 0.5),
        ("Weak.", 2),
        ("Somewhat strong.", 4),
        ("It was strong.", 5),
        ("That was very strong.", 7),
        ("Extremely strong.", 10),
        ("Nearly maximal.", 9),
        ("Maximum effort.", 10),
        ("No exertion whatsoever.", 0),
    ],
)
def test_borg_cr10_own_words(text: str, expected: float) -> None:
    assert score(text) == expected


def test_weak_about_the_patient_is_fatigue() -> None:
    assert score("My arms feel weak.") == 5
    assert score("A weak effort.") == 2


@pytest.mark.parametrize(
    ("text", "low", "high"),
    [
        ("That took it out of me.", 6, 8),
        ("There's nothing left in the tank.", 7, 9),
        ("I'm flagging now.", 5, 7),
        ("I could do with a sit down.", 5, 7),
        ("I couldn't have done a single one more.", 8, 10),
        ("A bit taxing.", 3, 5),
        ("I'm running on fumes.", 6, 8),
        ("I'm dog tired.", 6, 8),
        ("That was an uphill battle.", 4, 6),
        ("Phew, I'm panting.", 5, 7),
        ("It was a walk in the park.", 0.5, 1),
        ("Nothing to it.", 0.5, 2),
        ("Plain sailing.", 0.5, 2),
        ("Didn't break a sweat.", 0.5, 2),
        ("I've got plenty left.", 1, 2),
        ("One more would have killed me.", 8, 10),
    ],
)
def test_idioms_of_effort_and_fatigue(text: str, low: float, high: float) -> None:
    value = score(text)
    assert value is not None and low <= value <= high, value


@pytest.mark.parametrize(
    ("text", "low", "high"),
    [
        ("My shoulder's throbbing after that.", 4, 6),
        ("My hip is giving me gyp.", 5, 7),
        ("My wrist is playing up a bit.", 4, 6),
        ("There's a shooting pain down my arm.", 5, 7),
        ("My elbow is in agony.", 8, 10),
        ("Just a little niggle in my back.", 3, 4),
        ("Slight tingling in my fingers.", 3, 4),
        ("My thighs are burning like mad.", 5, 7),
    ],
)
def test_pain_and_body_part_complaints(text: str, low: float, high: float) -> None:
    value = score(text)
    assert value is not None and low <= value <= high, value


@pytest.mark.parametrize(
    ("text", "low", "high"),
    [
        ("It hurt less than last week.", 2, 4),
        ("Harder than last week.", 4, 6),
        ("Way harder than last time.", 5, 6),
        ("Much easier than before.", 2, 3),
        ("The same as last week.", 3, 3),
        ("Not as tough as yesterday.", 2, 3),
        ("Less tiring than the first set.", 2, 4),
    ],
)
def test_comparisons_stay_away_from_the_extremes(text: str, low: float, high: float) -> None:
    value = score(text)
    assert value is not None and low <= value <= high, value


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("Hard to say really, fine I think.", 3),
        ("Not sure. A bit tough.", 4),
        ("I wouldn't say it was difficult.", 2),
        ("Not the hardest.", 3),
        ("It wasn't the easiest.", 4),
        ("Nothing I can't handle.", 2),
        ("I suppose it was a little tiring.", 4),
        ("Tiredish.", 4),
    ],
)
def test_negation_and_hedges(text: str, expected: float) -> None:
    assert score(text) == expected


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("Fiveish.", 5),
        ("A 3-ish.", 3),
        ("I'd put that at a four.", 4),
        ("Nine on the scale.", 9),
        ("Six for me.", 6),
        ("Two out of ten at the most.", 2),
        ("Eight out of 10.", 8),
        ("Seven or so.", 7),
    ],
)
def test_more_rating_forms(text: str, expected: float) -> None:
    assert score(text) == expected


@pytest.mark.parametrize(
    ("text", "low", "high"),
    [
        ("I'm whacked.", 6, 8),
        ("I'm knackered, mate.", 6, 8),
        ("Totally beat.", 7, 9),
        ("Proper hard graft, that.", 5, 7),
        ("That was no joke.", 4, 6),
        ("Easy peasy.", 0.5, 1),
        ("No biggie.", 1, 2),
        ("Can't complain.", 3, 3),
        ("I'm burnt out.", 6, 8),
        ("That was wicked hard.", 6, 8),
    ],
)
def test_british_and_american_colloquial(text: str, low: float, high: float) -> None:
    value = score(text)
    assert value is not None and low <= value <= high, value


@pytest.mark.parametrize(
    "text",
    [
        "Lunch was lovely today.",
        "Is the nurse nice?",
        "My son's car is great.",
        "I've got three dogs.",
        "The garden looks good.",
        "What's the robot called?",
    ],
)
def test_mild_words_about_something_else_are_off_topic(text: str) -> None:
    assert score(text) is None


def test_strong_cues_are_kept_in_an_answer_that_mentions_something_else() -> None:
    assert score("I'm exhausted, I need my tea.") == 7
    # A request to stop says what the patient wants, not how hard it was (issue 26): asked
    # again, not scored (tests/perception/test_confusions.py has the request rule).
    assert score("Can we stop?") is None


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("My shoulder is barking.", 4),  # a body part named, no known word: discomfort
        ("My knees.", 4),
        ("I'm sore as hell.", 6),  # an intensifier after the cue
        ("Eleven out of ten!", 10),  # past the top of the scale is the top
        ("I feel a bit dizzy.", 6),  # a symptom to stop for
        ("Phew!", 5),
        ("That was a lot harder than I thought.", 6),
        ("Sixish.", 6),
    ],
)
def test_fallbacks_and_forms_of_emphasis(text: str, expected: float) -> None:
    assert score(text) == expected


@pytest.mark.parametrize(
    "text", ["Where is my arm?", "My son broke his arm.", "English tea, please.", "Rubbish!"]
)
def test_no_false_cue_from_a_body_part_or_an_ish(text: str) -> None:
    assert score(text) is None


@pytest.mark.parametrize(
    ("text", "expected"), [("That was a hard one.", 5), ("An easy one, that.", 2), ("Oh, one.", 1)]
)
def test_one_after_a_cue_word_is_a_pronoun_not_a_rating(text: str, expected: float) -> None:
    assert score(text) == expected


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("I'm very exhausted.", 8),  # near the top already: one step is half a point
        ("Extremely knackered.", 8),
        ("Nothing to write home about.", 3),
        ("Barely anything.", 0.5),
        ("Could have carried on.", 2),
        ("I thought I'd collapse.", 9),
    ],
)
def test_intensifiers_near_the_top_and_more_everyday_forms(text: str, expected: float) -> None:
    assert score(text) == expected

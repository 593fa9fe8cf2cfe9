"""Comparisons with a described reference, denials taken back, symptoms adding up and mild
pain waved away, on wording written for these tests with hand-set Borg CR10 labels."""

from __future__ import annotations

import pytest

from physio_dsl.perception.offline import OfflineInterpreter

RULES = OfflineInterpreter()


@pytest.mark.parametrize(
    ("text", "label"),
    [
        # the reference's value, two points up or down
        ("Last week was a 5, today felt harder.", 7.0),
        ("That one was about a seven; this felt easier.", 5.0),
        ("Easier than Monday, and Monday was very hard.", 5.0),
        ("Harder than last time, which was already tough.", 7.0),
        # one point for "a bit", "slightly"
        ("The last set was a 4 and this one was slightly harder.", 5.0),
        # a comparison with no reference value stays where it was
        ("Harder than last week.", 5.0),
    ],
)
def test_comparison_with_a_reference(text: str, label: float) -> None:
    assert RULES.interpret(text).score == label


@pytest.mark.parametrize(
    ("text", "label"),
    [
        ("Not the hardest session ever, but close.", 8.0),
        ("It was not the hardest, but nearly.", 8.0),
        ("Wasn't hard.", 2.0),  # a plain denial is unchanged
    ],
)
def test_denial_taken_back(text: str, label: float) -> None:
    assert RULES.interpret(text).score == label


@pytest.mark.parametrize(
    ("text", "label"),
    [
        ("My legs are shaking and I'm out of breath.", 8.0),
        ("My shoulder is throbbing.", 5.0),  # one signal alone
    ],
)
def test_symptoms_add_up(text: str, label: float) -> None:
    assert RULES.interpret(text).score == label


@pytest.mark.parametrize(
    ("text", "label"),
    [
        ("A bit sore, nothing major.", 3.0),
        ("Slight ache in my wrist but fine otherwise.", 3.0),
        ("A bit sore.", 4.0),  # not waved away
    ],
)
def test_mild_pain_waved_away(text: str, label: float) -> None:
    assert RULES.interpret(text).score == label


def test_off_topic_comparison_still_abstains() -> None:
    assert RULES.interpret("Where is my wife?").score is None

"""``report.md`` opens with what each policy's numbers mean, worded from the run's own numbers.

Two contrived summaries with opposite outcomes (a policy that over-asks on a struggling day
and under-asks on a good day, and one that does the reverse) must be worded oppositely;
nothing here simulates (issue 15, item 11).
"""

from __future__ import annotations

from typing import Any

import pytest

from physio_dsl.report.markdown import report_markdown
from physio_dsl.report.meaning import meaning_paragraphs, reps_in_words
from tests.test_report_text import BELOW, _summary

PATTERNS = ("struggling_day", "linear_increase", "good_day")


def _by_day(
    summary: dict[str, Any], name: str, days: dict[str, tuple[float, float]], reward: float
) -> dict[str, Any]:
    """``summary`` with ``name``'s cells set to (instructed − baseline, PE) per pattern."""
    policy = next(p for p in summary["policies"] if p["name"] == name)
    policy["mean_episode_reward"] = reward
    for cell in policy["cells"]:
        diff, pe = days[cell["pattern"]]
        cell["mean_instructed_minus_baseline"] = diff
        cell["mean_pe"] = pe
    return summary


def _flat() -> dict[str, Any]:
    return _summary({"low": 0.0, "average": 0.0, "high": 0.0}, reward=13.0, noise=0.5)


# Over-asks on a struggling day (hard exertion), under-asks on a good day (very light).
PUSHES = _by_day(
    _flat(),
    "paper_ppo",
    {"struggling_day": (1.1, 5.2), "linear_increase": (0.1, 3.0), "good_day": (-0.5, 1.2)},
    reward=11.4,
)
# The reverse: holds back on a struggling day (light), over-asks on a good day (moderate).
HOLDS = _by_day(
    _flat(),
    "paper_ppo",
    {"struggling_day": (-2.1, 1.8), "linear_increase": (0.0, 3.0), "good_day": (0.6, 3.4)},
    reward=14.6,
)


def _opening(summary: dict[str, Any]) -> str:
    text = report_markdown(summary)
    return text[: text.index("Plan `")]


def _paragraph(summary: dict[str, Any], name: str) -> str:
    return next(p for p in _opening(summary).split("\n\n") if p.startswith(f"**`{name}`**"))


def test_the_report_opens_after_its_title_with_one_paragraph_per_policy():
    text = report_markdown(PUSHES)
    assert text.startswith("# Paper evaluation plan\n\n**`oracle`** averaged a reward of 18.0")
    opening = _opening(PUSHES)
    assert opening.count("**`") == len(PUSHES["policies"]) == 2
    assert opening.index("**`oracle`**") < opening.index("**`paper_ppo`**")


def test_a_policy_that_over_asks_on_a_struggling_day_is_said_to():
    assert _paragraph(PUSHES, "paper_ppo") == (
        "**`paper_ppo`** averaged a reward of 11.4 of a possible 18 per session. "
        "On a struggling day, the day it asked the most of the patients, it asked for about "
        "one rep more than the patient could do, and exertion averaged 5.2 of 10 (hard); on a "
        "good day, the day it asked the least, it asked for half a rep fewer than the patient "
        "could do, and exertion averaged 1.2 of 10 (very light)."
    )


def test_a_policy_that_holds_back_on_a_struggling_day_is_said_to():
    assert _paragraph(HOLDS, "paper_ppo") == (
        "**`paper_ppo`** averaged a reward of 14.6 of a possible 18 per session. "
        "On a good day, the day it asked the most of the patients, it asked for half a rep "
        "more than the patient could do, and exertion averaged 3.4 of 10 (moderate); on a "
        "struggling day, the day it asked the least, it asked for about two reps fewer than "
        "the patient could do, and exertion averaged 1.8 of 10 (light)."
    )


def test_the_two_contrived_runs_are_worded_oppositely():
    pushes, holds = _paragraph(PUSHES, "paper_ppo"), _paragraph(HOLDS, "paper_ppo")
    most, least = "the day it asked the most of the patients", "the day it asked the least"
    assert f"On a struggling day, {most}, it asked for about one rep more" in pushes
    assert f"on a struggling day, {least}, it asked for about two reps fewer" in holds
    assert f"On a good day, {most}" in holds
    assert f"on a good day, {least}, it asked for half a rep fewer" in pushes
    assert "it asked for about two reps fewer" not in pushes
    assert "it asked for half a rep fewer" not in holds


def test_a_policy_at_the_baseline_every_day_is_said_to_be_close():
    assert _paragraph(PUSHES, "oracle") == (
        "**`oracle`** averaged a reward of 18.0 of a possible 18 per session. On every day "
        "simulated it asked for close to what the patient could do, and exertion averaged "
        "3.0 of 10 (moderate)."
    )


def test_days_within_a_quarter_rep_are_close_and_the_least_day_says_also():
    summary = _by_day(
        _flat(),
        "paper_ppo",
        {"struggling_day": (0.2, 3.1), "linear_increase": (0.0, 3.0), "good_day": (-0.25, 2.6)},
        reward=17.0,
    )
    assert (
        "On a struggling day, the day it asked the most of the patients, it asked for close to "
        "what the patient could do, and exertion averaged 3.1 of 10 (moderate); on a good day, "
        "the day it asked the least, it also asked for close to what the patient could do, and "
        "exertion averaged 2.6 of 10 (moderate)."
    ) in _paragraph(summary, "paper_ppo")


def test_the_days_are_averaged_over_the_tolerance_groups():
    summary = _flat()
    policy = summary["policies"][1]
    for cell in policy["cells"]:
        if cell["pattern"] == "good_day":
            cell["mean_instructed_minus_baseline"] = {"low": 0.0, "average": 1.0, "high": 2.0}[
                cell["tolerance"]
            ]
    assert (
        "On a good day, the day it asked the most of the patients, it asked for about one rep "
        in (_paragraph(summary, "paper_ppo"))
    )


def test_another_reward_is_named_without_a_best_possible_value():
    summary = _flat()
    summary["reward"] = "gentle"
    paragraph = _paragraph(summary, "paper_ppo")
    assert paragraph.startswith("**`paper_ppo`** averaged a reward (`gentle`) of 13.0.")
    assert "of a possible" not in paragraph


def test_a_day_is_called_by_its_patterns_title():
    """Issue 25, item 9: one wording for days, their titles, never ids such as `linear`."""
    summary = _by_day(
        _flat(),
        "paper_ppo",
        {"struggling_day": (0.0, 3.0), "linear_increase": (1.0, 4.0), "good_day": (0.0, 3.0)},
        reward=13.0,
    )
    assert "On a linear increase day, the day it asked the most" in _paragraph(summary, "paper_ppo")
    summary["pattern_titles"] = {"linear_increase": "Improving", "good_day": "Good day"}
    paragraph = _paragraph(summary, "paper_ppo")
    assert "On an improving day, the day it asked the most" in paragraph
    assert "`" not in paragraph.removeprefix("**`paper_ppo`**")


@pytest.mark.parametrize(
    ("diff", "words"),
    [
        (0.0, "close to what the patient could do"),
        (0.25, "close to what the patient could do"),
        (-0.25, "close to what the patient could do"),
        (0.3, "half a rep more than the patient could do"),
        (-0.6, "half a rep fewer than the patient could do"),
        (0.8, "about one rep more than the patient could do"),
        (-1.3, "about one and a half reps fewer than the patient could do"),
        (2.2, "about two reps more than the patient could do"),
    ],
)
def test_reps_in_clinicians_words(diff: float, words: str):
    assert reps_in_words(diff) == words


def test_the_rest_of_the_report_is_unchanged():
    text = report_markdown(BELOW)
    opening = "".join(line + "\n" for line in meaning_paragraphs(BELOW))
    title = "# Paper evaluation plan\n\n"
    assert text.startswith(title + opening + "Plan `paper_uniform_10`")

"""A plan's safety limits: contradictory or impossible limits are rejected with positions."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from physio_dsl.cli import main

PLAN = """\
kind: plan
name: limits
ability: 2
phases: [assistive, active]
goal_reps: 10
feedback: {feedback}
safety:
{safety}
evaluate: {{patients: [average_performer], patterns: [linear]}}
"""


def _problems(tmp_path: Path, capsys, safety: str, feedback: str = "after_block"):
    path = tmp_path / "plan.yaml"
    path.write_text(PLAN.format(safety=safety, feedback=feedback))
    code = main(["validate", "--json", str(path)])
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    problems = json.loads(out)["problems"] if code else []
    return code, [(p["line"], p["col"], p["loc"], p["message"]) for p in problems]


@pytest.mark.parametrize(
    "safety, expected",
    [
        (
            "  min_reps: 8\n  max_reps: 5",
            (
                9,
                13,
                "safety.max_reps",
                "max_reps 5 is below min_reps 8: no instruction could satisfy both",
            ),
        ),
        (
            '  max_decrease: "120%"',
            (8, 17, "safety.max_decrease", "max_decrease must be at most 100%, got 120%"),
        ),
        (
            "  max_increase: lots",
            (
                8,
                17,
                "safety.max_increase",
                "max_increase must be whole reps (e.g. 2) or a "
                "percentage such as '20%', got 'lots'",
            ),
        ),
        (
            "  on_high_pe: end_block",
            (
                8,
                15,
                "safety.on_high_pe",
                "on_high_pe needs stop_if_pe_at_least: the exertion that triggers it",
            ),
        ),
        (
            "  on_pain: rest",
            (8, 12, "safety.on_pain", "on_pain needs stop_if_pain: the pain that triggers it"),
        ),
        (
            "  stop_if_pain: severe",
            (
                8,
                17,
                "safety.stop_if_pain",
                "must be one of 'mentioned' or 'strong', got 'severe'",
            ),
        ),
        (
            "  ease_off_after: {below_percent: 0, sets: 2}",
            (8, 35, "safety.ease_off_after.below_percent", "must be more than 0.0, got 0"),
        ),
    ],
)
def test_contradictory_limits_are_rejected_at_their_position(tmp_path, capsys, safety, expected):
    code, problems = _problems(tmp_path, capsys, safety)
    assert code == 1
    assert problems == [expected]


def test_exertion_rules_need_the_robot_to_ask(tmp_path, capsys):
    code, problems = _problems(
        tmp_path, capsys, "  stop_if_pe_at_least: 8\n  max_reps: 12", feedback="never"
    )
    assert code == 1
    assert problems == [
        (
            8,
            3,
            "safety",
            "stop_if_pe_at_least act on the patient's exertion score, but feedback is 'never': "
            "the robot never asks, so the rule could never fire; ask (feedback: after_block or "
            "after_set) or remove the rule",
        )
    ]


def test_sensible_limits_validate(tmp_path, capsys):
    safety = (
        '  min_reps: 2\n  max_reps: 12\n  max_increase: "20%"\n  max_decrease: 3\n'
        "  stop_if_pe_at_least: 8\n  on_high_pe: rest\n"
        "  ease_off_after: {below_percent: 60, sets: 2}\n"
        "  max_sets_at_high_pe: {pe_at_least: 9, sets: 2}"
    )
    code, problems = _problems(tmp_path, capsys, safety)
    assert (code, problems) == (0, [])


def test_pain_rules_need_the_robot_to_ask(tmp_path, capsys):
    code, problems = _problems(
        tmp_path, capsys, "  stop_if_pain: strong\n  on_pain: end_block", feedback="never"
    )
    assert code == 1
    assert problems == [
        (
            8,
            3,
            "safety",
            "stop_if_pain act on the patient's answer to the exertion question (its pain), but "
            "feedback is 'never': the robot never asks, so the rule could never fire; ask "
            "(feedback: after_block or after_set) or remove the rule",
        )
    ]


def test_pain_limits_validate(tmp_path, capsys):
    for safety in (
        "  stop_if_pain: strong",
        "  stop_if_pain: mentioned\n  on_pain: rest\n  rest_seconds: 120",
        "  stop_if_pain: strong\n  on_pain: end_block\n  stop_if_pe_at_least: 8",
    ):
        assert _problems(tmp_path, capsys, safety) == (0, []), safety

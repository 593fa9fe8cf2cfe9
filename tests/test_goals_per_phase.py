"""Issue 15 item 7: goal reps per phase and exercise (``phase -> exercise -> reps``).

The broken plans are ``plans/strengthening.yaml`` with one mistake in the nested form (in
``tests/data/invalid``; the first line, ``# expect: ...``, shifts the plan's lines by one).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from physio_dsl.cli import main
from physio_dsl.compile import compile_session
from physio_dsl.schema import ExercisePlan
from physio_dsl.schema.export import json_schemas

INVALID = Path(__file__).parent / "data" / "invalid"

COMMON = {
    "kind": "plan",
    "name": "p",
    "ability": 5,
    "phases": ["active", "resistive"],
    "evaluate": {"patients": ["x"], "patterns": ["y"]},
}
ISSUE_GOALS = {
    "active": {"abduction": 8, "flexion": 6, "rotation": 10},
    "resistive": {"abduction": 6, "flexion": 5, "rotation": 8},
}


def _problems(path: Path, capsys: pytest.CaptureFixture[str]) -> list[tuple[int, int, str, str]]:
    assert main(["validate", "--json", str(path)]) == 1
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    return [(p["line"], p["col"], p["loc"], p["message"]) for p in json.loads(out)["problems"]]


def test_the_issue_plan_compiles_to_its_18_goals_in_session_order():
    plan = ExercisePlan(**COMMON, goal_reps=ISSUE_GOALS)
    # By hand: active abduction x3, flexion x3, rotation x3, then the resistive blocks.
    expected = [8, 8, 8, 6, 6, 6, 10, 10, 10, 6, 6, 6, 5, 5, 5, 8, 8, 8]
    assert plan.goal_per_set() == expected
    assert compile_session(plan).goal.tolist() == expected
    layout = plan.session_layout()
    assert [ISSUE_GOALS[mode][ex] for mode, ex, _, _ in layout] == expected


def test_the_order_is_the_plans_not_the_mappings():
    goals = {
        "resistive": {"flexion": 5, "rotation": 8},
        "active": {"rotation": 10, "flexion": 6},
    }
    plan = ExercisePlan(**COMMON, blocks=["rotation", "flexion"], sets_per_block=2, goal_reps=goals)
    assert plan.goal_per_set() == [10, 10, 6, 6, 8, 8, 5, 5]


def test_the_same_goal_in_every_phase_compiles_like_the_per_exercise_form():
    per_exercise = {"abduction": 8, "flexion": 6, "rotation": 10}
    nested = ExercisePlan(
        **COMMON, goal_reps={"active": per_exercise, "resistive": per_exercise}
    ).goal_per_set()
    assert nested == ExercisePlan(**COMMON, goal_reps=per_exercise).goal_per_set()


@pytest.mark.parametrize(
    "name, expected",
    [
        (
            "goal_reps_unknown_phase",
            [
                (
                    18,
                    3,
                    "goal_reps",
                    "unknown phase 'activ'; did you mean 'active'? "
                    "(allowed: assistive, active, resistive)",
                )
            ],
        ),
        (
            "goal_reps_phase_unknown_exercise",
            [
                (
                    20,
                    5,
                    "goal_reps.active",
                    "unknown exercise 'flexon'; did you mean 'flexion'? "
                    "(allowed: abduction, flexion, rotation)",
                )
            ],
        ),
        (
            "goal_reps_phase_missing",
            [(18, 3, "goal_reps", "goal reps missing for phase(s): resistive")],
        ),
        (
            "goal_reps_phase_zero",
            [(20, 14, "goal_reps.active.flexion", "must be at least 1, got 0")],
        ),
    ],
)
def test_a_nested_goal_mistake_gives_exactly_its_message(name, expected, capsys):
    assert _problems(INVALID / f"{name}.yaml", capsys) == expected


def _variant(tmp_path: Path, old: str, new: str) -> Path:
    text = (INVALID / "goal_reps_phase_missing.yaml").read_text(encoding="utf-8")
    assert old in text
    out = tmp_path / "plan.yaml"
    out.write_text(text.replace(old, new), encoding="utf-8")
    return out


@pytest.mark.parametrize(
    "old, new, expected",
    [
        # A phase the plan does not have.
        (
            "    rotation: 10\n",
            "    rotation: 10\n  resistive: {abduction: 6, flexion: 5, rotation: 8}\n"
            "  assistive: {abduction: 6, flexion: 5, rotation: 8}\n",
            [(18, 3, "goal_reps", "goal reps given for phase(s) not in phases: ['assistive']")],
        ),
        # An exercise of the blocks missing in one phase.
        (
            "    rotation: 10\n",
            "  resistive: {abduction: 6, flexion: 5, rotation: 8}\n",
            [
                (
                    18,
                    3,
                    "goal_reps",
                    "goal reps missing for exercise(s) in phase active: rotation",
                )
            ],
        ),
    ],
)
def test_phases_and_exercises_must_match_the_plan(tmp_path, capsys, old, new, expected):
    # Only the goal problem: the plan's other fields are not checked past it.
    assert _problems(_variant(tmp_path, old, new), capsys) == expected


def test_the_json_schema_offers_the_nested_form():
    goal = json_schemas()["plan"]["properties"]["goal_reps"]
    mappings = goal["anyOf"][-1]["oneOf"]
    nested = mappings[1]
    assert nested["propertyNames"]["enum"] == ["assistive", "active", "resistive"]
    # Exercise ids are open (any catalogue's, issue 23): the paper's three are offered.
    assert nested["additionalProperties"]["propertyNames"]["examples"] == [
        "abduction",
        "flexion",
        "rotation",
    ]
    assert nested["additionalProperties"]["additionalProperties"]["minimum"] == 1
    assert "per phase and exercise" in goal["description"]

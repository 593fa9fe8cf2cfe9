"""Issue 15, bugs 1-4: the exact message and position of a clinician's usual plan mistakes.

Each broken plan is ``plans/strengthening.yaml`` with one mistake (in ``tests/data/invalid``;
its first line, ``# expect: ...``, shifts the plan's lines down by one). Every problem the
file gives is listed: nothing else (such as a leaked union branch) may be printed.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from physio_dsl.cli import main

INVALID = Path(__file__).parent / "data" / "invalid"

KEYS = "keys of one mapping must start in the same column"
ITEMS = "items of one list must start in the same column"
# The exercises a plan in tests/data can name: the shipped catalogue's seven (issue 23).
SHIPPED_EXERCISES = (
    "(known: abduction, bent_over_row, flexion, internal_rotation, pendulum, rotation, "
    "trap_row, from perception/exercises.yaml; a new one is declared in an exercise "
    "catalogue, see docs/exercises.md)"
)


def _problems(path: Path, capsys: pytest.CaptureFixture[str]) -> list[tuple[int, int, str, str]]:
    assert main(["validate", "--json", str(path)]) == 1
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    return [(p["line"], p["col"], p["loc"], p["message"]) for p in json.loads(out)["problems"]]


@pytest.mark.parametrize(
    "name, expected",
    [
        # Bug 1: a wrong key in the per-exercise mapping, at the key, with a suggestion.
        (
            "goal_reps_unknown_exercise",
            [
                (
                    20,
                    3,
                    "goal_reps",
                    "unknown exercise 'external rotation'; did you mean 'rotation'? "
                    "(allowed: abduction, flexion, rotation)",
                )
            ],
        ),
        # Bug 2: only the branch the clinician wrote (a mapping, a list, a number).
        ("goal_reps_mapping_value", [(19, 12, "goal_reps.flexion", "must be at least 1, got 0")]),
        (
            "goal_reps_list_item",
            [(17, 19, "goal_reps, item 3", "expected a whole number, got 'six'")],
        ),
        ("goal_reps_fraction", [(17, 12, "goal_reps", "expected a whole number, got 7.5")]),
        # Bug 3: a phase pair for the other ability band says what to write instead.
        (
            "phases_for_higher_band",
            [
                (
                    14,
                    9,
                    "phases",
                    "phases ['assistive', 'active'] are for ability levels 1-3, but ability is "
                    "5; use [active, resistive] for abilities 4-6",
                )
            ],
        ),
        (
            "phases_for_lower_band",
            [
                (
                    14,
                    9,
                    "phases",
                    "phases ['active', 'resistive'] are for ability levels 4-6, but ability is "
                    "2; use [assistive, active] for abilities 1-3",
                )
            ],
        ),
        # Bug 4: indentation slips in words, at the misplaced key or item.
        (
            "indent_key_more",
            [
                (
                    16,
                    3,
                    "sets_per_block",
                    "line 16 is indented differently from the lines above it: it starts in "
                    f"column 3, line 15 in column 1; {KEYS}",
                )
            ],
        ),
        (
            "indent_nested_key_more",
            [
                (
                    22,
                    4,
                    "patterns",
                    "line 22 is indented differently from the lines above it: it starts in "
                    f"column 4, line 21 in column 3; {KEYS}",
                )
            ],
        ),
        (
            "indent_nested_key_less",
            [
                (
                    23,
                    2,
                    "policies",
                    "line 23 is indented differently from the lines above it: it starts in "
                    f"column 2, line 22 in column 3 and line 20 in column 1; {KEYS}",
                )
            ],
        ),
        (
            "indent_list_item",
            [
                (
                    21,
                    2,
                    "goal_reps",
                    "line 21 is indented differently from the lines above it: it starts in "
                    f"column 2, line 20 in column 3 and line 17 in column 1; {ITEMS}",
                )
            ],
        ),
    ],
)
def test_plan_mistake_gives_exactly_its_message(name, expected, capsys):
    assert _problems(INVALID / f"{name}.yaml", capsys) == expected


def test_two_mistakes_in_one_goal_mapping_are_two_problems(tmp_path, capsys):
    plan = (INVALID / "goal_reps_unknown_exercise.yaml").read_text(encoding="utf-8")
    plan = plan.replace("  flexion: 6\n", "  flexion: six\n")
    (tmp_path / "plan.yaml").write_text(plan, encoding="utf-8")
    assert _problems(tmp_path / "plan.yaml", capsys) == [
        (19, 12, "goal_reps.flexion", "expected a whole number, got 'six'"),
        (
            20,
            3,
            "goal_reps",
            "unknown exercise 'external rotation'; did you mean 'rotation'? "
            "(allowed: abduction, flexion, rotation)",
        ),
    ]


def test_an_empty_goal_names_every_shape(tmp_path, capsys):
    plan = (INVALID / "goal_reps_fraction.yaml").read_text(encoding="utf-8")
    (tmp_path / "plan.yaml").write_text(plan.replace("goal_reps: 7.5", "goal_reps:"), "utf-8")
    assert _problems(tmp_path / "plan.yaml", capsys) == [
        (17, 11, "goal_reps", "expected a list or a mapping or a whole number, got None")
    ]


@pytest.mark.parametrize(
    "text, line, col, field, message",
    [
        # A key indented more after a plain value: pyyaml stops at its colon.
        (
            "kind: plan\nname: x\n  title: y\n",
            3,
            3,
            "title",
            "line 3 is indented differently from the lines above it: it starts in column 3, "
            f"line 2 in column 1; {KEYS} (and text holding ': ' must be in quotes)",
        ),
        # A key of a mapping inside a list, indented less than its siblings.
        (
            "items:\n  - kind: a\n    v: 1\n   w: 2\n",
            4,
            4,
            "w",
            "line 4 is indented differently from the lines above it: it starts in column 4, "
            f"line 3 in column 5 and line 2 in column 3; {KEYS}",
        ),
        # A key after a list, indented neither like the list's key nor like its items.
        (
            "evaluate:\n  policies:\n    - fixed\n    - heuristic\n   seed: 1\n",
            5,
            4,
            "seed",
            "line 5 is indented differently from the lines above it: it starts in column 4, "
            f"line 4 in column 5 and line 2 in column 3; {KEYS}",
        ),
        # Lined up with the text above it: not an indentation slip, but a ': ' inside the
        # text of the field it runs on from.
        (
            "kind: plan\ntitle:\n  Strength\n  bands: resistive\n",
            4,
            8,
            "title",
            "YAML syntax error: mapping values are not allowed here (text holding ': ' must be "
            "in quotes)",
        ),
        # The first key indented, the next not.
        (
            "  kind: plan\nname: x\n",
            2,
            1,
            "name",
            "line 2 is indented differently from the lines above it: it starts in column 1, "
            f"line 1 in column 3; {KEYS}",
        ),
        # A comment between is not a line the key must line up with.
        (
            "kind: plan\n# a comment\n    name: x\n",
            3,
            5,
            "name",
            "line 3 is indented differently from the lines above it: it starts in column 5, "
            f"line 1 in column 1; {KEYS}",
        ),
        (
            "kind: plan\n\tname: x\n",
            2,
            1,
            "name",
            "YAML syntax error: line 2 is indented with a tab; YAML indents with spaces only",
        ),
        # Other syntax errors keep their position, with the field they are in.
        (
            "kind: plan\ntitle: Strength: bands\n",
            2,
            16,
            "title",
            "YAML syntax error: mapping values are not allowed here (text holding ': ' must be "
            "in quotes)",
        ),
        # A list never closed is named where it opens (pyyaml gives up on the next line).
        (
            "goal_reps: [10, 10\nfeedback: never\n",
            1,
            12,
            "goal_reps",
            "YAML syntax error: the list opened with '[' on line 1 is not closed: end it with "
            "']' (or separate its items with ',')",
        ),
        # A value pyyaml cannot convert is a positioned problem, not an internal error.
        (
            "kind: plan\nstart: 2026-13-45\n",
            2,
            8,
            "start",
            "cannot read '2026-13-45' as a date: month "
            "must be in 1..12 (put it in quotes to keep it as text)",
        ),
    ],
)
def test_yaml_slips_in_words(tmp_path, capsys, text, line, col, field, message):
    (tmp_path / "plan.yaml").write_text(text, encoding="utf-8")
    assert _problems(tmp_path / "plan.yaml", capsys) == [(line, col, field, message)]


def test_a_bad_key_of_a_named_mapping_is_reported_at_the_key(tmp_path, capsys):
    root = Path(__file__).resolve().parent.parent
    text = (root / "perception" / "exercises.yaml").read_text(encoding="utf-8")
    assert "\nexercises:\n  abduction:\n" in text
    line = text[: text.index("\nexercises:\n")].count("\n") + 3
    text = text.replace("\nexercises:\n  abduction:\n", "\nexercises:\n  Bad Key:\n")
    (tmp_path / "exercises.yaml").write_text(text, encoding="utf-8")
    assert _problems(tmp_path / "exercises.yaml", capsys) == [
        (
            line,
            3,
            "exercises",
            "each key must be a lower-case identifier (letters, digits, _), got 'Bad Key'",
        )
    ]


@pytest.mark.parametrize(
    "name, expected",
    [
        # Item 4: the line where the colon is missing, with the fix (pyyaml names the next).
        (
            "missing_colon",
            [
                (
                    16,
                    15,
                    "sets_per_block",
                    "YAML syntax error: the ':' after 'sets_per_block' is missing on line 16; "
                    "write sets_per_block: 3",
                )
            ],
        ),
        (
            "missing_colon_nested",
            [
                (
                    23,
                    11,
                    "safety.min_reps",
                    "YAML syntax error: the ':' after 'min_reps' is missing on line 23; "
                    "write min_reps: 3",
                )
            ],
        ),
        (
            "percent_first",
            [
                (
                    25,
                    17,
                    "safety.max_increase",
                    "YAML syntax error: '%30' is not a value: a percentage is written number "
                    'first, in quotes; write max_increase: "30%"',
                )
            ],
        ),
        # Item 5: "did you mean" for a block, list positions from 1, the text meant.
        (
            "block_misspelt",
            [
                (
                    15,
                    21,
                    "blocks, item 2",
                    "unknown exercise 'flexon'; did you mean 'flexion'? " + SHIPPED_EXERCISES,
                )
            ],
        ),
        (
            "block_capitalised",
            [
                (
                    15,
                    10,
                    "blocks, item 1",
                    "unknown exercise 'Abduction'; did you mean 'abduction'? " + SHIPPED_EXERCISES,
                )
            ],
        ),
        (
            "increase_fraction",
            [
                (
                    25,
                    17,
                    "safety.max_increase",
                    "max_increase must be whole reps (e.g. 2) or a percentage in quotes "
                    '(e.g. "20%"), got 0.3; for 30% write max_increase: "30%"',
                )
            ],
        ),
        # Item 3: one problem, one message (no "on_high_pe needs stop_if_pe_at_least").
        (
            "stop_pe_above_scale",
            [(27, 24, "safety.stop_if_pe_at_least", "must be at most 10.0, got 11")],
        ),
    ],
)
def test_a_clinicians_editing_slip_gives_exactly_its_message(name, expected, capsys):
    """Issue 25, items 3-5: the second look's editing mistakes, each one exact message."""
    assert _problems(INVALID / f"{name}.yaml", capsys) == expected


def test_on_high_pe_without_a_threshold_still_says_what_it_needs(tmp_path, capsys):
    plan = (INVALID / "stop_pe_above_scale.yaml").read_text(encoding="utf-8")
    plan = plan.replace("  stop_if_pe_at_least: 11", "  # no threshold")
    (tmp_path / "plan.yaml").write_text(plan, encoding="utf-8")
    assert _problems(tmp_path / "plan.yaml", capsys) == [
        (
            28,
            15,
            "safety.on_high_pe",
            "on_high_pe needs stop_if_pe_at_least: the exertion that triggers it",
        )
    ]


def test_no_dash_where_a_field_name_belongs(tmp_path, capsys):
    """Item 5: YAML problems name the field on their line; '-' only for the whole file."""
    for text, field in [
        ("kind: plan\nname: x\nname: y\n", "name"),
        ("kind: plan\nsafety:\n  max_reps: !!python/name:os.system\n", "safety.max_reps"),
        ("kind: plan\ngoal_reps:\n  - 3\n - 4\n", "goal_reps"),
        ("- just\n- a list\n", "-"),
    ]:
        (tmp_path / "plan.yaml").write_text(text, encoding="utf-8")
        [(_, _, loc, _)] = _problems(tmp_path / "plan.yaml", capsys)
        assert loc == field, text


def test_a_block_written_twice_is_named_at_the_blocks(tmp_path, capsys):
    plan = (Path(__file__).parents[1] / "plans" / "strengthening.yaml").read_text("utf-8")
    plan = plan.replace("blocks: [abduction, flexion, rotation]", "blocks: [flexion, flexion]")
    (tmp_path / "plan.yaml").write_text(plan, encoding="utf-8")
    assert _problems(tmp_path / "plan.yaml", capsys) == [
        (14, 9, "blocks", "each exercise may appear once per phase, repeated: flexion")
    ]

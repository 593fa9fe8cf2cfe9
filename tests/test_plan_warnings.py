"""``physio validate``'s warnings: limits that are valid but trap the patient or never act.

Issue 25, item 2. The fixtures in ``tests/data/warn`` are the second look's plans (the
stroke plan edited from the starter plan, the shoulder plan) and the limits a clinician
writes meaning something else; every warning is asserted word for word, and each claim a
warning makes ("can never add a rep", "can never limit a set", "can never skip a set") is
checked against the safety twin (``physio_dsl.twins.safety``, the limits written out in
plain Python from their documentation), not against the code that words the warning.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from physio_dsl.cli import main
from physio_dsl.cli.hook import main as hook_main
from physio_dsl.loader import load_plan
from physio_dsl.twins.safety import shield_set

WARN = Path(__file__).parent / "data" / "warn"
ROOT = Path(__file__).resolve().parent.parent


def _warnings(path: Path, capsys) -> list[tuple[int, int, str, str]]:
    assert main(["validate", "--json", str(path)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["ok"] and out["problems"] == []
    assert {w["severity"] for w in out["warnings"]} <= {"warning"}
    return [(w["line"], w["col"], w["loc"], w["message"]) for w in out["warnings"]]


STROKE = [
    (
        23,
        3,
        "safety.max_increase",
        '"25%" can never add a rep to a set of 3 reps or fewer (25% of 3 is 0.75, rounded down '
        "to 0): at the goal of sets 7-9, 13-18 (3 reps) no set can ask for more than the set "
        "before; write whole reps instead (max_increase: 1)",
    ),
    (
        25,
        3,
        "safety.on_high_pe",
        "on_high_pe: end_block can never skip a set: exertion is asked only after the last set "
        "of each block (feedback: after_block); ask after every set (feedback: after_set), or "
        "rest instead (on_high_pe: rest)",
    ),
    (
        26,
        3,
        "safety.rest_seconds",
        "rest_seconds 60 is never used: with on_high_pe: end_block a high exertion ends the "
        "block instead of a rest",
    ),
]

SHOULDER = [
    (
        19,
        3,
        "safety.max_increase",
        '"20%" can never add a rep to a set of 4 reps or fewer (20% of 4 is 0.8, rounded down '
        "to 0): once a set asks for 4 or fewer, the sets after it in that block can never ask "
        "for more; write whole reps instead (max_increase: 1)",
    ),
]


def test_the_stroke_plan_warns_of_each_limit_that_does_not_do_what_was_meant(capsys):
    assert _warnings(WARN / "stroke_left.yaml", capsys) == STROKE


def test_the_shoulder_plan_warns_that_20_percent_rounds_down_to_no_rep(capsys):
    assert _warnings(WARN / "shoulder_right.yaml", capsys) == SHOULDER


def test_limits_meant_otherwise(capsys):
    assert _warnings(WARN / "limits_meant_otherwise.yaml", capsys) == [
        (
            11,
            3,
            "safety.min_reps",
            "min_reps 5 is above the goal of sets 7-9, 16-18 (4 reps): those sets always ask "
            "for more than their goal",
        ),
        (
            12,
            3,
            "safety.max_reps",
            "max_reps 9 is below the goal of sets 1-3, 10-12 (10 reps): those sets can never "
            "ask for their goal",
        ),
        (
            13,
            3,
            "safety.max_increase",
            "max_increase 25 is more than the whole range a set may ask for (5 to 9 reps): it "
            'can never limit a set; if you meant a percentage, write max_increase: "25%"',
        ),
        (
            14,
            3,
            "safety.max_decrease",
            "max_decrease 6 is more than the whole range a set may ask for (5 to 9 reps): it "
            "can never limit a set",
        ),
        (
            16,
            3,
            "safety.max_sets_at_high_pe",
            "max_sets_at_high_pe needs 6 answers at exertion 8 or more before a set, but the "
            "robot asks only 5 times before the last set: it can never end the session",
        ),
        (
            17,
            3,
            "safety.ease_off_after",
            "ease_off_after needs 18 short sets in a row before it acts, and the session has "
            "only 18 sets: it can never apply",
        ),
    ]


def test_a_rest_no_rule_asks_for_and_percentages_that_hold_the_goal(capsys):
    assert _warnings(WARN / "rest_never_asked.yaml", capsys) == [
        (
            10,
            3,
            "safety.max_increase",
            '"30%" can never add a rep to a set of 3 reps or fewer (30% of 3 is 0.9, rounded '
            "down to 0): at the goal of sets 1-18 (3 reps) no set can ask for more than the "
            "set before; write whole reps instead (max_increase: 1)",
        ),
        (
            11,
            3,
            "safety.max_decrease",
            '"40%" can never take a rep off a set of 2 reps or fewer (40% of 2 is 0.8, rounded '
            "down to 0): such a set can never ask for fewer than the set before (only the "
            "easing rules can lower it); write whole reps instead (max_decrease: 1)",
        ),
        (
            12,
            3,
            "safety.rest_seconds",
            "rest_seconds 90 is never used: no stop_if_pe_at_least asks for a rest (the rests "
            "between sets and blocks are set under rest:)",
        ),
    ]


def test_whole_reps_and_a_plan_without_limits_give_no_warning(tmp_path, capsys):
    text = (WARN / "shoulder_right.yaml").read_text()
    (tmp_path / "p.yaml").write_text(text.replace('max_increase: "20%"', "max_increase: 1"))
    assert _warnings(tmp_path / "p.yaml", capsys) == []
    for shipped in sorted((ROOT / "plans").glob("*.yaml")):
        assert _warnings(shipped, capsys) == [], shipped.name


# -- the claims, against the safety twin ----------------------------------------------------


def _next_set(path: Path, previous: int, requested: int) -> int:
    """What the twin instructs for set 2 when set 1 (same block) was ``previous`` reps."""
    plan = load_plan(path).plan
    reps, _ = shield_set(plan.safety, plan, 1, requested, [previous], [previous], [None])
    return reps


@pytest.mark.parametrize("percent", range(1, 100))
def test_the_rounding_threshold_is_the_twins(percent, tmp_path):
    """'"P%" can never add a rep to a set of T reps or fewer': T, for every P, is where the
    twin first allows one rep more (and likewise for max_decrease, one rep fewer)."""
    from physio_dsl.loader.lints import _never_changed_below

    fraction = percent / 100
    up = [b for b in range(1, 101) if math.floor(b * (1 + fraction) + 1e-9) == b]
    down = [b for b in range(1, 101) if math.ceil(b * (1 - fraction) - 1e-9) == b]
    assert up == down == list(range(1, up[-1] + 1))
    from fractions import Fraction

    assert _never_changed_below(Fraction(percent, 100)) == up[-1]


def test_the_shoulder_plans_short_sets_can_never_climb_back():
    plan = WARN / "shoulder_right.yaml"
    for previous in (3, 4):
        assert _next_set(plan, previous, previous + 5) == previous  # no rep more, ever
    assert _next_set(plan, 5, 10) == 6  # from 5 on, "20%" is a whole rep


def test_25_reps_never_limits_and_end_block_never_skips_after_the_last_set():
    meant = load_plan(WARN / "limits_meant_otherwise.yaml").plan
    plan = meant.model_copy(
        update={"safety": meant.safety.model_copy(update={"max_decrease": None})}
    )
    for previous in range(5, 10):
        for requested in range(5, 10):
            got = shield_set(plan.safety, plan, 1, requested, [previous], [previous], [None])
            assert got[1] != "max_increase"
    stroke = load_plan(WARN / "stroke_left.yaml").plan
    asks = stroke.asks_exertion()
    # The most exertion, heard after every set the robot asks after: no set is skipped.
    heard = [10.0 if asked else None for asked in asks]
    instructed: list[int] = []
    for s, goal in enumerate(stroke.goal_per_set()):
        reps, _ = shield_set(stroke.safety, stroke, s, goal, instructed, instructed, heard)
        instructed.append(reps)
    assert all(reps > 0 for reps in instructed)


# -- validate, --strict, the hook and show -------------------------------------------------


def test_warnings_print_as_warning_lines_and_exit_0_unless_strict(capsys, monkeypatch):
    monkeypatch.chdir(WARN)
    assert main(["validate", "stroke_left.yaml", "shoulder_right.yaml"]) == 0
    err = capsys.readouterr().err.splitlines()
    assert err[0] == f"stroke_left.yaml:23:3: warning: safety.max_increase: {STROKE[0][3]}"
    assert err[3] == f"shoulder_right.yaml:19:3: warning: safety.max_increase: {SHOULDER[0][3]}"
    assert err[-1] == "ok: 2 file(s) valid, with 4 warning(s)"
    assert main(["validate", "--strict", "stroke_left.yaml", "shoulder_right.yaml"]) == 1
    err = capsys.readouterr().err.splitlines()
    assert err[-1] == (
        "4 warning(s) in 2 file(s) (2 checked); --strict counts warnings as problems"
    )
    assert main(["validate", "--strict", "--json", "shoulder_right.yaml"]) == 1
    assert json.loads(capsys.readouterr().out)["ok"] is False
    assert hook_main(["shoulder_right.yaml"]) == 0
    assert hook_main(["--strict", "shoulder_right.yaml"]) == 1
    assert "warning: safety.max_increase" in capsys.readouterr().err


def test_the_command_line_parses_strict_without_typer(tmp_path):
    """The fast path of validate (no typer) takes --strict, and still imports no numerics."""
    code = (
        "import sys\nfrom physio_dsl.cli import main\n"
        f"code = main(['validate', '--strict', {str(WARN / 'shoulder_right.yaml')!r}])\n"
        "heavy = [m for m in ('numba', 'numpy', 'torch', 'scipy', 'typer') if m in sys.modules]\n"
        "print(code, heavy)\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.stdout.split("\n")[0] == "1 []", done.stderr


def test_show_lists_the_same_sentences_under_notes(capsys):
    assert main(["show", str(WARN / "stroke_left.yaml")]) == 0
    out = capsys.readouterr().out
    notes = out[out.index("\nNotes\n") : out.index("\nEvaluated with")]
    for _, _, _, sentence in STROKE:
        assert f"  - {sentence}.\n" in notes

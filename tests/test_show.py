"""``physio show``: every shipped plan as text, JSON and Markdown; errors as validate's."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from physio_dsl.cli import main
from physio_dsl.loader import load_plan
from physio_dsl.loader.preview import safety_in_words

ROOT = Path(__file__).resolve().parent.parent
# Every shipped plan (plans/ may hold other kinds too, e.g. courses of several sessions).
SHIPPED = sorted(
    p
    for p in (ROOT / "plans").rglob("*.yaml")
    if re.search(r"^kind:\s*plan\b", p.read_text("utf-8"), re.MULTILINE)
)


def _show(capsys, *args: str) -> tuple[int, str, str]:
    code = main(["show", *args])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("plan", SHIPPED, ids=lambda p: p.stem)
def test_json_lists_every_set_in_order_with_its_goal_and_question(plan, capsys):
    code, out, err = _show(capsys, str(plan), "--json")
    assert code == 0, err
    view = json.loads(out)
    bundle = load_plan(plan)
    p = bundle.plan
    assert view["name"] == p.name and view["side"] == p.side
    assert [s["set"] for s in view["sets"]] == list(range(1, p.n_sets + 1))
    assert [s["goal_reps"] for s in view["sets"]] == p.goal_per_set()
    assert [s["asks_exertion"] for s in view["sets"]] == p.asks_exertion()
    assert [(s["mode"], s["exercise"]) for s in view["sets"]] == [
        (m, e) for m, e, _, _ in p.session_layout()
    ]
    assert [p["id"] for p in view["patients"]] == [x.id for x in bundle.patients]
    assert [p["id"] for p in view["patterns"]] == [x.id for x in bundle.patterns]
    assert [p["name"] for p in view["policies"]] == [x.name for x in bundle.policies]
    for entry in view["patients"] + view["patterns"]:
        assert (Path.cwd() / entry["file"]).is_file()
    assert view["episodes"] == p.evaluate.episodes and view["seed"] == p.evaluate.seed
    assert view["safety_words"] == safety_in_words(p.safety)


@pytest.mark.parametrize("plan", SHIPPED, ids=lambda p: p.stem)
def test_text_and_markdown_have_a_line_per_set(plan, capsys):
    p = load_plan(plan).plan
    code, text, _ = _show(capsys, str(plan))
    assert code == 0
    assert text.startswith(f"Plan {p.name}")
    rows = [line.split() for line in text.splitlines() if line[:6].strip().isdigit()]
    assert [int(r[0]) for r in rows] == list(range(1, p.n_sets + 1))
    assert [int(r[-1] if r[-1] != "yes" else r[-2]) for r in rows] == p.goal_per_set()
    assert [r[-1] == "yes" for r in rows] == p.asks_exertion()
    for section in ("Sets", "Safety limits", "Evaluated with (physio run)"):
        assert f"\n{section}\n" in text
    code, md, _ = _show(capsys, str(plan), "--markdown")
    assert code == 0
    assert md.startswith(f"# Plan `{p.name}`")
    set_rows = [line for line in md.splitlines() if line.startswith("| ") and line[2].isdigit()]
    assert len(set_rows) >= p.n_sets
    assert "## Safety limits" in md and "### Policies" in md


def test_strengthening_by_hand(capsys):
    code, out, _ = _show(capsys, str(ROOT / "plans" / "strengthening.yaml"), "--json")
    assert code == 0
    view = json.loads(out)
    sets = view["sets"]
    assert sets[0] == {
        "set": 1,
        "phase": 1,
        "mode": "active",
        "block": 1,
        "exercise": "abduction",
        "set_in_block": 1,
        "sets_in_block": 3,
        "goal_reps": 12,
        "asks_exertion": False,
        "rest_before": 0,
    }
    assert [s["rest_before"] for s in sets[:4]] == [0, 30, 30, 60]
    assert view["rest"] == {"between_sets": 30, "between_blocks": 60}
    # 12x6 + 10x3 + (8+8+6)x2 + 6+6+5 = 163 reps at 3 s, 12 rests of 30 s and 5 of 60 s
    assert view["expected_minutes"] == round((163 * 3 + 12 * 30 + 5 * 60) / 60, 1)
    assert sets[11]["mode"] == "resistive" and sets[11]["block"] == 4
    assert sets[11]["goal_reps"] == 6 and sets[11]["asks_exertion"]
    assert view["exertion_sets"] == [3, 6, 9, 12, 15, 18]
    assert view["cells"] == 18 and view["sessions_per_policy"] == 18 * 300
    words = view["safety_words"]
    assert words[0] == (
        "After 3 answers of exertion 9 (maximal) or more, the session ends: the remaining "
        "sets are skipped."
    )
    assert (
        "When the patient answers with an exertion of 9 (maximal) or more, the robot announces "
        "a rest of 120 seconds and the next set asks for no more than the one before." in words
    )
    assert "Every set asks for 3 to 16 reps." in words
    rich_q = [p for p in view["policies"] if p["name"] == "rich_q"][0]
    assert rich_q["kind"] == "learned" and rich_q["algorithm"] == "q_learning"
    assert rich_q["file"].endswith("policies/rich_q.yaml")


def test_limits_in_words_and_notes(tmp_path, capsys):
    (tmp_path / "p.yaml").write_text(
        "kind: plan\nname: p\nability: 2\nphases: [assistive, active]\n"
        "goal_reps: {abduction: 12, flexion: 8, rotation: 2}\nfeedback: after_set\n"
        "safety:\n  min_reps: 3\n  max_reps: 10\n  max_increase: 2\n  max_decrease: '40%'\n"
        "  stop_if_pe_at_least: 7\n  rest_seconds: 30\n"
        "evaluate:\n  patients: [average_performer]\n  patterns: [linear]\n  noise_sd: 1\n",
        encoding="utf-8",
    )
    code, out, err = _show(capsys, str(tmp_path / "p.yaml"))
    assert code == 0, err
    assert "  - Every set asks for 3 to 10 reps.\n" in out
    assert "at most 2 reps more than the set before" in out
    assert "at most 40% fewer than the set before" in out
    assert "exertion of 7 (very hard) or more, the robot announces a rest of 30 seconds" in out
    # The notes are physio validate's warnings, in the same words (issue 25, item 2).
    assert (
        "  - max_reps 10 is below the goal of sets 1-3, 10-12 (12 reps): those sets can never "
        "ask for their goal.\n" in out
    )
    assert (
        "  - min_reps 3 is above the goal of sets 7-9, 16-18 (2 reps): those sets always ask "
        "for more than their goal.\n" in out
    )
    assert "noise sd 1 reps" in out and "1 reps for every patient" in out
    assert (
        "  The robot asks about exertion after every set, in one of these words (one per "
        'block): "How did you find that exercise?"; "How did that feel for you?"; "How hard '
        'was that, from nothing at all to maximal?";' in out
    )


def test_no_limits_in_words(capsys):
    code, out, _ = _show(capsys, str(ROOT / "plans" / "paper_uniform_10.yaml"))
    assert code == 0
    assert "  - No safety limits: whatever a policy asks for is instructed.\n" in out


def _problems(err: str) -> list[str]:
    return [line for line in err.splitlines() if ":" in line and line.split(":")[1].isdigit()]


@pytest.mark.parametrize(
    "text",
    [
        "kind: plan\nname: x\nability: 5\nphases: [active, resistive]\nsets_per_blok: 3\n"
        "goal_reps: 8\nevaluate: {patients: [average_performer], patterns: [linear]}\n",
        "kind: plan\nname: x\nability: 5\nphases: [assistive, active]\ngoal_reps: 8\n"
        "evaluate: {patients: [averge_performer], patterns: [linear]}\n",
        "kind: plan\nname: x\n  ability: 5\n",
        "foo: 1\n",
    ],
    ids=["typo", "ability_and_unknown_id", "indentation", "no_kind"],
)
def test_errors_are_exactly_validates(text, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    Path("plan.yaml").write_text(text, encoding="utf-8")
    code, out, err = _show(capsys, "plan.yaml")
    assert code == 1 and out == ""
    assert main(["validate", "plan.yaml"]) == 1
    expected = _problems(capsys.readouterr().err)
    assert expected and _problems(err) == expected
    assert err.splitlines() == expected  # nothing else: no traceback, no summary
    assert all(line.startswith("plan.yaml:") for line in expected)
    code, out, err = _show(capsys, "plan.yaml", "--json")
    assert code == 1 and _problems(err) == expected
    assert main(["validate", "plan.yaml", "--json"]) == 1
    assert json.loads(out) == json.loads(capsys.readouterr().out)


def test_missing_file_folder_and_other_kinds(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _, err = _show(capsys, "nope.yaml")
    assert code == 1 and err == "nope.yaml:1:1: -: file or folder not found\n"
    code, _, err = _show(capsys, str(tmp_path))
    assert code == 2 and "is a folder" in err
    code, _, err = _show(capsys, str(ROOT / "patients" / "average_performer.yaml"))
    assert code == 1 and "expected a 'plan' document here, this is a 'patient'" in err
    code, _, err = _show(capsys, str(ROOT / "plans" / "strengthening.yaml"), "--json", "--markdown")
    assert code == 2


def test_show_imports_no_numerical_package():
    code = (
        "import sys\nfrom physio_dsl.cli import main\n"
        f"assert main(['show', {str(ROOT / 'plans' / 'strengthening.yaml')!r}, '--json']) == 0\n"
        "bad = [m for m in ('numba', 'numpy', 'torch', 'scipy') if m in sys.modules]\n"
        "assert not bad, bad\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr


def test_the_authoring_guides_short_plan_claims(tmp_path, capsys):
    """docs/authoring.md (issue 25, item 13): rep_seconds sets the expected length, a profile
    of another ability level is noted, and rotation is external rotation."""
    from physio_dsl.perception.catalogue import default_catalogue
    from physio_dsl.session.wording import demonstration

    lib = tmp_path / "patients"
    (lib / "patterns").mkdir(parents=True)
    low = (ROOT / "patients" / "low_performer.yaml").read_text("utf-8")
    (lib / "mrs_k.yaml").write_text(
        low.replace("id: low_performer", "id: mrs_k").replace(
            "tolerance: low", "tolerance: low\nability: 5"
        )
    )
    for day in ("struggling_day", "slow_decline"):
        text = (ROOT / "patients" / "patterns" / f"{day}.yaml").read_text("utf-8")
        (lib / "patterns" / f"{day}.yaml").write_text(text)
    (tmp_path / "plans").mkdir()
    (tmp_path / "plans" / "after_stroke.yaml").write_text(
        "kind: plan\nname: after_stroke\nability: 2\nside: left\nphases: [assistive, active]\n"
        "blocks: [abduction, flexion]\nsets_per_block: 2\n"
        "goal_reps: {assistive: {abduction: 5, flexion: 4}, active: {abduction: 4, flexion: 3}}\n"
        "rep_seconds: 5\nrest: {between_sets: 60, between_blocks: 120}\n"
        "evaluate:\n  patients: [mrs_k]\n  patterns: [struggling_day, slow_decline]\n",
        encoding="utf-8",
    )
    code, out, err = _show(capsys, str(tmp_path / "plans" / "after_stroke.yaml"))
    assert code == 0, err
    # (5 + 5 + 4 + 4 + 4 + 4 + 3 + 3) reps x 5 s + 4 x 60 s + 3 x 120 s = 760 s = 12.67 min.
    assert "about 12.7 minutes in all (every goal rep at 5 s, plus the rests)" in out
    assert "  - Patient 'mrs_k' has ability 5; the plan is for ability 2.\n" in out
    rotation = default_catalogue().exercises["rotation"]
    assert demonstration(rotation, "active", "left", 3).startswith(
        "left elbow bent 90° at the side, forearm turns out"
    )

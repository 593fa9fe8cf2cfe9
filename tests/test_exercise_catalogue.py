"""Issue 23, item 1: exercises as declared content, named by plans from the catalogues they see.

The shipped plan ``plans/gentle_mobility.yaml`` names two shipped exercises beyond the
paper's (pendulum, internal rotation) and one its clinic declares in
``plans/exercises/clinic.yaml`` (scaption). The expected words below are written out by
hand from those two files, not taken from the code that fills them in.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from physio_dsl.cli import main
from physio_dsl.compile.evaluation import plan_model
from physio_dsl.loader import load_plan
from physio_dsl.schema import StateSpec
from physio_dsl.session import wording

from .test_runtime_script import PATIENT_ID, drive

ROOT = Path(__file__).absolute().parent.parent
GENTLE = ROOT / "plans" / "gentle_mobility.yaml"
PLAN_TEXT = GENTLE.read_text(encoding="utf-8")
SCAPTION_WORDS = (
    "right arm lifts in the scapular plane, 30° in front of the side, thumb up, "
    "0° → 90° → 140°, elbow straight, then lowers"
)


def _problems(path: Path, capsys: pytest.CaptureFixture[str]) -> list[tuple[int, int, str, str]]:
    assert main(["validate", "--json", str(path)]) == 1
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    return [(p["line"], p["col"], p["loc"], p["message"]) for p in json.loads(out)["problems"]]


def _plan_copy(folder: Path, text: str = PLAN_TEXT, catalogue: str | None = None) -> Path:
    """The gentle plan in ``folder/plans`` (patients found by id from the shipped ones) with
    ``catalogue`` as its clinic's plans/exercises/clinic.yaml (default: the shipped one)."""
    (folder / ".git").mkdir(parents=True, exist_ok=True)  # the repository root: stop here
    plans = folder / "plans"
    (plans / "exercises").mkdir(parents=True, exist_ok=True)
    clinic = catalogue or (ROOT / "plans" / "exercises" / "clinic.yaml").read_text("utf-8")
    (plans / "exercises" / "clinic.yaml").write_text(clinic, encoding="utf-8")
    path = plans / "gentle_mobility.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def _line_col(path: Path, needle: str) -> tuple[int, int]:
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        if needle in line:
            return number, line.index(needle) + 1
    raise AssertionError(needle)


def test_a_plan_with_a_clinic_declared_exercise_validates(capsys):
    assert main(["validate", str(GENTLE), str(ROOT / "plans" / "exercises")]) == 0
    assert "ok: 2 file(s) valid" in capsys.readouterr().err


def test_show_says_where_each_exercise_is_declared_and_how_it_is_shown(capsys):
    assert main(["show", str(GENTLE)]) == 0
    out = capsys.readouterr().out
    assert (
        "  scaption: Scaption (elevation in the scapular plane) (catalogue clinic_shoulder, "
        "plans/exercises/clinic.yaml)\n"
        f'    the robot says "arm scaption" and demonstrates: {SCAPTION_WORDS}\n'
        "    on screen: the abduction animation; counted from the upper-arm IMU (peaks of "
        "the rotation angle); a full repetition covers 60-140°\n"
    ) in out
    assert "  pendulum: Pendulum (Codman) circles (catalogue upper_limb, " in out
    assert "counted from the upper-arm IMU (turns of the circle)" in out
    # The set table names each exercise by its title (the id is in the list above).
    assert (
        "    9      2      5  Scaption (elevation in the scapular plane)  active     1 of 2" in out
    )


def test_the_plan_simulates_with_its_exercises_in_the_records(tmp_path, capsys):
    out = tmp_path / "sim.jsonl"
    assert main(["sim", str(GENTLE), "--episodes", "4", "--seed", "3", "--out", str(out)]) == 0
    rows = [json.loads(line) for line in out.read_text().splitlines()]
    blocks = ["pendulum", "scaption", "internal_rotation"]
    # 2 phases x 3 blocks x 2 sets: each exercise twice in a row, in block order.
    per_episode = [e for _ in range(2) for e in blocks for _ in range(2)]
    assert [r["exercise"] for r in rows] == per_episode * (len(rows) // 12)
    assert len(rows) == 4 * 6 * 12  # 4 episodes x 2 patients x 3 patterns, 12 sets each
    assert rows[2]["robot_action"].startswith("instruct-assistive-scaption-set-1-reps-")


def test_the_exercise_state_feature_codes_the_paper_s_three_first():
    bundle = load_plan(GENTLE)
    assert bundle.plan.exercise_codes() == (
        "abduction",
        "flexion",
        "rotation",
        "pendulum",
        "scaption",
        "internal_rotation",
    )
    model = plan_model(bundle, StateSpec(features=[{"kind": "exercise"}]))
    assert [int(c) for c in model.session.exercise] == [3, 3, 4, 4, 5, 5] * 2
    assert [int(c) for c in model.state.card] == [6]  # the paper's three and three more
    assert wording.feature_label(None, "exercise", 4, model.exercise_names) == "scaption"
    # The paper's plan keeps its three codes.
    paper = plan_model(
        load_plan(ROOT / "plans" / "paper_uniform_10.yaml"),
        StateSpec(features=[{"kind": "exercise"}]),
    )
    assert [int(c) for c in paper.state.card] == [3]
    assert [int(c) for c in paper.session.exercise] == [0, 0, 0, 1, 1, 1, 2, 2, 2] * 2


def test_a_misspelt_exercise_is_a_positioned_error_with_a_suggestion(tmp_path, capsys):
    path = _plan_copy(
        tmp_path,
        PLAN_TEXT.replace("blocks: [pendulum, scaption,", "blocks: [pendulm, scaption,").replace(
            "  pendulum: 10\n", "  pendulm: 10\n"
        ),
    )
    line, col = _line_col(path, "pendulm, scaption")
    [(got_line, got_col, loc, message)] = _problems(path, capsys)
    assert (got_line, got_col, loc) == (line, col, "blocks, item 1")
    assert message.startswith("unknown exercise 'pendulm'; did you mean 'pendulum'? (known: ")
    # The clinic's exercise is among the known ones, and both catalogues are named.
    assert "scaption" in message and "plans/exercises/clinic.yaml" in message
    assert "perception/exercises.yaml" in message


def test_a_goal_for_a_misspelt_exercise_names_the_blocks(tmp_path, capsys):
    path = _plan_copy(tmp_path, PLAN_TEXT.replace("  scaption: 6\n", "  scaptoin: 6\n"))
    line, col = _line_col(path, "scaptoin")
    assert _problems(path, capsys) == [
        (
            line,
            col,
            "goal_reps",
            "unknown exercise 'scaptoin'; did you mean 'scaption'? "
            "(allowed: pendulum, scaption, internal_rotation)",
        )
    ]


def test_without_the_clinic_s_catalogue_its_exercise_is_unknown(tmp_path, capsys):
    path = _plan_copy(tmp_path)
    (path.parent / "exercises" / "clinic.yaml").unlink()
    [(_, _, loc, message)] = _problems(path, capsys)
    assert loc == "blocks, item 2"
    assert message.startswith("unknown exercise 'scaption' (known: abduction, bent_over_row, ")


def test_an_exercise_the_robot_cannot_demonstrate_cannot_be_planned(tmp_path, capsys):
    clinic = (ROOT / "plans" / "exercises" / "clinic.yaml").read_text("utf-8")
    no_picture = clinic.replace("    animation: abduction  # the front view shows it best\n", "")
    path = _plan_copy(tmp_path, catalogue=no_picture)
    line, col = _line_col(path, "scaption, internal_rotation]")
    [(got_line, got_col, loc, message)] = _problems(path, capsys)
    assert (got_line, got_col, loc) == (line, col, "blocks, item 2")
    assert message == (
        f"exercise 'scaption' (catalogue 'clinic_shoulder', {path.parent}/exercises/clinic.yaml)"
        " has no animation: the robot cannot demonstrate it; add it to its entry"
    )


def test_a_broken_clinic_catalogue_reports_its_own_problems(tmp_path, capsys):
    clinic = (ROOT / "plans" / "exercises" / "clinic.yaml").read_text("utf-8")
    broken = clinic.replace("    animation: abduction", "    animation: cartwheel")
    path = _plan_copy(tmp_path, catalogue=broken)
    problems = _problems(path, capsys)
    catalogue = path.parent / "exercises" / "clinic.yaml"
    line, _ = _line_col(catalogue, "animation: cartwheel")
    files = {(p[0], p[2]) for p in problems}
    # Its own problem at its line, and the plan's blocks say why scaption is missing.
    assert (line, "exercises.scaption.animation") in files
    assert any(p[2] == "blocks, item 2" and "unknown exercise 'scaption'" in p[3] for p in problems)


def test_a_demonstration_with_an_unknown_placeholder_is_an_error(tmp_path, capsys):
    clinic = (ROOT / "plans" / "exercises" / "clinic.yaml").read_text("utf-8")
    path = tmp_path / "clinic.yaml"
    path.write_text(clinic.replace("{arm} {lift} in", "{hand} {lift} in"), encoding="utf-8")
    [(_, _, loc, message)] = _problems(path, capsys)
    assert loc == "exercises.scaption.demonstration"
    assert message.endswith(
        "unknown placeholder(s) {hand} (allowed: {arm}, {elbow}, {lift}, {lower})"
    )


def test_a_library_s_exercises_folder_is_where_its_plans_look(tmp_path, capsys):
    lib = tmp_path / "clinic_library"
    (lib / "exercises").mkdir(parents=True)
    (lib / "exercises" / "clinic.yaml").write_text(
        (ROOT / "plans" / "exercises" / "clinic.yaml").read_text("utf-8"), encoding="utf-8"
    )
    for name in ("low_performer", "average_performer"):
        (lib / f"{name}.yaml").write_text((ROOT / "patients" / f"{name}.yaml").read_text("utf-8"))
    (lib / "patterns").symlink_to(ROOT / "patients" / "patterns", target_is_directory=True)
    (tmp_path / ".git").mkdir()
    path = tmp_path / "plan.yaml"
    path.write_text(
        PLAN_TEXT.replace("  policies: [", "  library: clinic_library\n  policies: ["),
        encoding="utf-8",
    )
    bundle = load_plan(path)
    assert bundle.exercises["scaption"].path == (lib / "exercises" / "clinic.yaml").resolve()
    assert bundle.exercises["pendulum"].catalogue == "upper_limb"


def test_the_walkthrough_engine_speaks_and_shows_the_catalogue_s_words():
    from physio_dsl.walkthrough.runner import SessionRunner

    runner = SessionRunner.from_plan(GENTLE, "average_performer", "linear", "fixed", 0)
    first = runner.instruction
    assert first.spoken == "Do 10 reps of assistive pendulum circles with your right arm."
    assert first.demonstration == (
        "leaning forward, the right arm hangs loose and swings in small circles; "
        "the left hand helps it along (10×)."
    )
    assert first.animation == "pendulum" and first.view == "side view"
    runner.step()
    runner.step()
    third = runner.instruction
    assert third.spoken == "Do 6 reps of assistive scaption with your right arm."
    assert third.demonstration == f"{SCAPTION_WORDS}; the left hand helps it along (6×)."
    assert third.animation == "abduction" and third.view == "front view"


def _live(tmp_path: Path) -> Any:
    from physio_dsl.runtime.session import open_live_session

    # Without the plan's rests and limits: the script answers at once (a rest would wait
    # its time on the wall clock) and overrides set 5 with fewer reps than min_reps.
    text = PLAN_TEXT.replace("rest: {between_sets: 30, between_blocks: 60}\n", "")
    text = text[: text.index("safety:")] + text[text.index("evaluate:") :]
    plan = _plan_copy(tmp_path, text)
    return open_live_session(plan, PATIENT_ID, "average_performer", "heuristic", tmp_path / "log")


def test_a_scripted_live_session_instructs_the_catalogue_s_exercises(tmp_path):
    session = _live(tmp_path)
    seen = drive(session)
    kinds = [m["type"] for m in seen]
    assert kinds[0] == "hello" and kinds[-1] == "end" and "error" not in kinds
    assert len(session.journal.records) == 12
    first = {}
    for m in seen:
        if m["type"] == "instruction":
            first.setdefault(m["set"], m)
    assert [first[s]["exercise"] for s in (1, 3, 5, 7)] == [
        "pendulum",
        "scaption",
        "internal_rotation",
        "pendulum",
    ]
    assert first[3]["animation"] == "abduction-assistive-right"
    assert first[5]["animation"] == "internal_rotation-assistive-right"
    assert first[3]["utterance"].endswith("of assistive scaption with your right arm.")
    assert first[5]["demonstration"].startswith(
        "right elbow bent 90° at the side, forearm turns in across the body"
    )
    assert [r["exercise"] for r in session.journal.records][:6] == [
        "pendulum",
        "pendulum",
        "scaption",
        "scaption",
        "internal_rotation",
        "internal_rotation",
    ]


def test_the_kernel_s_exercise_state_equals_the_twin_s_on_the_gentle_plan(jit):
    from physio_dsl.compile import compile_model
    from physio_dsl.schema import ActionSpec

    from .twin_runs import kernel_and_twin

    bundle = load_plan(GENTLE)
    case = {
        "plan": bundle.plan,
        "patients": list(bundle.patients),
        "patterns": list(bundle.patterns),
        "reward": bundle.reward,
        "state": StateSpec(features=[{"kind": "exercise"}, {"kind": "set_in_block"}]),
        "actions": ActionSpec(),
    }
    model = compile_model(
        case["plan"], case["patients"], case["patterns"], case["reward"], state=case["state"]
    )
    # exercise (6 codes: pendulum 3, scaption 4, internal_rotation 5) then set in block (2).
    by_hand = [code * 2 + s for code, s in zip([3, 3, 4, 4, 5, 5] * 2, [0, 1] * 6, strict=True)]
    for policy, e, result, twin in kernel_and_twin(case, model, 5, 1):
        assert [r["state"] for r in twin] == by_hand, policy
        assert [int(result.state[e, s]) for s in range(12)] == by_hand, policy

"""The affected side (plan `side:`): the robot's words, demonstration, figure and sensors."""

from __future__ import annotations

import json

import pytest
from conftest import PLAN

from physio_dsl.cli import main
from physio_dsl.loader import load_plan
from physio_dsl.walkthrough.media import animation_frames
from physio_dsl.walkthrough.runner import SessionRunner, find_patient, find_pattern


def _runner(side: str) -> SessionRunner:
    bundle = load_plan(PLAN)
    plan = bundle.plan.model_copy(update={"side": side})
    bundle = bundle._replace(plan=plan)
    return SessionRunner(
        bundle, find_patient(bundle, "low_performer"), find_pattern(bundle, "linear")
    )


def test_the_shipped_default_is_the_right_arm():
    ins = _runner("right").instruction
    assert ins.side == "right"
    assert ins.spoken == "Do 10 reps of assistive abduction with your right arm."
    assert ins.demonstration == (
        "right arm lifts sideways 0° → 90° → 150°, elbow straight, then lowers; the left hand "
        "helps it along (10×)."
    )
    assert ins.sensors == "IMUs on the right wrist and right upper arm"


def test_a_left_arm_plan_says_left_and_mirrors_the_figure():
    ins = _runner("left").instruction
    assert ins.spoken == "Do 10 reps of assistive abduction with your left arm."
    assert ins.demonstration.startswith("left arm lifts sideways")
    assert "the right hand helps it along" in ins.demonstration
    assert ins.sensors == "IMUs on the left wrist and left upper arm"
    flip = str.maketrans("/\\", "\\/")
    right = animation_frames("abduction", "assistive", "right")
    for r_frame, l_frame in zip(right, ins.frames, strict=True):
        for r_line, l_line in zip(r_frame, l_frame, strict=True):
            # The picture mirrored about its 15-column width, slashes flipped.
            assert l_line.rstrip() == r_line.ljust(15)[::-1].translate(flip).rstrip()


def test_both_arms_lift_together():
    ins = _runner("both").instruction
    assert ins.spoken == "Do 10 reps of assistive abduction with both arms."
    assert ins.demonstration.startswith("both arms lift sideways 0° → 90° → 150°")
    top = animation_frames("abduction", "active", "both")[2]
    assert top[0].strip() == "\\     /"  # both hands up at the end of the movement


def test_an_unknown_side_is_a_positioned_error(tmp_path, capsys):
    text = PLAN.read_text().replace("feedback: after_block", "feedback: after_block\nside: up")
    path = tmp_path / "plan.yaml"
    path.write_text(text)
    assert main(["validate", "--json", str(path)]) == 1
    problems = json.loads(capsys.readouterr().out)["problems"]
    assert [(p["loc"], p["message"]) for p in problems] == [
        ("side", "must be one of 'left', 'right' or 'both', got 'up'")
    ]


@pytest.mark.parametrize("side", ["left", "right", "both"])
def test_every_side_draws_every_exercise_and_mode(side):
    for exercise in ("abduction", "flexion", "rotation"):
        for mode in ("assistive", "active", "resistive"):
            frames = animation_frames(exercise, mode, side)
            assert len(frames) == 4 and all(len(f) == 6 for f in frames)

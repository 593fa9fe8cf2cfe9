"""Courses (issue 13 item 1): the rules between sessions by hand, the capacity scale in the
kernel by hand, validation with positions, and the shipped course end to end."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from physio_dsl.cli import main
from physio_dsl.compile import compile_model
from physio_dsl.courses.simulate import simulate_course
from physio_dsl.loader.course import load_course
from physio_dsl.schema import PatientProfile, PerformancePattern
from physio_dsl.schema.course import CourseSpec
from physio_dsl.sim.course_rules import SessionSummary, capacity_on, next_stage
from physio_dsl.sim.simulate import simulate

ROOT = Path(__file__).resolve().parents[1]
COURSE = ROOT / "plans" / "courses" / "shoulder_six_weeks.yaml"


def _spec(**over) -> CourseSpec:
    data = {
        "kind": "course",
        "name": "c",
        "patient": "average_performer",
        "patterns": ["linear"],
        "stages": ["a.yaml", "b.yaml", "c.yaml"],
        "weeks": 2,
        "progression": {"sessions": 2, "pe_at_most": 4, "achieved_at_least_percent": 90},
        "regression": {"pe_at_least": 8, "achieved_below_percent": 60},
        "fatigue": {"within_days": 2, "carry": 0.2},
        "gain_per_week": 0.05,
    }
    data.update(over)
    return CourseSpec.model_validate(data)


@pytest.mark.parametrize(
    "stage, streak, pe, done, expected",
    [
        # two qualifying sessions in a row move on, and the streak starts again
        (0, 0, 3.0, 95.0, (0, 1, None)),
        (0, 1, 4.0, 90.0, (1, 0, "progressed")),
        # the exertion limit and the reps limit are both needed to qualify
        (0, 1, 4.1, 100.0, (0, 0, None)),
        (0, 1, 2.0, 89.9, (0, 0, None)),
        # nothing heard: cannot qualify (and cannot regress on exertion)
        (0, 1, math.nan, 100.0, (0, 0, None)),
        # the last stage stays the last
        (2, 1, 3.0, 95.0, (2, 2, None)),
        # very hard, or a drop in reps, goes back a stage; not below the first
        (1, 1, 8.0, 95.0, (0, 0, "regressed")),
        (2, 0, 3.0, 59.0, (1, 0, "regressed")),
        (0, 1, 9.0, 95.0, (0, 0, None)),
    ],
)
def test_progression_and_regression_by_hand(stage, streak, pe, done, expected):
    step = next_stage(_spec(), stage, streak, SessionSummary(pe, done), n_stages=3)
    assert (step.stage, step.streak, step.event) == expected


def test_capacity_grows_by_week_and_fatigue_carries_over_close_sessions():
    spec = _spec()
    # day 14: two weeks of 5% growth, 1.05^2 = 1.1025; no fatigue after 3 days
    assert capacity_on(spec, 14, 3, 6.0) == pytest.approx(1.1025)
    # day 7 after a session 2 days before at mean PE 5: 1.05 x (1 - 0.2 x 0.5) = 0.945
    assert capacity_on(spec, 7, 2, 5.0) == pytest.approx(0.945)
    # the first session (no session before) carries nothing
    assert capacity_on(spec, 0, math.inf, math.nan) == 1.0


def test_the_kernel_scales_the_days_capacity(paper_bundle):
    # A noise-free patient on a constant 0.8 day: baseline = round_half_up(10 x 0.8 x c).
    patient = PatientProfile.model_validate(
        {
            "kind": "patient",
            "id": "steady",
            "tolerance": "average",
            "pe": {"under_1rep": 1.8, "over_1rep": 5.5, "optimal": 3.0, "saturation_reps": 5},
            "noise_sd": 0.0,
        }
    )
    pattern = PerformancePattern.model_validate(
        {"kind": "pattern", "id": "flat", "curve": {"kind": "constant", "value": 0.8}}
    )
    model = compile_model(paper_bundle.plan, [patient], [pattern], paper_bundle.reward)
    capacity = np.array([1.0, 0.5, 1.25, 0.0])
    result = simulate(model, "fixed", np.zeros(4, int), np.zeros(4, int), capacity=capacity)
    assert result.baseline[:, 0].tolist() == [8, 4, 10, 0]


def test_a_course_validates_with_positions(tmp_path, capsys):
    text = COURSE.read_text().replace("days: [0, 2, 4]", "days: [0, 9]")
    text = text.replace("start_stage: 1", "start_stage: 3")
    bad = tmp_path / "plans" / "courses" / "bad.yaml"
    bad.parent.mkdir(parents=True)
    for name in ("early_mobility.yaml", "strengthening.yaml"):
        (tmp_path / "plans" / name).write_text((ROOT / "plans" / name).read_text())
    (tmp_path / "patients").symlink_to(ROOT / "patients", target_is_directory=True)
    (tmp_path / "policies").symlink_to(ROOT / "policies", target_is_directory=True)
    bad.write_text(text)
    assert main(["validate", "--json", str(bad)]) == 1
    problems = json.loads(capsys.readouterr().out)["problems"]
    got = [(p["loc"], p["message"]) for p in problems]
    assert ("start_stage", "start_stage 3 but the course has 2 stage(s)") in got
    assert ("days", "days are weekdays 0 (Monday) to 6 (Sunday), got [0, 9]") in got
    assert all(p["line"] > 1 for p in problems)


def test_the_shipped_course_is_reproducible_and_progresses():
    bundle = load_course(COURSE)
    a = simulate_course(bundle, courses=40, seed=3)
    b = simulate_course(bundle, courses=40, seed=3)
    assert np.array_equal(a.stage, b.stage) and np.array_equal(a.reward, b.reward, equal_nan=True)
    assert a.stage.shape == (40, 18)
    # Missed sessions keep the stage; everybody starts at early mobility.
    assert (a.stage[:, 0] == 0).all()
    assert 0.8 < a.attended.mean() < 1.0
    first = a.first_progression()
    # Progressing needs two qualifying sessions: never before the second session.
    assert first.min() == 0 or first[first > 0].min() >= 2
    for c in range(40):
        for k in range(1, 18):
            if a.stage[c, k] > a.stage[c, k - 1]:
                assert a.event[c, k - 1] == "progressed"


def test_physio_course_writes_the_report(tmp_path, capsys):
    assert main(["course", str(COURSE), "--out", str(tmp_path), "--courses", "20"]) == 0
    folder = tmp_path / "shoulder_six_weeks"
    summary = json.loads((folder / "summary.json").read_text())
    assert summary["courses"] == 20 and summary["sessions"] == 18
    assert len(summary["per_session"]["mean_pe"]) == 18
    rows = (folder / "sessions.csv").read_text().splitlines()
    assert len(rows) == 1 + 20 * 18
    assert (folder / "trajectory.png").stat().st_size > 10_000
    assert "**Progression.**" in (folder / "report.md").read_text()


def test_bad_course_input_is_one_message_and_exit_1(tmp_path, capsys):
    assert main(["course", str(tmp_path / "missing.yaml")]) == 1
    err = capsys.readouterr().err
    assert "missing.yaml:1:1: -: file not found" in err and "Traceback" not in err
    # A stage with another number of sets than the first is refused at its position.
    for name in ("patients", "policies"):
        (tmp_path / name).symlink_to(ROOT / name, target_is_directory=True)
    (tmp_path / "plans").mkdir()
    short = tmp_path / "plans" / "short.yaml"
    plan = (ROOT / "plans" / "early_mobility.yaml").read_text()
    short.write_text(plan.replace("sets_per_block: 3", "sets_per_block: 2"))
    course = tmp_path / "course.yaml"
    text = COURSE.read_text().replace(
        "stages: [../early_mobility.yaml, ../strengthening.yaml]",
        f"stages: [{ROOT / 'plans' / 'early_mobility.yaml'}, {short}]",
    )
    course.write_text(text.replace("../../patients/patterns", str(ROOT / "patients" / "patterns")))
    assert main(["course", str(course)]) == 1
    err = capsys.readouterr().err
    assert (
        "stages, item 2: stage 2 has 12 sets but stage 1 has 18" in err and "Traceback" not in err
    )

"""What the robot perceived, in the runner and on the patient panel (plans with perception)."""

from __future__ import annotations

import json
from pathlib import Path

from conftest import ROOT, screen_text

from physio_dsl.cli import main
from physio_dsl.walkthrough.runner import Perceived, SessionRunner
from tui import make_app

SENSING = ROOT / "plans" / "perception" / "paper_uniform_10_paper_sensing.yaml"


def make(plan, policy="heuristic", seed=1):
    return SessionRunner.from_plan(plan, "low_performer", "struggling_day", policy, seed)


def run(runner):
    while not runner.done:
        runner.step()
    return runner


def _unheard_plan(tmp_path: Path) -> Path:
    """The paper-sensing plan with a robot that never understands the answer."""
    text = SENSING.read_text(encoding="utf-8")
    text = text.replace("../../", f"{ROOT}/")  # the cohort and policies, from anywhere
    text = text.replace("unrecognised_rate: 0.0", "unrecognised_rate: 1.0")
    path = tmp_path / "unheard.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def test_no_perception_declared_no_perceived(plan):
    r = run(make(plan))
    assert not r.perception_declared
    assert all(rec.perceived is None for rec in r.sets)
    # perfect and exact: the robot counts and hears the truth
    assert all(rec.outcome.observed_reps == rec.outcome.achieved_reps for rec in r.sets)


def test_perceived_fields_follow_the_outcome():
    r = run(make(SENSING))
    assert r.perception_declared
    for rec in r.sets:
        seen, o = rec.perceived, rec.outcome
        assert isinstance(seen, Perceived)
        assert (seen.observed_reps, seen.achieved_reps) == (o.observed_reps, o.achieved_reps)
        assert (seen.asked, seen.reported_pe, seen.true_pe) == (
            o.pe_asked,
            o.reported_pe,
            o.pe_score,
        )
        assert seen.reps_text == f"robot counted {o.observed_reps} of {o.achieved_reps}"
        if not o.pe_asked:
            assert seen.pe_text is None and seen.reported_pe is None and not seen.understood
    # seed 1: the counter misses a rep in set 8, and set 3's true 2.4 is heard as 4
    s3, s8 = r.sets[2].perceived, r.sets[7].perceived
    assert s3.understood and s3.pe_text == "heard 4 · true 2.4"
    assert s8.reps_text == "robot counted 5 of 6"
    # whole scores are heard (round: true); the truth keeps its decimals
    heard = [rec.perceived.reported_pe for rec in r.sets if rec.perceived.understood]
    assert len(heard) == 6 and all(h == int(h) for h in heard)


def test_not_understood_says_it_will_ask_again(tmp_path):
    r = run(make(_unheard_plan(tmp_path)))
    asked = [rec.perceived for rec in r.sets if rec.outcome.pe_asked]
    assert len(asked) == 6
    for seen in asked:
        assert seen.reported_pe is None and not seen.understood
        assert seen.pe_text == "not understood — will ask again"
    # nothing heard: the PE band feature never leaves "no answer yet" (for states that have it)
    assert all(row["reported_pe"] is None for row in r.records())


def test_agent_sees_the_perceived_reps(plan):
    """The same patient (common random numbers) with and without perception error: the
    agents agree until the counter misses a rep in set 8, then the perceiving one sees less."""
    a, b = make(SENSING), make(plan)
    for s in range(1, 10):
        fa = {f.name: f for f in a.agent.features}
        fb = {f.name: f for f in b.agent.features}
        if s < 9:
            assert fa == fb and a.instruction.instructed_reps == b.instruction.instructed_reps
        a.step(), b.step()
        assert a.last.outcome.baseline_reps == b.last.outcome.baseline_reps
    # before set 10: set 9's avg reps came from 5 counted reps against 6 really done
    assert a.agent.features[2].label == "avg reps 50-59.9%"
    assert b.agent.features[2].label == "avg reps 60-69.9%"
    assert a.agent.state == a.core.state() != b.agent.state


def test_export_matches_physio_sim_with_perception(tmp_path):
    """The runner's log carries observed_reps and reported_pe exactly as ``physio sim``."""
    sim_out = tmp_path / "sim.jsonl"
    args = ["sim", str(SENSING), "--patient", "low_performer", "--pattern", "struggling_day"]
    assert main([*args, "--policy", "heuristic", "--seed", "1", "--out", str(sim_out)]) == 0
    expected = [json.loads(line) for line in sim_out.read_text().splitlines()]
    r = run(make(SENSING))
    got = [
        json.loads(line) for line in r.export_jsonl(tmp_path / "tui.jsonl").read_text().splitlines()
    ]
    assert len(got) == len(expected) == 18
    for e, g in zip(expected, got, strict=True):
        assert list(g)[: len(e)] == list(e)  # same keys, same order, extras after
        assert {k: g[k] for k in e} == e
    assert "observed_reps" in expected[0] and "reported_pe" in expected[0]
    assert [g["observed_reps"] for g in got] != [g["achieved_reps"] for g in got]
    assert expected[2]["reported_pe"] == 4.0 and expected[2]["pe_score"] == 2.4


async def test_patient_panel_shows_what_the_robot_perceived(tmp_path):
    app = make_app(SENSING, "low_performer", "struggling_day", "heuristic", 1, animate=False)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press("space")
        text = screen_text(app)
        assert "robot counted 7 of 7" in text and "heard" not in text
        await pilot.press("space", "space")
        text = screen_text(app)
        assert "robot counted 6 of 6" in text and "heard 4 · true 2.4" in text
        await pilot.press(*["space"] * 5)
        assert "robot counted 5 of 6" in screen_text(app)


async def test_no_perception_lines_without_a_declared_error(plan):
    app = make_app(plan, "low_performer", "struggling_day", "heuristic", 1, animate=False)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press("space", "space", "space")
        text = screen_text(app)
        assert "robot counted" not in text and "heard" not in text


async def test_not_understood_on_the_panel(tmp_path):
    plan = _unheard_plan(tmp_path)
    app = make_app(plan, "low_performer", "struggling_day", "heuristic", 1, animate=False)
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("space", "space", "space")
        assert "not understood — will ask again" in screen_text(app)

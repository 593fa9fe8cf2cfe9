"""Safety limits in a walkthrough: the shield's instruction, confirmed overrides, live sets."""

from __future__ import annotations

import pytest
from conftest import ROOT, screen_text

from physio_dsl.errors import PhysioError
from physio_dsl.walkthrough.runner import SessionRunner
from tui import make_app
from tui.screens import WizardScreen

# early_mobility: min_reps 2, max_reps 10, max_increase 2 reps, rest at PE >= 8, ease off
# after 2 sets below 60%, stop after 2 sets at PE >= 9.
PLAN = ROOT / "plans" / "early_mobility.yaml"


def make(policy: str = "heuristic") -> SessionRunner:
    return SessionRunner.from_plan(PLAN, "low_performer", "linear", policy, 1)


def test_override_outside_the_limits_needs_confirmation():
    r = make()
    with pytest.raises(PhysioError) as err:
        r.step_wizard(14)
    assert str(err.value) == (
        "14 reps is outside the plan's safety limits (rule max_reps allows 10); confirm to "
        "instruct 14 anyway"
    )
    assert r.set_number == 1  # nothing was played
    assert r.override_check(14) == (10, "max_reps")
    assert r.override_check(1) == (2, "min_reps")
    rec = r.step_wizard(14, confirmed=True)
    assert rec.outcome.instructed_reps == 14 and rec.outcome.requested_reps == 14
    assert rec.outcome.shield == "confirmed_override"
    row = list(r.records())[-1]
    assert (row["requested_reps"], row["instructed_reps"], row["shield"]) == (
        14,
        14,
        "confirmed_override",
    )
    # Within the limits no confirmation is needed and nothing is logged: set 1 was 14,
    # so 2 more allows 16, capped at max_reps 10.
    rec = r.step_wizard(9)
    assert (rec.outcome.instructed_reps, rec.outcome.shield) == (9, None)


def test_live_set_takes_the_count_and_score_as_perceived():
    r = make()
    first = r.instruction
    assert first is not None and first.requested_reps == first.instructed_reps
    rec = r.step_live(counted=3, pe=None, answer=None)
    assert rec.outcome.achieved_reps == 3 and rec.outcome.observed_reps == 3
    assert rec.reply.source == "live" and list(r.records())[-1]["source"] == "policy"
    r.step_live(counted=8, pe=None, answer=None)
    rec = r.step_live(counted=8, pe=9.0, answer="that was really hard")  # block end: asked
    assert rec.outcome.pe_asked and rec.outcome.reported_pe == 9.0
    assert rec.reply.answer == "that was really hard"
    event = r.safety_event()  # PE 9 >= 8 with on_high_pe: rest
    assert event is not None and (event.kind, event.rule, event.seconds) == (
        "rest",
        "stop_if_pe_at_least",
        90,
    )
    with pytest.raises(PhysioError, match="between 0 and 10"):
        r.step_live(counted=5, pe=11.0, answer=None)


def test_two_near_maximal_answers_stop_the_session():
    r = make()
    for _ in range(2):  # two blocks, each ending at PE 9.5
        r.step_live(counted=6, pe=None, answer=None)
        r.step_live(counted=6, pe=None, answer=None)
        r.step_live(counted=6, pe=9.5, answer=None)
    event = r.safety_event()
    assert event is not None and (event.kind, event.rule) == ("stop", "max_sets_at_high_pe")
    assert r.instruction is not None and r.instruction.instructed_reps == 0
    rec = r.step()
    assert rec.outcome.skipped and rec.outcome.shield == "max_sets_at_high_pe"
    assert rec.outcome.reward == 0.0 and rec.outcome.achieved_reps == 0


async def test_tui_wizard_asks_before_crossing_a_limit(tmp_path):
    app = make_app(
        PLAN, "low_performer", "linear", "heuristic", 1, animate=False, export_dir=tmp_path
    )
    async with app.run_test(size=(80, 24)) as pilot:
        runner = app.runner
        await pilot.press("w", "1", "4", "enter")
        assert isinstance(app.screen, WizardScreen)  # warned, not sent
        assert "outside the safety limits (max_reps allows 10)" in screen_text(app)
        await pilot.press("enter")  # the same number again: confirmed
        assert not isinstance(app.screen, WizardScreen)
        out = runner.sets[-1].outcome
        assert (out.instructed_reps, out.shield) == (14, "confirmed_override")


async def test_robot_panel_says_when_a_limit_changed_the_instruction(tmp_path):
    app = make_app(
        PLAN, "low_performer", "linear", "heuristic", 1, animate=False, export_dir=tmp_path
    )
    async with app.run_test(size=(100, 40)) as pilot:
        runner = app.runner
        runner.step_live(counted=2, pe=None, answer=None, override=2)  # 2 reps, all done
        app.redraw()
        await pilot.pause()
        ins = runner.instruction  # the heuristic asks the goal again: 8, but 2 + 2 is 4
        assert (ins.requested_reps, ins.instructed_reps, ins.shield) == (8, 4, "max_increase")
        assert "Limit asked 8 → 4 (max_increase)" in screen_text(app)

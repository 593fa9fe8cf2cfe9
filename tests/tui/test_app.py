"""Pilot tests: drive the walkthrough through every control at 80x24."""

from __future__ import annotations

import json

import pytest
from conftest import screen_text
from textual.widgets import HelpPanel, OptionList

from physio_dsl.cli import main
from tui import make_app
from tui.app import AUTOPLAY_DELAYS
from tui.screens import PickerScreen, RoleplayScreen, WizardScreen

SIZE = (80, 24)


def app_for(plan, tmp_path, policy="heuristic", seed=1):
    return make_app(
        plan, "low_performer", "struggling_day", policy, seed, animate=False, export_dir=tmp_path
    )


async def test_full_session_through_every_control(plan, tmp_path):
    app = app_for(plan, tmp_path)
    async with app.run_test(size=SIZE) as pilot:
        runner = app.runner
        text = screen_text(app)
        assert "Set 1/18" in text and "“Do 10 reps of assistive abduction" in text
        assert "instruct-assistive-abduction-set-1-reps-10" in text
        assert "Waiting for set 1" in text and "baseline hidden" in text

        await pilot.press("space")
        assert runner.set_number == 2
        assert "Set 2/18" in screen_text(app)
        await pilot.press("n")
        assert runner.set_number == 3

        # reveal the baseline
        await pilot.press("b")
        assert runner.baseline_revealed
        assert f"next: {runner.current_baseline()}" in screen_text(app)

        # wizard: set 3 with 5 reps typed in
        await pilot.press("w")
        assert isinstance(app.screen, WizardScreen)
        await pilot.press("0", "enter")  # 0 is refused, the dialog stays
        assert isinstance(app.screen, WizardScreen)
        await pilot.press("backspace", "5", "enter")
        assert not isinstance(app.screen, WizardScreen)
        assert runner.sets[-1].outcome.instructed_reps == 5
        assert runner.sets[-1].instruction.source == "wizard"

        # role-play: set 4, 6 reps done, answered with a PE of 4
        await pilot.press("p")
        assert isinstance(app.screen, RoleplayScreen)
        await pilot.press("6", "enter", "4", "enter")
        rec = runner.sets[-1]
        assert (rec.outcome.set_number, rec.outcome.achieved_reps, rec.outcome.pe_score) == (
            4,
            6,
            4.0,
        )
        assert "(role-play)" in screen_text(app)

        # escape cancels a dialog without doing a set
        await pilot.press("w", "escape")
        assert runner.set_number == 5

        # autoplay with speed changes plays the rest of the session
        await pilot.press("plus")
        assert app.speed == 3
        await pilot.press("minus", "minus")
        assert app.speed == 1
        for _ in range(len(AUTOPLAY_DELAYS)):
            await pilot.press("plus")
        assert app.speed == len(AUTOPLAY_DELAYS) - 1
        await pilot.press("a")
        assert app.autoplay_timer is not None
        for _ in range(200):
            if runner.done:
                break
            await pilot.pause(0.05)
        assert runner.done and len(runner.sets) == 18
        await pilot.pause()
        assert app.autoplay_timer is None
        text = screen_text(app)
        assert "Session complete" in text and f"{runner.total_reward:.2f}" in text

        # stepping past the end only tells the user
        await pilot.press("space")
        assert len(runner.sets) == 18

        # export
        await pilot.press("e")
        assert app.last_export is not None and app.last_export.parent == tmp_path
        rows = [json.loads(x) for x in app.last_export.read_text().splitlines()]
        assert [r["set"] for r in rows] == list(range(1, 19))
        assert rows[2]["instructed_reps"] == 5 and rows[2]["source"] == "wizard"
        assert rows[3]["source"] == "role-play" and rows[3]["pe_score"] == 4.0

        # help panel toggles
        await pilot.press("question_mark")
        assert app.screen.query(HelpPanel)
        await pilot.press("question_mark")
        assert not app.screen.query(HelpPanel)

        # restart with a new seed
        await pilot.press("r")
        assert runner.seed == 2 and runner.set_number == 1 and not runner.sets
        assert "Set 1/18" in screen_text(app)

        await pilot.press("q")
    assert app.return_code == 0


async def test_roleplay_rejects_a_score_off_the_scale(plan, tmp_path):
    app = app_for(plan, tmp_path)
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("p", "6", "enter", "1", "2", "enter")  # PE 12 is off the scale
        assert isinstance(app.screen, RoleplayScreen)
        assert "between 0 and 10" in str(app.screen.query_one("#dialog-error").render())
        assert app.runner.set_number == 1
        await pilot.press("escape")
        assert app.runner.set_number == 1


async def test_pickers_open_without_options(plan, tmp_path):
    app = make_app(plan, animate=False, export_dir=tmp_path)
    async with app.run_test(size=SIZE) as pilot:
        assert isinstance(app.screen, PickerScreen)
        assert app.runner is None
        text = screen_text(app)
        assert "low_performer" in text and "struggling_day" in text and "heuristic" in text
        # patient: second entry; pattern: first; policy: fourth (oracle)
        await pilot.press("down", "enter")
        await pilot.press("enter")
        await pilot.press("down", "down", "down", "enter")
        await pilot.pause()
        r = app.runner
        assert r is not None
        assert (r.patient.id, r.pattern.id, r.policy.name) == (
            "average_performer",
            "struggling_day",
            "oracle",
        )
        assert "Set 1/18" in screen_text(app)
        focused = app.screen.query(OptionList)
        assert not focused  # back on the session screen


async def test_partial_options_preselect_the_pickers(plan, tmp_path):
    app = make_app(plan, patient="high_performer", policy="fixed", animate=False)
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("enter", "enter", "enter")
        await pilot.pause()
        r = app.runner
        assert (r.patient.id, r.pattern.id, r.policy.name) == (
            "high_performer",
            "struggling_day",
            "fixed",
        )


@pytest.mark.parametrize("size", [(80, 24), (60, 20), (40, 12), (200, 60)])
async def test_any_size_renders_and_resizes(plan, tmp_path, size):
    app = app_for(plan, tmp_path, policy="oracle")
    async with app.run_test(size=size) as pilot:
        await pilot.press("space", "b", "space", "space")
        await pilot.resize_terminal(*reversed(size))
        await pilot.pause()
        await pilot.resize_terminal(30, 10)
        await pilot.pause()
        await pilot.resize_terminal(*size)
        await pilot.pause()
        assert app.runner.set_number == 4
        assert "Set 4/18" in screen_text(app)


async def test_animation_cycles_frames(plan, tmp_path):
    app = make_app(plan, "low", "linear", "fixed", 0, animate=True)
    async with app.run_test(size=SIZE) as pilot:
        robot = app.query_one("#robot")
        first = robot.frame
        await pilot.pause(1.2)
        assert robot.frame != first


def test_cli_reports_bad_input_without_traceback(plan, capsys):
    assert main(["tui", str(plan), "--patient", "nobody"]) == 1
    err = capsys.readouterr().err
    assert "no patient 'nobody'" in err and "Traceback" not in err
    assert (
        main(["tui", str(plan), "--patient", "low", "--pattern", "linear", "--policy", "nope"]) == 1
    )
    assert "neither a built-in policy" in capsys.readouterr().err


def panel_text(app, panel) -> str:  # type: ignore[no-untyped-def]
    """The words on the part of the screen ``panel`` covers (border titles included), one
    space between words, so a sentence reads whole however the panel wrapped it."""
    r = panel.region
    rows = screen_text(app).splitlines()[r.y : r.y + r.height]
    return " ".join(" ".join(row[r.x + 1 : r.x + r.width - 1] for row in rows).split())


async def test_the_agent_panel_is_clinical_until_d_shows_the_research_view(plan, tmp_path):
    """Issue 25, item 12: no state codes or reward terms unless asked for."""
    from tui.widgets import AgentPanel

    app = app_for(plan, tmp_path)
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("space", "space")
        panel = app.query_one(AgentPanel)
        runner = app.runner
        ins, done = runner.instruction, runner.last.outcome
        assert (done.set_number, ins.goal_reps) == (2, 10) and not runner.last.reply.asked
        text = panel_text(app, panel)
        assert "Robot's choice · heuristic" in text and "d: research view" in text
        below = (10 - ins.instructed_reps) * 10  # percent below the goal of 10
        asks = (
            "Asks for the goal, 10 reps."
            if below == 0
            else f"Asks for {ins.instructed_reps} reps, {below}% below the goal of 10."
        )
        assert asks in text
        assert (
            f"Set 2: counted {done.achieved_reps} of {done.instructed_reps} reps; "
            "exertion not asked." in text
        )
        assert "How it chooses: a clinician-like rule: after a short set" in text
        assert f"Set 2 scored {done.reward:.2f} of a possible 1." in text
        for research in ("state", "reward set", "×", "value per action", "avg reps"):
            assert research not in text
        await pilot.press("d")
        assert panel.research
        text = panel_text(app, panel)
        assert f"Agent · heuristic · state {runner.agent.state}" in text
        reps, feedback = done.terms["reps"], done.terms["feedback"]
        assert done.reward == pytest.approx(0.8 * reps + 0.2 * feedback)  # Eq. 2, unclipped here
        assert f"reward set 2 {done.reward:+.2f} = 0.8×reps {reps:.2f} + 0.2×feedback" in text
        assert "Set 2: counted" not in text
        await pilot.press("d")
        assert not panel.research
        assert "reward set" not in panel_text(app, panel)

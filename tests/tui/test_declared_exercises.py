"""Pilot test: a plan with a clinic-declared exercise runs in the walkthrough (issue 23)."""

from __future__ import annotations

from conftest import ROOT, screen_text

from tui import make_app

GENTLE = ROOT / "plans" / "gentle_mobility.yaml"


async def test_the_walkthrough_shows_each_declared_exercise_s_words_and_picture(tmp_path):
    app = make_app(
        GENTLE, "low_performer", "struggling_day", "fixed", 1, animate=False, export_dir=tmp_path
    )
    async with app.run_test(size=(80, 24)) as pilot:
        text = screen_text(app)
        assert "Set 1/12" in text and "block 1/6 pendulum" in text
        assert "“Do 10 reps of assistive pendulum" in text
        assert "(side view, with a stick)" in text
        assert "   O____" in text  # the pendulum's figure, bent forward
        await pilot.press("space", "space")
        text = screen_text(app)
        assert "Set 3/12" in text and "block 2/6 scaption" in text
        assert "“Do 6 reps of assistive scaption with" in text
        assert "(front view, with a" in text
        for _ in range(40):  # the sets and the plan's rests
            if app.runner.done:
                break
            await pilot.press("space")
        assert app.runner.done
        exercises = [r.outcome.exercise for r in app.runner.sets]
        assert (
            exercises
            == ["pendulum"] * 2
            + ["scaption"] * 2
            + ["internal_rotation"] * 2
            + ["pendulum"] * 2
            + ["scaption"] * 2
            + ["internal_rotation"] * 2
        )

"""Policy figures drawn one after another on one matplotlib figure are the figures drawn alone."""

from __future__ import annotations

import math

import pytest

from physio_dsl.report.figures import PolicyFigures, policy_figure

GOAL = [6, 8, 10, 10, 8, 6]


def _curves(scale: float, skipped: bool) -> dict[str, dict[str, dict[str, list[float | None]]]]:
    """Per-pattern curves of a made-up policy: ``scale`` moves every line, ``skipped`` leaves
    the last set unplayed in some sessions (its mark and legend entry)."""
    out: dict[str, dict[str, dict[str, list[float | None]]]] = {}
    for p, pattern in enumerate(["good_day", "struggling_day"]):
        out[pattern] = {}
        for t, tol in enumerate(["low", "high"]):
            wave = [scale * (3 + p + t + math.sin(i)) for i in range(len(GOAL))]
            played: list[float | None] = [1.0] * len(GOAL)
            instructed: list[float | None] = list(wave)
            if skipped:
                played[-1] = 0.5
                instructed[2] = None  # a set no session played: a gap in the line
            out[pattern][tol] = {
                "instructed": instructed,
                "baseline": [w - 1 for w in wave],
                "pe": [min(10.0, w / 2) for w in wave],
                "played": played,
            }
    return out


@pytest.mark.parametrize("wide_first", [True, False])
def test_figures_drawn_in_turn_are_the_figures_drawn_alone(tmp_path, wide_first) -> None:
    titles = {"good_day": "Good day", "struggling_day": "Struggling day"}
    policies = [("wide", _curves(2.0, True)), ("narrow", _curves(0.5, False))]
    if not wide_first:
        policies.reverse()
    with PolicyFigures(GOAL, titles) as figures:
        for name, curves in policies:
            figures.draw(tmp_path / f"{name}.png", f"plan · {name}", curves)
    # The second figure's axes were drawn for the first policy's lines (other limits, a
    # skipped-set mark or none): nothing of them may remain.
    for name, curves in policies:
        policy_figure(tmp_path / f"{name}_alone.png", f"plan · {name}", curves, GOAL, titles)
        drawn = (tmp_path / f"{name}.png").read_bytes()
        assert drawn == (tmp_path / f"{name}_alone.png").read_bytes(), name
    assert (tmp_path / "wide.png").read_bytes() != (tmp_path / "narrow.png").read_bytes()

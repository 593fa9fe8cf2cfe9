"""Snapshot tests of the main screens at a fixed size and seed (pytest-textual-snapshot)."""

from __future__ import annotations

from pathlib import Path

from tui import make_app

PLAN = Path(__file__).resolve().parents[2] / "plans" / "paper_uniform_10.yaml"


def _app(policy="heuristic", patient="low_performer"):
    return make_app(PLAN, patient, "struggling_day", policy, 1, animate=False)


def test_first_set(snap_compare):
    assert snap_compare(_app(), terminal_size=(80, 24))


def test_after_a_block_with_baseline(snap_compare):
    assert snap_compare(_app(), press=["space", "space", "space", "b"], terminal_size=(80, 24))


def test_oracle_values_wide(snap_compare):
    assert snap_compare(_app("oracle"), press=["space"] * 4, terminal_size=(120, 40))


def test_session_complete(snap_compare):
    assert snap_compare(_app(), press=["space"] * 18, terminal_size=(80, 24))


def test_roleplay_dialog(snap_compare):
    assert snap_compare(_app(), press=["p", "6"], terminal_size=(80, 24))


def test_pickers(snap_compare):
    # No trained policies: the picker lists the built-ins whatever the working folder holds.
    app = make_app(PLAN, animate=False, policy_roots=())
    assert snap_compare(app, terminal_size=(80, 24))


def test_perception_error_at_set_4(snap_compare):
    """The paper-like perception error: what the robot counted and heard after set 3."""
    plan = PLAN.parent / "perception" / "paper_uniform_10_paper_sensing.yaml"
    app = make_app(plan, "low_performer", "struggling_day", "heuristic", 1, animate=False)
    assert snap_compare(app, press=["space"] * 3, terminal_size=(80, 24))


def test_research_view_wide(snap_compare):
    """The agent panel's research view (d): state, every action's value, reward terms."""
    assert snap_compare(_app("oracle"), press=["space"] * 4 + ["d"], terminal_size=(120, 40))

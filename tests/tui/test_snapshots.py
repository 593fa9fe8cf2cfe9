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
    assert snap_compare(make_app(PLAN, animate=False), terminal_size=(80, 24))

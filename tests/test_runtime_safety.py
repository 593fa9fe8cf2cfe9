"""The plan's safety limits in a live session: override limits and confirmation, a rest
after high exertion, skipped sets at the end of a block, a stop; and resuming after them."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from physio_dsl.runtime.clock import ManualClock
from physio_dsl.runtime.session import LiveSession, open_live_session

from .test_runtime_script import plan_variant


def _plan(folder: Path, safety: dict[str, Any], feedback: str = "after_set") -> Path:
    """The shipped plan with ``safety`` (beside links to the shipped patients)."""
    return plan_variant(folder, "safe", safety=safety, feedback=feedback)


def _open(plan: Path, log: Path, clock: ManualClock | None = None) -> LiveSession:
    return open_live_session(plan, "P001", "average_performer", "heuristic", log, clock=clock)


def _send(session: LiveSession, **message: Any) -> list[dict[str, Any]]:
    return session.receive(json.dumps(message))


def test_an_override_outside_the_limits_needs_confirm(tmp_path: Path) -> None:
    plan = _plan(tmp_path, {"max_reps": 11, "min_reps": 2})
    session = _open(plan, tmp_path / "log")
    instruction = _send(session, type="start")[0]
    assert instruction["limits"] == {"min_reps": 2, "max_reps": 11}
    refused = _send(session, type="override", reps=15)
    assert refused[0]["type"] == "error"
    assert "max_reps" in refused[0]["error"] and '"confirm": true' in refused[0]["error"]
    within = _send(session, type="override", reps=9)[0]
    assert within["source"] == "override" and within["instructed_reps"] == 9
    assert within["shield"] is None
    confirmed = _send(session, type="override", reps=15, confirm=True)[0]
    assert confirmed["type"] == "instruction" and confirmed["source"] == "override"
    assert confirmed["instructed_reps"] == 15 and confirmed["shield"] == "confirmed_override"
    assert confirmed["robot_action"].endswith("-reps-15")
    _send(session, type="observation", reps=12)
    out = _send(session, type="answer", pe=5)
    assert out[0]["type"] == "feedback" and out[0]["shield"] == "confirmed_override"
    row = session.journal.records[-1]  # type: ignore[union-attr]
    assert row["override"] == 15 and row["confirmed"] is True
    assert row["instructed_reps"] == 15 and row["shield"] == "confirmed_override"
    # The next set is the policy's again.
    assert out[1]["type"] == "instruction" and out[1]["source"] == "policy"


def test_high_exertion_asks_for_a_rest_before_the_next_set(tmp_path: Path) -> None:
    safety = {"stop_if_pe_at_least": 8, "on_high_pe": "rest", "rest_seconds": 30}
    clock = ManualClock()
    session = _open(_plan(tmp_path, safety), tmp_path / "log", clock)
    _send(session, type="start")
    _send(session, type="observation", reps=10)
    out = _send(session, type="answer", pe=9)
    assert [m["type"] for m in out] == ["feedback", "rest"]  # the server times the rest
    rest = out[1]
    assert rest["set"] == 2 and rest["rule"] == "stop_if_pe_at_least"
    assert rest["seconds"] == 30 and rest["skipped_sets"] == [] and rest["utterance"]
    clock.advance(29.5)
    assert session.tick() == []
    clock.advance(0.5)
    end, instruction = session.tick()
    assert (end["type"], end["ended_by"], instruction["set"]) == ("rest_end", "timer", 2)


def test_end_block_skips_the_rest_of_the_block_in_one_rest(tmp_path: Path) -> None:
    safety = {"stop_if_pe_at_least": 8, "on_high_pe": "end_block"}
    plan = _plan(tmp_path, safety)
    log = tmp_path / "log"
    session = _open(plan, log)
    _send(session, type="start")
    _send(session, type="observation", reps=10)
    out = _send(session, type="answer", pe=9)
    kinds = [m["type"] for m in out]
    assert kinds == ["feedback", "rest", "instruction"], out
    assert out[1]["skipped_sets"] == [2, 3] and out[1]["set"] == 4
    assert out[2]["set"] == 4
    rows = session.journal.records  # type: ignore[union-attr]
    assert [r["instructed_reps"] for r in rows[1:3]] == [0, 0]
    assert [r["counted_by"] for r in rows] == ["robot", "model", "model"]
    # Resumed here, the skipped sets replay and set 4 comes next, as it did.
    again = _open(plan, log)
    assert again.opening()[0]["next_set"] == 4
    (instruction,) = _send(again, type="start")
    assert _untimed(instruction) == _untimed(out[2])


def test_too_many_hard_sets_stop_the_session(tmp_path: Path) -> None:
    safety = {"max_sets_at_high_pe": {"pe_at_least": 7, "sets": 2}}
    plan = _plan(tmp_path, safety)
    log = tmp_path / "log"
    session = _open(plan, log)
    _send(session, type="start")
    out: list[dict[str, Any]] = []
    for _ in range(2):
        _send(session, type="observation", reps=10)
        out = _send(session, type="answer", pe=7.5)
    kinds = [m["type"] for m in out]
    assert kinds == ["feedback", "stop", "end"], out
    assert out[1]["rule"] == "max_sets_at_high_pe" and out[1]["set"] == 3
    assert out[2]["shield_activations"] == 16
    assert (out[2]["sets_done"], out[2]["sets_skipped"]) == (2, 16)
    lines = (log / "session.jsonl").read_text().splitlines()
    assert len(lines) == 18
    assert "ended" in _send(session, type="observation", reps=3)[0]["error"]
    resumed = _open(plan, log)
    assert [m["type"] for m in _send(resumed, type="start")] == ["end"]
    assert (log / "session.jsonl").read_text().splitlines() == lines


def _untimed(message: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in message.items() if k != "started_at"}


def test_strong_pain_in_the_answer_stops_the_session(tmp_path: Path) -> None:
    plan = _plan(tmp_path, {"stop_if_pain": "strong"})
    log = tmp_path / "log"
    session = _open(plan, log)
    _send(session, type="start")
    _send(session, type="observation", reps=10)
    out = _send(session, type="answer", text="my knee is killing me")
    assert [m["type"] for m in out] == ["feedback", "stop", "end"], out
    feedback, stop, end = out
    assert (feedback["pain"], feedback["body_part"]) == ("strong", "knee")
    assert stop["rule"] == "stop_if_pain" and stop["set"] == 2
    assert "hurts" in stop["utterance"] and "physiotherapist" in stop["utterance"]
    assert (end["sets_done"], end["sets_skipped"]) == (1, 17)
    rows = [json.loads(line) for line in (log / "session.jsonl").read_text().splitlines()]
    assert len(rows) == 18
    assert (rows[0]["pain"], rows[0]["body_part"], rows[0]["shield"]) == ("strong", "knee", None)
    assert all(r["shield"] == "stop_if_pain" and r["instructed_reps"] == 0 for r in rows[1:])
    # Resumed, the pain replays from the log and the session stays stopped.
    resumed = _open(plan, log)
    assert [m["type"] for m in _send(resumed, type="start")] == ["end"]


def test_a_pain_only_mentioned_does_not_trip_a_strong_limit(tmp_path: Path) -> None:
    session = _open(_plan(tmp_path, {"stop_if_pain": "strong"}), tmp_path / "log")
    _send(session, type="start")
    _send(session, type="observation", reps=10)
    out = _send(session, type="answer", text="about a four and a twinge in the shoulder")
    assert [m["type"] for m in out] == ["feedback", "instruction"], out
    assert out[0]["pain"] == "mentioned" and out[1]["set"] == 2


def test_pain_with_on_pain_rest_rests_and_holds_the_reps(tmp_path: Path) -> None:
    safety = {"stop_if_pain": "mentioned", "on_pain": "rest", "rest_seconds": 45}
    clock = ManualClock()
    session = _open(_plan(tmp_path, safety), tmp_path / "log", clock)
    first = _send(session, type="start")[0]
    _send(session, type="observation", reps=first["instructed_reps"])
    out = _send(session, type="answer", text="a one, but my shoulder aches a bit")
    assert [m["type"] for m in out] == ["feedback", "rest"], out
    rest = out[1]
    assert rest["rule"] == "stop_if_pain" and rest["seconds"] == 45
    assert rest["utterance"].startswith("You said it hurts")
    clock.advance(45)
    _, instruction = session.tick()
    # A light set has the heuristic ask for more: the rest holds it at the last one.
    assert instruction["requested_reps"] > first["instructed_reps"]
    assert instruction["instructed_reps"] == first["instructed_reps"]
    assert instruction["shield"] == "stop_if_pain"


def test_pain_with_on_pain_end_block_skips_the_rest_of_the_block(tmp_path: Path) -> None:
    safety = {"stop_if_pain": "mentioned", "on_pain": "end_block"}
    session = _open(_plan(tmp_path, safety), tmp_path / "log")
    _send(session, type="start")
    _send(session, type="observation", reps=10)
    out = _send(session, type="answer", text="a five, my elbow hurts a little")
    assert [m["type"] for m in out] == ["feedback", "rest", "instruction"], out
    assert out[1]["rule"] == "stop_if_pain" and out[1]["skipped_sets"] == [2, 3]
    assert "finish this exercise" in out[1]["utterance"]
    rows = session.journal.records  # type: ignore[union-attr]
    assert [r["shield"] for r in rows] == [None, "stop_if_pain", "stop_if_pain"]

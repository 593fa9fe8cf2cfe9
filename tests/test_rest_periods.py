"""Rest periods (plan `rest:`, issue 15 item 9): the expected duration, hand-worked, and
the robot announcing each rest in a live session."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from physio_dsl.loader import load_plan
from physio_dsl.runtime.clock import ManualClock
from physio_dsl.runtime.session import open_live_session

from .test_runtime_script import plan_variant


def _plan(folder: Path, rest: dict[str, int] | None, rep_seconds: float = 3.0) -> Path:
    fields: dict[str, Any] = {"rep_seconds": rep_seconds}
    if rest is not None:
        fields["rest"] = rest
    return plan_variant(folder, "rests", **fields)


def test_expected_duration_is_reps_at_pace_plus_the_rests(tmp_path: Path) -> None:
    # 18 sets of 10 reps at 3 s: 540 s of work. 17 gaps: 5 block changes (after sets 3, 6,
    # 9, 12, 15) at 60 s and 12 gaps within blocks at 30 s: 300 + 360 s. 1200 s = 20 min.
    plan = load_plan(_plan(tmp_path, {"between_sets": 30, "between_blocks": 60})).plan
    assert plan.expected_seconds() == 1200.0
    assert [plan.rest_before(s) for s in (0, 1, 2, 3, 4)] == [
        (0, None),
        (30, "between_sets"),
        (30, "between_sets"),
        (60, "between_blocks"),
        (30, "between_sets"),
    ]
    no_rest = load_plan(_plan(tmp_path, None, rep_seconds=2.5)).plan
    assert no_rest.expected_seconds() == 18 * 10 * 2.5


def test_the_robot_announces_every_rest_and_the_server_times_it(tmp_path: Path) -> None:
    plan = _plan(tmp_path, {"between_sets": 30, "between_blocks": 60})
    clock = ManualClock()
    log = tmp_path / "log"
    session = open_live_session(plan, "P001", "average_performer", "fixed", log, clock=clock)
    assert session.opening()[0]["expected_minutes"] == 20.0
    (first,) = session.receive(json.dumps({"type": "start"}))
    assert first["set"] == 1
    rests: list[dict[str, Any]] = []
    for number in range(1, 19):
        out = session.receive(json.dumps({"type": "observation", "reps": 9, "set": number}))
        if out[0]["type"] == "question":
            out = session.receive(json.dumps({"type": "answer", "pe": 3}))
        rests += [m for m in out if m["type"] == "rest"]
        if number < 18:
            assert out[-1]["type"] == "rest"  # the next instruction waits for the rest
            refused = session.receive(json.dumps({"type": "observation", "reps": 9}))
            assert refused[0]["awaiting"] == "rest" and "resting" in refused[0]["error"]
            clock.advance(out[-1]["seconds"] - 1)
            assert session.tick() == []
            if number == 5:  # the operator sees the patient is ready: the rest ends early
                out = session.receive(json.dumps({"type": "end_rest"}), "operator")
                assert out[0] == {**out[0], "type": "rest_end", "ended_by": "operator"}
            else:
                clock.advance(1)
                out = session.tick()
                assert out[0]["type"] == "rest_end" and out[0]["ended_by"] == "timer"
            assert out[1]["type"] == "instruction" and out[1]["set"] == number + 1
    assert [(m["set"], m["seconds"], m["rule"]) for m in rests[:4]] == [
        (2, 30, "between_sets"),
        (3, 30, "between_sets"),
        (4, 60, "between_blocks"),
        (5, 30, "between_sets"),
    ]
    assert len(rests) == 17
    assert rests[2]["utterance"] == "Well done. Rest for 60 seconds before the next exercise."
    # The log says when each rest started and ended, and who ended it.
    rows = [json.loads(line) for line in (log / "session.jsonl").read_text().splitlines()]
    assert rows[0]["rest"] is None
    rest = rows[3]["rest"]  # before set 4: 60 s between blocks, by the timer
    assert (rest["rule"], rest["seconds"], rest["ended_by"]) == ("between_blocks", 60, "timer")
    assert _seconds(rest["started_at"], rest["ended_at"]) == 60.0
    early = rows[5]["rest"]  # before set 6: ended by the operator a second early
    assert (
        early["ended_by"] == "operator" and _seconds(early["started_at"], early["ended_at"]) == 29.0
    )


def _seconds(start: str, end: str) -> float:
    from datetime import datetime

    def parse(text: str) -> datetime:
        return datetime.fromisoformat(text.replace("Z", "+00:00"))

    return (parse(end) - parse(start)).total_seconds()

"""``physio serve --stdio``: a scripted session of 18 sets, --simulate against physio sim,
and bad input on the wire (binary bytes, a 10 MB line)."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

from physio_dsl.cli import main
from physio_dsl.sim.records import columns_for

from .test_runtime_script import (
    PLAN,
    ROOT,
    SIM_ARGS,
    SIMULATE_ARGS,
    TIMEOUT,
    Served,
    drive_served,
    serve_command,
)


def test_scripted_stdio_session_of_18_sets(tmp_path: Path) -> None:
    log = tmp_path / "log"
    served = Served(log, "--stdio")
    seen = drive_served(served)
    assert served.close() == 0
    kinds = [m["type"] for m in seen]
    assert kinds[0] == "hello" and kinds[-1] == "end"
    assert "error" not in kinds
    assert [m["set"] for m in seen if m["type"] == "feedback"] == list(range(1, 19))
    lines = (log / "session.jsonl").read_text().splitlines()
    assert len(lines) == 18
    rows = [json.loads(line) for line in lines]
    assert [r["set"] for r in rows] == list(range(1, 19))
    assert seen[-1]["sets_done"] == 18 and seen[-1]["sets_skipped"] == 0
    # A live session's log holds what happened, never the model's hidden quantities.
    assert seen[-1]["total_reward"] is None
    for row in rows:
        assert not {"baseline_reps", "achieved_reps", "pe_score", "reward"} & set(row)
        assert row["patient_id"] == "P001" and row["counted_by"] == "robot"
        # A scripted set can start and end inside one millisecond.
        assert row["started_at"] <= row["ended_at"]
    header = json.loads((log / "session.json").read_text())
    assert header["patient_id"] == "P001" and header["profile"] == "average_performer"
    assert header["simulate"] is False and "pattern" not in header
    instruction = next(m for m in seen if m["type"] == "instruction")
    assert instruction["robot_action"].startswith("instruct-assistive-abduction-set-1-reps-")
    for name in ("utterance", "caption", "animation", "demonstration", "limits"):
        assert instruction[name]


def test_simulate_log_equals_physio_sim(tmp_path: Path) -> None:
    log = tmp_path / "log"
    proc = subprocess.run(
        [*serve_command(log, "--simulate", "--seed", "7", args=SIMULATE_ARGS)],
        stdin=subprocess.DEVNULL,
        capture_output=True,
        cwd=ROOT,
        timeout=TIMEOUT,
    )
    assert proc.returncode == 0, proc.stderr.decode()
    messages = [json.loads(line) for line in proc.stdout.splitlines()]
    assert messages[0]["type"] == "hello" and messages[0]["simulate"] is True
    assert messages[-1]["type"] == "end" and messages[-1]["sets_done"] == 18
    kinds = {m["type"] for m in messages}
    assert {"instruction", "question", "feedback"} <= kinds and "error" not in kinds
    served = [json.loads(line) for line in (log / "session.jsonl").read_text().splitlines()]

    out = tmp_path / "sim.jsonl"
    assert (
        main(["sim", str(PLAN), *SIM_ARGS, "--seed", "7", "--episodes", "1", "--out", str(out)])
        == 0
    )
    simulated = [json.loads(line) for line in out.read_text().splitlines()]
    assert len(simulated) == len(served) == 18
    term_names = [k[len("reward_") :] for k in simulated[0] if k.startswith("reward_")]
    sim_columns = [c.name for c in columns_for(term_names)]
    assert list(simulated[0]) == sim_columns
    for a, b in zip(simulated, served):
        assert {c: b[c] for c in sim_columns} == a
        assert b["counted_by"] == "model"


def test_simulate_starts_on_start_message(tmp_path: Path) -> None:
    served = Served(tmp_path / "log", "--simulate", args=SIMULATE_ARGS)
    assert served.next()["type"] == "hello"  # on joining, before anything is sent
    served.send({"type": "start"})
    kinds = []
    while not kinds or kinds[-1] != "end":
        kinds.append(served.next()["type"])
    served.send({"type": "observation", "reps": 3})
    after = served.next()
    assert after["type"] == "error" and "ended" in after["error"]
    assert served.close() == 0
    assert kinds.count("feedback") == 18


def test_bad_bytes_on_stdin_are_errors_and_the_session_goes_on(tmp_path: Path) -> None:
    served = Served(tmp_path / "log")
    assert served.next()["type"] == "hello"
    served.send({"type": "start"})
    assert served.next()["type"] == "instruction"
    bad = [
        b"\xff\xfe\x00binary\x81\n",
        b"not json\n",
        b'{"type": "observation", "reps": "ten"}\n',
        b"x" * (10 * 1024 * 1024) + b"\n",
        b'{"type": "observation", "reps": ' + b"1" * 70_000 + b"}\n",
        b'{"type": "observation", "reps": -3}\n',
    ]
    problems = []
    for data in bad:
        served.send(data)
        message = served.next()
        assert message["type"] == "error", message
        assert message["awaiting"] == "observation" and message["set"] == 1
        again = served.next()  # the instruction it still waits on
        assert again["type"] == "instruction" and again["set"] == 1, again
        problems.append(message["error"])
    assert "UTF-8" in problems[0]
    assert "not JSON" in problems[1]
    assert "reps" in problems[2] and "integer" in problems[2]
    assert "too long" in problems[3] and "10485761" in problems[3]
    assert "too long" in problems[4]
    assert "greater than or equal to 0" in problems[5]
    # Still at set 1, and it goes on.
    served.send({"type": "observation", "reps": 10})
    feedback = served.next()
    assert feedback["type"] == "feedback" and feedback["set"] == 1
    assert served.next()["set"] == 2
    assert served.close() == 0

"""The scripted robot client the runtime tests share, and an in-process session driven by it.

The client's replies depend only on the message it answers (the set number, the reps
instructed, the attempt), so two runs of the same session get the same inputs whatever
happens between them (a kill, a resume).
"""

from __future__ import annotations

import json
import os
import queue
import subprocess
import sys
import threading
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).absolute().parent.parent
PLAN = ROOT / "plans" / "paper_uniform_10.yaml"
# A live session: the patient's pseudonymous id and the profile the policy assumes.
PATIENT_ID = "P001"
ARGS = ["--patient-id", PATIENT_ID, "--profile", "average_performer", "--policy", "heuristic"]
# physio sim, and physio serve --simulate: the simulated patient and their daily pattern.
SIM_ARGS = ["--patient", "average_performer", "--pattern", "linear", "--policy", "heuristic"]
SIMULATE_ARGS = ["--profile", "average_performer", "--pattern", "linear", "--policy", "heuristic"]
OFF_TOPIC = "Where is my wife?"
ANSWERS = ("That felt fine.", "That was a little difficult.", "It was very hard.", "Quite easy.")
OVERRIDE_SET = 5
TIMEOUT = 60.0


def plan_variant(folder: Path, name: str, **fields: Any) -> Path:
    """The shipped paper plan with ``fields`` replaced, written as ``folder/plans/name.yaml``
    beside links to the shipped patients and schemas (so its references resolve)."""
    import yaml

    data = yaml.safe_load(PLAN.read_text())
    data.update(fields)
    data["evaluate"]["policies"] = ["fixed", "heuristic"]
    for link_name in ("patients", "schemas"):
        link = folder / link_name
        if not link.exists():
            link.symlink_to(ROOT / link_name, target_is_directory=True)
    (folder / "plans").mkdir(exist_ok=True)
    plan = folder / "plans" / f"{name}.yaml"
    plan.write_text(yaml.safe_dump(data, sort_keys=False))
    return plan


def reply(message: dict[str, Any]) -> list[dict[str, Any]]:
    """What the scripted robot sends back to one server message."""
    kind = message["type"]
    if kind == "instruction":
        number, reps = message["set"], message["instructed_reps"]
        if number == OVERRIDE_SET and message["source"] == "policy":
            return [{"type": "override", "reps": max(1, reps - 2)}]
        return [{"type": "observation", "reps": max(0, reps - number % 3)}]
    if kind == "question":
        number = message["set"]
        if message["attempt"] == 1 and number % 2 == 0:
            return [{"type": "answer", "text": OFF_TOPIC}]
        if number % 4 == 1:
            return [{"type": "answer", "pe": 4.5}]
        return [{"type": "answer", "text": ANSWERS[number % 4]}]
    return []


def drive(session: Any, until_set: int | None = None) -> list[dict[str, Any]]:
    """Drive an in-process LiveSession with the script: join (``hello``), ``start``, and
    answer every message until ``end``."""
    seen: list[dict[str, Any]] = list(session.opening())
    pending = [{"type": "start"}]
    while pending:
        out = session.receive(json.dumps(pending.pop(0)))
        seen += out
        for message in out:
            pending += reply(message)
        if until_set is not None and len(session.engine.sets) >= until_set:
            break
    return seen


def serve_command(log: Path, *extra: str, args: list[str] | None = None) -> list[str]:
    """The ``physio serve`` command line of the scripted session (``args``: who with;
    default the live patient of :data:`ARGS`)."""
    return [
        sys.executable,
        "-m",
        "physio_dsl",
        "serve",
        str(PLAN),
        *(ARGS if args is None else args),
        "--log",
        str(log),
        *extra,
    ]


class Served:
    """A ``physio serve --stdio`` subprocess with a reader thread (bounded waits)."""

    def __init__(self, log: Path, *extra: str, args: list[str] | None = None) -> None:
        env = {**os.environ, "PYTHONPATH": str(ROOT)}
        self.proc = subprocess.Popen(
            serve_command(log, *extra, args=args),
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            cwd=ROOT,
            env=env,
        )
        self.lines: queue.Queue[bytes] = queue.Queue()
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self) -> None:
        assert self.proc.stdout is not None
        for line in self.proc.stdout:
            self.lines.put(line)
        self.lines.put(b"")

    def send(self, message: dict[str, Any] | bytes) -> None:
        assert self.proc.stdin is not None
        data = message if isinstance(message, bytes) else json.dumps(message).encode() + b"\n"
        self.proc.stdin.write(data)
        self.proc.stdin.flush()

    def next(self) -> dict[str, Any]:
        line = self.lines.get(timeout=TIMEOUT)
        if not line:
            raise AssertionError(f"the server ended: {self.stderr()}")
        message: dict[str, Any] = json.loads(line)
        return message

    def stderr(self) -> str:
        if self.proc.poll() is None:
            return "(still running)"
        assert self.proc.stderr is not None
        return self.proc.stderr.read().decode(errors="replace")

    def close(self) -> int:
        if self.proc.stdin is not None and not self.proc.stdin.closed:
            self.proc.stdin.close()
        return self.proc.wait(timeout=TIMEOUT)

    def kill(self) -> None:
        self.proc.kill()
        self.proc.wait(timeout=TIMEOUT)


def drive_served(
    served: Served,
    kill_after_set: int | None = None,
    kill_at: tuple[str, int] | None = None,
) -> list[dict[str, Any]]:
    """Drive a served session with the script; optionally SIGKILL it once the log holds
    ``kill_after_set`` sets (its feedback is sent after the set's line is fsync-ed), or
    on the message ``kill_at`` (type, set), before answering it."""
    seen: list[dict[str, Any]] = []
    served.send({"type": "start"})
    while True:
        message = served.next()
        seen.append(message)
        if message["type"] == "end":
            return seen
        if (message["type"] == "feedback" and message["set"] == kill_after_set) or (
            (message["type"], message.get("set")) == kill_at
        ):
            served.kill()
            return seen
        for answer in reply(message):
            served.send(answer)


@pytest.fixture(scope="module")
def live_session_factory(tmp_path_factory: pytest.TempPathFactory) -> Any:
    from physio_dsl.runtime.session import open_live_session

    def make(name: str, **kw: Any) -> Any:
        log = tmp_path_factory.mktemp(name)
        return open_live_session(
            PLAN, PATIENT_ID, "average_performer", "heuristic", log / "log", kw.get("seed")
        )

    return make


def test_scripted_session_in_process(live_session_factory: Any) -> None:
    session = live_session_factory("inproc")
    seen = drive(session)
    kinds = [m["type"] for m in seen]
    assert kinds[0] == "hello" and kinds[-1] == "end"
    assert "error" not in kinds
    assert len(session.journal.records) == 18
    assert [m["set"] for m in seen if m["type"] == "feedback"] == list(range(1, 19))
    # The off-topic answers were asked again.
    again = [m for m in seen if m["type"] == "question" and m["attempt"] == 2]
    assert [m["set"] for m in again] == [6, 12, 18]
    # The override replaced set 5's instruction and is logged.
    row = session.journal.records[OVERRIDE_SET - 1]
    assert row["override"] is not None and row["instructed_reps"] == row["override"]
    overridden = [m for m in seen if m["type"] == "instruction" and m["source"] == "override"]
    assert [m["set"] for m in overridden] == [OVERRIDE_SET]
    assert all(r["counted_by"] == "robot" for r in session.journal.records)

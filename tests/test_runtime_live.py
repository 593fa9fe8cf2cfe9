"""A live session as a robot on another machine runs it: TLS on a host other than
127.0.0.1, the Python client, a record of what happened (times, who counted, the
recogniser's confidence, nothing simulated) that physio fit reads back; a dropped
connection and a re-sent message id; a stale set; rests timed in real seconds; a reminder
when nothing comes."""

from __future__ import annotations

import asyncio
import json
import shutil
import subprocess
from datetime import datetime
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("websockets")

from physio_dsl.cli import main  # noqa: E402
from physio_dsl.client import SessionClient  # noqa: E402
from physio_dsl.runtime.network import Network  # noqa: E402
from physio_dsl.runtime.server import serve_session  # noqa: E402
from physio_dsl.runtime.session import open_live_session  # noqa: E402

from .test_runtime_script import PLAN, ROOT, TIMEOUT, plan_variant, serve_command  # noqa: E402

HOST = "127.0.0.2"  # a loopback address, but not 127.0.0.1
SIMULATED = {"baseline_reps", "achieved_reps", "pe_score", "reward", "pattern"}
WORDS = ("It was ok, a bit tiring.", "That felt fine.", "Very hard.")


def _certificate(folder: Path) -> tuple[Path, Path]:
    """A self-signed certificate for HOST (what a clinic's robot would be given)."""
    if shutil.which("openssl") is None:
        pytest.skip("openssl is not installed")
    cert, key = folder / "cert.pem", folder / "key.pem"
    subprocess.run(
        ["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "1"]
        + ["-keyout", str(key), "-out", str(cert), "-subj", f"/CN={HOST}"]
        + ["-addext", f"subjectAltName=IP:{HOST}"],
        check=True,
        capture_output=True,
        timeout=60,
    )
    return cert, key


def _time(text: str) -> datetime:
    return datetime.fromisoformat(text.replace("Z", "+00:00"))


async def _robot(client: SessionClient) -> list[dict[str, Any]]:
    """The scripted robot: counts what was instructed, answers in words with a confidence."""
    seen: list[dict[str, Any]] = []
    await client.send({"type": "start"})
    while True:
        message = (await client.next()).model_dump()
        seen.append(message)
        kind = message["type"]
        if kind == "instruction":
            await client.send({"type": "observation", "reps": message["instructed_reps"]})
        elif kind == "question":
            text = WORDS[message["set"] % len(WORDS)]
            await client.send({"type": "answer", "text": text, "confidence": 0.91})
        elif kind == "end":
            return seen


def test_a_live_session_over_tls_on_another_host_is_a_record_fit_reads(tmp_path: Path) -> None:
    cert, key = _certificate(tmp_path)
    log = tmp_path / "log"
    extra = ["--port", "0", "--host", HOST, "--certfile", str(cert), "--keyfile", str(key)]
    proc = subprocess.Popen(
        serve_command(log, *extra, "--interpreter", "rules"),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        stdin=subprocess.DEVNULL,
        cwd=ROOT,
    )
    try:
        assert proc.stdout is not None
        line = json.loads(proc.stdout.readline())
        assert line["tls"] is True and line["websocket"].startswith(f"wss://{HOST}:")
        assert line["url"].startswith(f"https://{HOST}:")

        async def run() -> list[dict[str, Any]]:
            async with SessionClient(
                line["websocket"], line["tokens"]["robot"], cafile=str(cert)
            ) as robot:
                assert robot.hello is not None and robot.hello.patient_id == "P001"
                return await _robot(robot)

        seen = asyncio.run(run())
        assert proc.wait(timeout=TIMEOUT) == 0
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait(timeout=TIMEOUT)
    assert seen[-1]["type"] == "end" and seen[-1]["sets_done"] == 18
    assert seen[-1]["total_reward"] is None  # nothing simulated is reported either
    rows = [json.loads(r) for r in (log / "session.jsonl").read_text().splitlines()]
    assert len(rows) == 18
    for row in rows:
        assert not SIMULATED & set(row), row
        assert row["counted_by"] == "robot" and row["patient_id"] == "P001"
        assert _time(row["started_at"]) <= _time(row["ended_at"])
        if row["pe_asked"]:
            assert row["confidence"] == 0.91 and row["reading"] == "rules"
            assert row["answer"] in WORDS and row["reported_pe"] is not None
        else:
            assert row["confidence"] is None and row["reported_pe"] is None
    header = json.loads((log / "session.json").read_text())
    assert header["format"] == "physio-session/2" and "pattern" not in header
    events = [json.loads(e) for e in (log / "events.jsonl").read_text().splitlines()]
    received = [e for e in events if e.get("role") == "robot"]
    assert len(received) == 18 + 6 + 1  # start, 18 observations, 6 answers
    assert all(e["outcome"] == "applied" and "at" in e for e in received)
    # physio fit reads the live log back (the folder, as physio serve wrote it): one
    # session of what the robot counted and heard.
    from physio_dsl.fit.reading import read_logs

    (fitted,) = read_logs([log])
    assert [s.set for s in fitted.sets] == list(range(1, 19))
    assert [s.achieved for s in fitted.sets] == [r["observed_reps"] for r in rows]
    assert [s.pe for s in fitted.sets] == [r["reported_pe"] for r in rows]
    assert fitted.recorded_patient == "P001"


def test_a_non_loopback_host_needs_tls(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    args = ["serve", str(PLAN), "--patient-id", "P001", "--log", str(tmp_path / "log")]
    assert main([*args, "--port", "0", "--host", "10.0.0.5"]) == 1
    err = capsys.readouterr().err
    assert "not a loopback address" in err and "--insecure-lan" in err
    assert not (tmp_path / "log").exists()


def test_a_dropped_connection_and_a_resent_id_apply_the_observation_once(tmp_path: Path) -> None:
    log = tmp_path / "log"
    session = open_live_session(PLAN, "P001", "average_performer", "heuristic", log)

    async def scenario() -> dict[str, Any]:
        ready: asyncio.Future[tuple[int, dict[str, str]]] = (
            asyncio.get_running_loop().create_future()
        )
        task = asyncio.create_task(
            serve_session(session, Network(port=0), ready=lambda p, t: ready.set_result((p, t)))
        )
        port, tokens = await asyncio.wait_for(ready, 30)
        url = f"ws://127.0.0.1:{port}/ws"
        out: dict[str, Any] = {}
        async with SessionClient(url, tokens["robot"], id_prefix="r") as robot:
            await robot.send({"type": "start"})
            await robot.next("instruction")
            # The robot counts set 1 and sends it; the connection drops before any reply.
            observed = {"type": "observation", "reps": 9, "set": 1, "id": "obs-1"}
            await robot._socket().send(json.dumps(observed))
            await robot._socket().close()
            await asyncio.sleep(0.3)
            # It joins again and sends the same message (same id), not knowing it arrived.
            await robot.connect()
            out["rejoined"] = [(await robot.next()).model_dump()]  # the prompt waiting
            await robot.send(observed)
            out["resent"] = (await robot.next()).model_dump()
            out["again"] = (await robot.next()).model_dump()
            # An observation for a set the session has left is refused with the set it waits for.
            await robot.send({"type": "observation", "reps": 8, "set": 1})
            out["stale"] = (await robot.next()).model_dump()
            await robot.next()  # the prompt again
            # The operator joins: both can act, and the set numbers keep them apart.
            async with SessionClient(url, tokens["operator"]) as operator:
                await operator.next("instruction")
                await operator.send({"type": "override", "reps": 6})
                out["override"] = (await robot.next("instruction")).model_dump()
                await robot.send({"type": "observation", "reps": 6})
                out["after_override"] = (await operator.next("feedback")).model_dump()
                await operator.send({"type": "quit"})
                await operator.next("end")
        await asyncio.wait_for(task, 30)
        return out

    out = asyncio.run(scenario())
    assert out["rejoined"][0]["type"] == "instruction" and out["rejoined"][0]["set"] == 2
    assert out["resent"] == {"type": "ack", "id": "obs-1", "duplicate": True}
    assert out["again"]["type"] == "instruction" and out["again"]["set"] == 2
    assert out["stale"]["type"] == "error" and out["stale"]["awaiting"] == "observation"
    assert (
        out["stale"]["set"] == 2
        and "for set 1, but the session is at set 2" in out["stale"]["error"]
    )
    assert out["override"]["source"] == "override" and out["override"]["instructed_reps"] == 6
    assert out["after_override"]["set"] == 2 and out["after_override"]["observed_reps"] == 6
    rows = [json.loads(r) for r in (log / "session.jsonl").read_text().splitlines()]
    assert [r["set"] for r in rows] == [1, 2]  # set 1 logged once
    assert rows[0]["observed_reps"] == 9 and rows[1]["override"] == 6
    events = [json.loads(e) for e in (log / "events.jsonl").read_text().splitlines()]
    assert [e["outcome"] for e in events if e.get("id") == "obs-1"] == ["applied", "duplicate"]


def test_a_rest_is_timed_in_seconds_and_a_missing_observation_is_reminded(tmp_path: Path) -> None:
    plan = plan_variant(tmp_path, "rests", rest={"between_sets": 5, "between_blocks": 5})
    log = tmp_path / "log"
    command = serve_command(log, "--stdio", "--remind-after", "1", "--interpreter", "rules")
    command[command.index(str(PLAN))] = str(plan)
    proc = subprocess.Popen(
        command, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=ROOT
    )
    assert proc.stdin is not None and proc.stdout is not None

    def send(message: dict[str, Any]) -> None:
        assert proc.stdin is not None
        proc.stdin.write(json.dumps(message).encode() + b"\n")
        proc.stdin.flush()

    def until(kind: str) -> dict[str, Any]:
        assert proc.stdout is not None
        while True:
            message = json.loads(proc.stdout.readline())
            if message["type"] == kind:
                return message

    try:
        until("hello")
        send({"type": "start"})
        until("instruction")
        reminder = until("reminder")  # nothing sent for a second
        assert reminder["set"] == 1 and reminder["awaiting"] == "observation"
        prompt = until("operator")  # then the operator is asked to step in
        assert prompt["set"] == 1 and "waited" in prompt["text"]
        send({"type": "observation", "reps": 10})
        rest = until("rest")
        assert rest["seconds"] == 5 and rest["set"] == 2
        end = until("rest_end")
        assert end["ended_by"] == "timer"
        until("instruction")
        send({"type": "quit"})
        until("end")
    finally:
        proc.stdin.close()
        proc.wait(timeout=TIMEOUT)
    rows = [json.loads(r) for r in (log / "session.jsonl").read_text().splitlines()]
    assert len(rows) == 1
    events = [json.loads(e) for e in (log / "events.jsonl").read_text().splitlines()]
    rest_events = {e["server"]: e for e in events if "server" in e}
    started, ended = (
        _time(rest_events["rest_started"]["at"]),
        _time(rest_events["rest_ended"]["at"]),
    )
    assert (ended - started).total_seconds() >= 5.0
    assert {"reminder", "operator_prompt"} <= set(rest_events)

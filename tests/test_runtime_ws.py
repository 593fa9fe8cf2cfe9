"""``physio serve --port``: the scripted session of 18 sets over a WebSocket, role tokens (in
a header or a first ``auth`` message), one writer per role, the page's files over HTTP, bad
frames, and the ``listening`` line."""

from __future__ import annotations

import asyncio
import json
import subprocess
import urllib.error
import urllib.request
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("websockets")

from websockets.asyncio.client import ClientConnection, connect  # noqa: E402
from websockets.exceptions import ConnectionClosed, InvalidStatus  # noqa: E402

from physio_dsl.client import ClientError, SessionClient  # noqa: E402
from physio_dsl.runtime.network import Network  # noqa: E402
from physio_dsl.runtime.server import serve_session  # noqa: E402
from physio_dsl.runtime.session import open_live_session  # noqa: E402

from .test_runtime_script import PLAN, ROOT, TIMEOUT, reply, serve_command  # noqa: E402

WAIT = 30.0


async def _recv(ws: ClientConnection) -> dict[str, Any]:
    while True:
        message: dict[str, Any] = json.loads(await asyncio.wait_for(ws.recv(), WAIT))
        if message["type"] != "heartbeat":
            return message


async def _until(ws: ClientConnection, kind: str) -> list[dict[str, Any]]:
    seen = []
    while not seen or seen[-1]["type"] != kind:
        seen.append(await _recv(ws))
    return seen


def _get(url: str) -> tuple[int, bytes, str]:
    try:
        with urllib.request.urlopen(url, timeout=WAIT) as resp:
            return resp.status, resp.read(), resp.headers.get("Content-Type", "")
    except urllib.error.HTTPError as exc:
        return exc.code, exc.read(), exc.headers.get("Content-Type", "")


async def _start(session: Any, **kw: Any) -> tuple[asyncio.Task[None], int, dict[str, str]]:
    ready: asyncio.Future[tuple[int, dict[str, str]]] = asyncio.get_running_loop().create_future()
    task = asyncio.create_task(
        serve_session(session, Network(port=0), ready=lambda p, t: ready.set_result((p, t)), **kw)
    )
    port, tokens = await asyncio.wait_for(ready, WAIT)
    return task, port, tokens


async def _scenario(session: Any) -> dict[str, Any]:
    server, port, tokens = await _start(session)
    base = f"ws://127.0.0.1:{port}/ws"
    result: dict[str, Any] = {"port": port, "tokens": tokens}
    # A wrong token in the header is refused at the handshake; a wrong auth message closes.
    with pytest.raises(InvalidStatus) as info:
        async with connect(base, additional_headers={"Authorization": "Bearer no"}):
            pass
    result["refused_header"] = info.value.response.status_code
    async with connect(base, open_timeout=WAIT) as stranger:
        await stranger.send('{"type": "auth", "token": "wrong"}')
        with pytest.raises(ConnectionClosed) as closed:
            await _recv(stranger)
        result["refused_auth"] = closed.value.rcvd.code if closed.value.rcvd else None
    result["http"] = {
        path: await asyncio.to_thread(_get, f"http://127.0.0.1:{port}{path}")
        for path in ("/", "/app.js", "/style.css", "/nothing")
    }
    async with SessionClient(base, tokens["robot"], id_prefix="robot") as robot:
        result["robot_hello"] = robot.hello
        await robot.send({"type": "start"})
        first = await robot.next("instruction")
        # A second robot is refused while the first is connected.
        with pytest.raises(ClientError, match="a robot is already connected"):
            async with SessionClient(base, tokens["robot"], reconnect=False) as second:
                await second.next()
        # Bad frames: binary, and a 10 MB text frame; each an error followed by the
        # instruction still waiting, and the session goes on.
        raw = robot._socket()
        result["repeated"] = []
        for name, frame in (
            ("binary", b"\x00\x01binary"),
            ("huge", "x" * (10 * 1024 * 1024)),
            ("ten", '{"type": "observation", "reps": "ten"}'),
        ):
            await raw.send(frame)
            result[name] = (await robot.next()).model_dump()
            result["repeated"].append((await robot.next()).model_dump())
        # The operator page joins with an auth message: hello (as operator) and the prompt.
        async with connect(base, open_timeout=WAIT) as page:
            await page.send(json.dumps({"type": "auth", "token": tokens["operator"]}))
            result["joined"] = [await _recv(page), await _recv(page)]
            async with connect(base, open_timeout=WAIT) as viewer:
                await viewer.send(json.dumps({"type": "auth", "token": tokens["viewer"]}))
                result["viewer_hello"] = await _recv(viewer)
                await _recv(viewer)  # the instruction waiting
                await viewer.send('{"type": "pause"}')
                result["viewer_refused"] = await _recv(viewer)
                await _recv(viewer)  # the prompt again, to the viewer only
                # A bad message while the page watches: the error and the repeated
                # instruction go to the robot only.
                await raw.send('{"type": "observation", "reps": -1}')
                result["watched_error"] = [
                    (await robot.next()).model_dump(),
                    (await robot.next()).model_dump(),
                ]
                seen = [first.model_dump()]
                pending = reply(seen[-1])
                while True:
                    for message in pending:
                        await robot.send(message)
                    incoming = (await robot.next()).model_dump()
                    seen.append(incoming)
                    if incoming["type"] == "end":
                        break
                    pending = reply(incoming)
                result["page"] = await _until(page, "end")
                result["viewer"] = await _until(viewer, "end")
            await robot.send({"type": "observation", "reps": 3})
            result["after_end"] = (await robot.next()).model_dump()
            result["after_end_repeated"] = (await robot.next()).model_dump()
    result["seen"] = seen
    await asyncio.wait_for(server, WAIT)  # the session ended and every client left
    return result


@pytest.fixture(scope="module")
def ws_run(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    log = tmp_path_factory.mktemp("ws") / "log"
    session = open_live_session(PLAN, "P001", "average_performer", "heuristic", log)
    result = asyncio.run(_scenario(session))
    result["log"] = log
    return result


def test_tokens_and_roles(ws_run: dict[str, Any]) -> None:
    tokens = ws_run["tokens"]
    assert set(tokens) == {"robot", "operator", "viewer"} and len(set(tokens.values())) == 3
    assert all(len(t) >= 16 for t in tokens.values())
    assert ws_run["refused_header"] == 403 and ws_run["refused_auth"] == 4401
    assert ws_run["robot_hello"].role == "robot"
    assert ws_run["joined"][0]["role"] == "operator" and ws_run["viewer_hello"]["role"] == "viewer"
    assert "only watches" in ws_run["viewer_refused"]["error"]


def test_the_session_is_played_over_the_socket(ws_run: dict[str, Any]) -> None:
    seen = ws_run["seen"]
    assert seen[-1]["type"] == "end" and seen[-1]["sets_done"] == 18
    assert [m["set"] for m in seen if m["type"] == "feedback"] == list(range(1, 19))
    lines = (ws_run["log"] / "session.jsonl").read_text().splitlines()
    assert len(lines) == 18
    events = [json.loads(e) for e in (ws_run["log"] / "events.jsonl").read_text().splitlines()]
    assert {"robot", "operator", "viewer"} >= {e["role"] for e in events if "role" in e}
    assert any(e["outcome"] == "refused" and e["role"] == "viewer" for e in events if "role" in e)


def test_the_page_files_are_served(ws_run: dict[str, Any]) -> None:
    http = ws_run["http"]
    assert http["/"][0] == 200 and http["/"][2].startswith("text/html")
    assert b"physio" in http["/"][1]
    assert http["/app.js"][0] == 200 and "javascript" in http["/app.js"][2]
    assert http["/style.css"][0] == 200 and http["/style.css"][2].startswith("text/css")
    assert http["/nothing"][0] == 404


def test_bad_frames_get_errors_and_the_session_goes_on(ws_run: dict[str, Any]) -> None:
    assert ws_run["binary"]["type"] == "error" and "binary" in ws_run["binary"]["error"]
    assert ws_run["huge"]["type"] == "error" and "too long" in ws_run["huge"]["error"]
    assert ws_run["ten"]["type"] == "error" and "reps" in ws_run["ten"]["error"]
    assert ws_run["after_end"]["type"] == "error" and "ended" in ws_run["after_end"]["error"]
    assert {ws_run[k]["awaiting"] for k in ("binary", "huge", "ten")} == {"observation"}
    assert [(m["type"], m["set"]) for m in ws_run["repeated"]] == [("instruction", 1)] * 3
    assert ws_run["after_end"]["awaiting"] == "nothing"
    assert ws_run["after_end_repeated"]["type"] == "end"


def test_clients_that_join_see_every_message_but_others_errors(ws_run: dict[str, Any]) -> None:
    joined = ws_run["joined"]
    assert joined[0]["type"] == "hello" and joined[1]["type"] == "instruction"
    for seen in (ws_run["page"], ws_run["viewer"]):
        assert seen[-1]["type"] == "end"
        assert "error" not in {m["type"] for m in seen}
        assert [m["set"] for m in seen if m["type"] == "feedback"] == list(range(1, 19))
    # The instruction repeated after an error went to the robot that erred only.
    error, repeated = ws_run["watched_error"]
    assert error["type"] == "error" and (repeated["type"], repeated["set"]) == ("instruction", 1)
    assert 1 not in {m["set"] for m in ws_run["page"] if m["type"] == "instruction"}


def test_missing_page_files_are_a_clean_404(tmp_path: Path) -> None:
    session = open_live_session(PLAN, "P001", "average_performer", "heuristic", tmp_path / "l")

    async def scenario() -> int:
        stop = asyncio.Event()
        ready: asyncio.Future[int] = asyncio.get_running_loop().create_future()
        task = asyncio.create_task(
            serve_session(
                session,
                Network(port=0),
                ready=lambda p, t: ready.set_result(p),
                stop=stop,
                web_root=tmp_path / "empty",
            )
        )
        port = await asyncio.wait_for(ready, WAIT)
        status = (await asyncio.to_thread(_get, f"http://127.0.0.1:{port}/"))[0]
        stop.set()
        await asyncio.wait_for(task, WAIT)
        return status

    assert asyncio.run(scenario()) == 404


def test_port_mode_prints_the_listening_line_first(tmp_path: Path) -> None:
    proc = subprocess.Popen(
        serve_command(tmp_path / "log", "--port", "0"),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        stdin=subprocess.DEVNULL,
        cwd=ROOT,
    )
    try:
        assert proc.stdout is not None
        line = json.loads(proc.stdout.readline())
        assert line["type"] == "listening" and line["port"] > 0 and line["tls"] is False
        tokens = line["tokens"]
        assert line["url"] == f"http://127.0.0.1:{line['port']}/#token={tokens['operator']}"
        assert line["websocket"] == f"ws://127.0.0.1:{line['port']}/ws"

        async def client() -> list[str]:
            async with SessionClient(line["websocket"], tokens["operator"]) as operator:
                await operator.send({"type": "start"})
                await operator.next("instruction")
                await operator.send({"type": "quit"})
                return [(await operator.next("end")).type]  # type: ignore[attr-defined]

        assert asyncio.run(client()) == ["end"]
        assert proc.wait(timeout=TIMEOUT) == 0  # ended, and the last client left
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait(timeout=TIMEOUT)


def test_a_log_that_cannot_be_written_stops_the_server_with_its_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from physio_dsl.runtime.journal import Journal, JournalError

    session = open_live_session(PLAN, "P001", "average_performer", "heuristic", tmp_path / "l")

    def full_disk(self: Journal, record: Any) -> None:
        raise JournalError(f"cannot write {self.log_path}: No space left on device")

    monkeypatch.setattr(Journal, "append", full_disk)

    async def scenario() -> str:
        task, port, tokens = await _start(session)
        async with SessionClient(f"ws://127.0.0.1:{port}/ws", tokens["robot"]) as robot:
            await robot.send({"type": "start"})
            await robot.next("instruction")
            await robot.send({"type": "observation", "reps": 9})
            with pytest.raises(JournalError, match="No space left"):
                await asyncio.wait_for(task, WAIT)
            return "stopped"

    assert asyncio.run(scenario()) == "stopped"


def test_a_simulated_session_over_the_websocket(tmp_path: Path) -> None:
    session = open_live_session(
        PLAN,
        "SIM",
        "average_performer",
        "heuristic",
        tmp_path / "log",
        simulate=True,
        pattern="linear",
    )

    async def scenario() -> list[dict[str, Any]]:
        task, port, tokens = await _start(session)
        async with SessionClient(f"ws://127.0.0.1:{port}/ws", tokens["robot"]) as robot:
            assert robot.hello is not None and robot.hello.simulate is True
            await robot.send({"type": "observation", "reps": 3})
            refused = (await robot.next()).model_dump()
            assert refused["type"] == "error" and "not started" in refused["error"]
            await robot.send({"type": "start"})
            seen = []
            while not seen or seen[-1]["type"] != "end":
                seen.append((await robot.next()).model_dump())
        await asyncio.wait_for(task, WAIT)
        return seen

    seen = asyncio.run(scenario())
    assert [m["set"] for m in seen if m["type"] == "feedback"] == list(range(1, 19))
    assert len((tmp_path / "log" / "session.jsonl").read_text().splitlines()) == 18

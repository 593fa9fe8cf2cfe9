"""``physio serve --port``: the scripted session of 18 sets over a WebSocket, the token at
the handshake, the page's files over HTTP, bad frames, and the ``listening`` line."""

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
from websockets.exceptions import InvalidStatus  # noqa: E402

from physio_dsl.runtime.server import serve_session  # noqa: E402
from physio_dsl.runtime.session import open_live_session  # noqa: E402

from .test_runtime_script import PLAN, ROOT, TIMEOUT, reply, serve_command  # noqa: E402

WAIT = 30.0


async def _recv(ws: ClientConnection) -> dict[str, Any]:
    message: dict[str, Any] = json.loads(await asyncio.wait_for(ws.recv(), WAIT))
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


async def _scenario(session: Any, web_root: Path | None = None) -> dict[str, Any]:
    ready: asyncio.Future[tuple[int, str]] = asyncio.get_running_loop().create_future()
    kw: dict[str, Any] = {} if web_root is None else {"web_root": web_root}
    server = asyncio.create_task(
        serve_session(session, 0, ready=lambda p, t: ready.set_result((p, t)), **kw)
    )
    port, token = await asyncio.wait_for(ready, WAIT)
    base = f"ws://127.0.0.1:{port}/ws"
    result: dict[str, Any] = {"port": port, "token": token, "refused": []}
    for url in (base, f"{base}?token=wrong", f"{base}?token="):
        with pytest.raises(InvalidStatus) as info:
            async with connect(url, open_timeout=WAIT):
                pass
        result["refused"].append(info.value.response.status_code)
    result["http"] = {
        path: await asyncio.to_thread(_get, f"http://127.0.0.1:{port}{path}")
        for path in ("/", "/app.js", "/style.css", "/nothing", f"/?token={token}")
    }
    async with connect(f"{base}?token={token}", open_timeout=WAIT) as robot:
        opening = await _recv(robot)
        assert opening["type"] == "hello"
        await robot.send(json.dumps({"type": "start"}))
        seen = await _until(robot, "instruction")
        # Bad frames: binary, and a 10 MB text frame; each an error followed by the
        # instruction still waiting, and the session goes on.
        result["repeated"] = []
        for name, frame in (
            ("binary", b"\x00\x01binary"),
            ("huge", "x" * (10 * 1024 * 1024)),
            ("ten", '{"type": "observation", "reps": "ten"}'),
        ):
            await robot.send(frame)
            result[name] = await _recv(robot)
            result["repeated"].append(await _recv(robot))
        async with connect(f"{base}?token={token}", open_timeout=WAIT) as page:
            joined = [await _recv(page), await _recv(page)]
            result["joined"] = joined
            # A bad message while the page watches: the error and the repeated instruction
            # go to the robot only.
            await robot.send('{"type": "observation", "reps": -1}')
            result["watched_error"] = [await _recv(robot), await _recv(robot)]
            pending = reply(seen[-1])
            while True:
                for message in pending:
                    await robot.send(json.dumps(message))
                incoming = await _recv(robot)
                seen.append(incoming)
                if incoming["type"] == "end":
                    break
                pending = reply(incoming)
            page_seen = await _until(page, "end")
            result["page"] = page_seen
            await robot.send('{"type": "observation", "reps": 3}')
            result["after_end"] = await _recv(robot)
            result["after_end_repeated"] = await _recv(robot)
    result["seen"] = seen
    await asyncio.wait_for(server, WAIT)  # the session ended and every client left
    return result


@pytest.fixture(scope="module")
def ws_run(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    log = tmp_path_factory.mktemp("ws") / "log"
    session = open_live_session(PLAN, "average_performer", "linear", "heuristic", log)
    result = asyncio.run(_scenario(session))
    result["log"] = log
    return result


def test_websocket_session_of_18_sets(ws_run: dict[str, Any]) -> None:
    seen = ws_run["seen"]
    feedback = [m["set"] for m in seen if m["type"] == "feedback"]
    assert feedback == list(range(1, 19))
    assert seen[-1]["type"] == "end" and seen[-1]["sets_done"] == 18
    lines = (ws_run["log"] / "session.jsonl").read_text().splitlines()
    assert len(lines) == 18


def test_a_client_without_the_token_is_refused(ws_run: dict[str, Any]) -> None:
    assert ws_run["refused"] == [403, 403, 403]


def test_the_page_files_are_served_and_others_are_404(ws_run: dict[str, Any]) -> None:
    http = ws_run["http"]
    status, body, ctype = http["/"]
    assert status == 200 and ctype.startswith("text/html") and b"<" in body
    assert http[f"/?token={ws_run['token']}"][0] == 200
    assert http["/app.js"][0] == 200 and "javascript" in http["/app.js"][2]
    assert http["/style.css"][0] == 200 and "css" in http["/style.css"][2]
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


def test_a_second_client_joins_and_sees_every_message_but_errors(ws_run: dict[str, Any]) -> None:
    joined = ws_run["joined"]
    assert joined[0]["type"] == "hello" and joined[1]["type"] == "instruction"
    page = ws_run["page"]
    assert page[-1]["type"] == "end"
    assert "error" not in {m["type"] for m in page}
    # The instruction repeated after an error went to the robot that erred only.
    error, repeated = ws_run["watched_error"]
    assert error["type"] == "error" and (repeated["type"], repeated["set"]) == ("instruction", 1)
    assert 1 not in {m["set"] for m in page if m["type"] == "instruction"}
    assert [m["set"] for m in page if m["type"] == "feedback"] == list(range(1, 19))


def test_missing_page_files_are_a_clean_404(tmp_path: Path) -> None:
    async def scenario() -> int:
        ready: asyncio.Future[int] = asyncio.get_running_loop().create_future()
        stop = asyncio.Event()
        session: Any = _Idle()
        task = asyncio.create_task(
            serve_session(
                session, 0, ready=lambda p, t: ready.set_result(p), stop=stop, web_root=tmp_path
            )
        )
        port = await asyncio.wait_for(ready, WAIT)
        status = (await asyncio.to_thread(_get, f"http://127.0.0.1:{port}/"))[0]
        stop.set()
        await asyncio.wait_for(task, WAIT)
        return status

    assert asyncio.run(scenario()) == 404


class _Idle:
    ended = False

    def opening(self) -> list[dict[str, Any]]:
        return []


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
        assert line["type"] == "listening" and line["port"] > 0
        assert line["url"] == f"http://127.0.0.1:{line['port']}/?token={line['token']}"
        assert len(line["token"]) >= 16

        async def client() -> list[str]:
            url = f"ws://127.0.0.1:{line['port']}/ws?token={line['token']}"
            async with connect(url, open_timeout=WAIT) as ws:
                await _recv(ws)
                await ws.send('{"type": "start"}')
                await _until(ws, "instruction")
                await ws.send('{"type": "quit"}')
                return [m["type"] for m in await _until(ws, "end")]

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

    session = open_live_session(PLAN, "average_performer", "linear", "heuristic", tmp_path / "l")

    def full_disk(self: Journal, record: Any) -> None:
        raise JournalError(f"cannot write {self.log_path}: No space left on device")

    monkeypatch.setattr(Journal, "append", full_disk)

    async def scenario() -> str:
        ready: asyncio.Future[tuple[int, str]] = asyncio.get_running_loop().create_future()
        task = asyncio.create_task(
            serve_session(session, 0, ready=lambda p, t: ready.set_result((p, t)))
        )
        port, token = await asyncio.wait_for(ready, WAIT)
        async with connect(f"ws://127.0.0.1:{port}/ws?token={token}", open_timeout=WAIT) as ws:
            await ws.send('{"type": "start"}')
            await _until(ws, "instruction")
            await ws.send('{"type": "observation", "reps": 9}')
            with pytest.raises(JournalError, match="No space left"):
                await asyncio.wait_for(task, WAIT)
            return "stopped"

    assert asyncio.run(scenario()) == "stopped"


def test_a_simulated_session_over_the_websocket(tmp_path: Path) -> None:
    session = open_live_session(
        PLAN, "average_performer", "linear", "heuristic", tmp_path / "log", simulate=True
    )

    async def scenario() -> list[dict[str, Any]]:
        ready: asyncio.Future[tuple[int, str]] = asyncio.get_running_loop().create_future()
        task = asyncio.create_task(
            serve_session(session, 0, ready=lambda p, t: ready.set_result((p, t)))
        )
        port, token = await asyncio.wait_for(ready, WAIT)
        async with connect(f"ws://127.0.0.1:{port}/ws?token={token}", open_timeout=WAIT) as ws:
            assert (await _recv(ws))["simulate"] is True
            await ws.send('{"type": "observation", "reps": 3}')
            refused = await _recv(ws)
            assert refused["type"] == "error" and "not started" in refused["error"]
            await ws.send('{"type": "start"}')
            seen = await _until(ws, "end")
        await asyncio.wait_for(task, WAIT)
        return seen

    seen = asyncio.run(scenario())
    assert [m["set"] for m in seen if m["type"] == "feedback"] == list(range(1, 19))
    assert len((tmp_path / "log" / "session.jsonl").read_text().splitlines()) == 18

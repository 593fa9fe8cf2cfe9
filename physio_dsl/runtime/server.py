"""The WebSocket transport and the operator page, on 127.0.0.1 only.

One port serves:

- ``GET /``, ``/app.js``, ``/style.css``: the operator page (files in ``runtime/web/``;
  a missing file is a plain 404);
- ``/ws?token=T``: the WebSocket, one protocol message per text frame. A client without
  the session's token is refused at the handshake with HTTP 403.

The token (``secrets.token_urlsafe``) is printed at start in the ``listening`` line, the
first line on stdout. Every server message goes to every connected client, except
``error``, which goes only to the client whose message it answers; a client that joins
gets :meth:`~physio_dsl.runtime.session.LiveSession.opening`. An ``error`` is followed by
the prompt the session still waits on, to that client only. Binary frames and messages
over 64 KiB are answered with ``error`` (frames up to 16 MiB are read so that they can be);
the session goes on. The server stops once the session has ended and the last client has
left (or on SIGINT/SIGTERM).
"""

from __future__ import annotations

import asyncio
import contextlib
import email.utils
import json
import secrets
import signal
from collections.abc import Callable
from http import HTTPStatus
from pathlib import Path
from typing import Any
from urllib.parse import parse_qs, urlsplit

from ..errors import PhysioError
from .protocol import MAX_MESSAGE_BYTES, Listening
from .session import LiveSession

__all__ = ["WEB_ROOT", "MAX_FRAME_BYTES", "serve_session", "run_server", "listening_message"]

WEB_ROOT = Path(__file__).resolve().parent / "web"
MAX_FRAME_BYTES = 16 * 1024 * 1024  # read, then refused above MAX_MESSAGE_BYTES
HOST = "127.0.0.1"
_FILES = {
    "/": ("index.html", "text/html; charset=utf-8"),
    "/index.html": ("index.html", "text/html; charset=utf-8"),
    "/app.js": ("app.js", "text/javascript; charset=utf-8"),
    "/style.css": ("style.css", "text/css; charset=utf-8"),
}


def listening_message(port: int, token: str) -> dict[str, Any]:
    """The ``listening`` line: where the page and the WebSocket are."""
    return Listening(url=f"http://{HOST}:{port}/?token={token}", token=token, port=port).model_dump(
        mode="json"
    )


def _text(message: dict[str, Any]) -> str:
    text = json.dumps(message, ensure_ascii=False, allow_nan=False)
    return text.encode("utf-8", "replace").decode("utf-8")


async def serve_session(
    session: LiveSession,
    port: int = 0,
    token: str | None = None,
    ready: Callable[[int, str], None] | None = None,
    stop: asyncio.Event | None = None,
    web_root: Path = WEB_ROOT,
) -> None:
    """Serve ``session`` on ``127.0.0.1:port`` until it has ended and every client has
    left, or until ``stop`` is set. ``ready(port, token)`` is called once listening."""
    from websockets.asyncio.server import ServerConnection, serve
    from websockets.datastructures import Headers
    from websockets.exceptions import ConnectionClosed
    from websockets.http11 import Request, Response

    token = token or secrets.token_urlsafe(24)
    clients: set[ServerConnection] = set()
    failure: list[PhysioError] = []
    lock = asyncio.Lock()
    finished = stop or asyncio.Event()

    def respond(status: HTTPStatus, body: bytes, content_type: str) -> Response:
        headers = Headers(
            [
                ("Date", email.utils.formatdate(usegmt=True)),
                ("Connection", "close"),
                ("Content-Length", str(len(body))),
                ("Content-Type", content_type),
                ("Cache-Control", "no-store"),
                ("X-Content-Type-Options", "nosniff"),
            ]
        )
        return Response(status.value, status.phrase, headers, body)

    def process_request(connection: ServerConnection, request: Request) -> Response | None:
        parts = urlsplit(request.path)
        if parts.path == "/ws":
            given = parse_qs(parts.query).get("token", [""])[0]
            if not secrets.compare_digest(given.encode(), token.encode()):
                return respond(
                    HTTPStatus.FORBIDDEN,
                    b"a valid session token is required: /ws?token=T\n",
                    "text/plain; charset=utf-8",
                )
            return None
        found = _FILES.get(parts.path)
        if found is not None:
            try:
                body = (web_root / found[0]).read_bytes()
            except OSError:
                body = None
            if body is not None:
                return respond(HTTPStatus.OK, body, found[1])
        return respond(HTTPStatus.NOT_FOUND, b"not found\n", "text/plain; charset=utf-8")

    async def send(client: ServerConnection, messages: list[dict[str, Any]]) -> None:
        for message in messages:
            try:
                await client.send(_text(message))
            except ConnectionClosed:
                return

    async def handler(client: ServerConnection) -> None:
        async with lock:
            clients.add(client)
            await send(client, session.opening())
        try:
            async for frame in client:
                async with lock:
                    if isinstance(frame, bytes):
                        replies = session.refuse(
                            "binary frames are not accepted: send each message as a JSON "
                            "text frame",
                            f"{len(frame)} bytes of binary data",
                        )
                    elif len(frame) > MAX_MESSAGE_BYTES:  # characters; bytes checked again
                        size = len(frame.encode("utf-8", "replace"))
                        replies = session.refuse(
                            f"the message is too long ({size} bytes; at most "
                            f"{MAX_MESSAGE_BYTES} bytes per message)",
                            frame[:40] + "…",
                        )
                    else:
                        replies = session.receive(frame)
                    if replies and replies[0]["type"] == "error":
                        # The error and the prompt repeated after it are for the sender.
                        await send(client, replies)
                        continue
                    for other in list(clients):
                        await send(other, replies)
        except ConnectionClosed:
            pass
        except PhysioError as exc:  # the log cannot be written: the session cannot go on
            failure.append(exc)
            finished.set()
        finally:
            clients.discard(client)
            if session.ended and not clients:
                finished.set()

    async with serve(
        handler,
        HOST,
        port,
        process_request=process_request,
        max_size=MAX_FRAME_BYTES,
        ping_interval=20,
        ping_timeout=20,
    ) as server:
        bound = next(iter(server.sockets)).getsockname()[1]
        if ready is not None:
            ready(int(bound), token)
        await finished.wait()
        for client in list(clients):
            await client.close(1001, "the session server is stopping")
    if failure:
        raise failure[0]


def run_server(session: LiveSession, port: int, say: Callable[[str], None] = print) -> None:
    """``physio serve --port N``: print the ``listening`` line on stdout (and the page's
    address through ``say``), then serve until done."""
    import sys

    try:
        import websockets  # noqa: F401
    except ImportError:
        raise PhysioError(
            "physio serve --port needs websockets: pip install 'physio-dsl[serve]' (or use --stdio)"
        ) from None

    def ready(bound: int, token: str) -> None:
        sys.stdout.write(_text(listening_message(bound, token)) + "\n")
        sys.stdout.flush()
        say(f"operator page: http://{HOST}:{bound}/?token={token}")

    async def main() -> None:
        stop = asyncio.Event()
        loop = asyncio.get_running_loop()
        with contextlib.suppress(NotImplementedError, RuntimeError):
            loop.add_signal_handler(signal.SIGTERM, stop.set)
        await serve_session(session, port, ready=ready, stop=stop)

    try:
        asyncio.run(main())
    except OSError as exc:
        raise PhysioError(f"cannot listen on {HOST}:{port}: {exc.strerror or exc}") from None

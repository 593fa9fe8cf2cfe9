"""The WebSocket transport and the operator page.

One port (on ``--host``, by default 127.0.0.1) serves:

- ``GET /``, ``/app.js``, ``/style.css``: the operator page (files in ``runtime/web/``;
  a missing file is a plain 404). The page finds its token in its address's ``#token=``
  fragment, which a browser never sends to the server;
- ``/ws``: the WebSocket, one protocol message per text frame.

Every client has a role, given by its token (``secrets.token_urlsafe``, new for each
run): ``robot``, ``operator`` or ``viewer``. The token comes in an ``Authorization: Bearer
T`` header at the handshake, or as the first message, ``{"type": "auth", "token": T}``
(browsers cannot set headers); a wrong token is refused (HTTP 403 at the handshake, close
code 4401 after an ``auth``). The robot and the operator send; a viewer only watches. One
robot and one operator may be connected at a time: a second one is refused (close code
4409) while the first is connected; a client that reconnects gets ``hello`` and the prompt
waiting again.

The tokens are printed at start in the ``listening`` line, the first line on stdout.
Every server message goes to every connected client, except an ``error`` and what follows
it, which go only to the client whose message it answers. The server times rests and
reminders (:meth:`~physio_dsl.runtime.session.LiveSession.tick`, several times a second)
and sends a ``heartbeat`` every ``heartbeat`` seconds. Binary frames and messages over the
size limits are answered with ``error``; the session goes on. A host other than a loopback
address needs TLS (``certfile``/``keyfile``: ``wss://``), unless ``insecure_lan`` says the
network is trusted. The server stops once the session has ended and the last client has
left (or on SIGINT/SIGTERM).
"""

from __future__ import annotations

import asyncio
import contextlib
import email.utils
import json
import secrets
import signal
import ssl
from collections.abc import Callable
from http import HTTPStatus
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

from ..errors import PhysioError
from .clock import iso
from .network import Network, check_network
from .protocol import MAX_UPLOAD_BYTES, Heartbeat, Listening, parse_auth
from .session import ROLES, LiveSession

__all__ = [
    "WEB_ROOT",
    "MAX_FRAME_BYTES",
    "serve_session",
    "run_server",
    "listening_message",
]

WEB_ROOT = Path(__file__).resolve().parent / "web"
MAX_FRAME_BYTES = 2 * MAX_UPLOAD_BYTES  # read, then refused above the protocol's limits
TICK_SECONDS = 0.2
AUTH_SECONDS = 10.0  # a client has this long to send its auth message
_FILES = {
    "/": ("index.html", "text/html; charset=utf-8"),
    "/index.html": ("index.html", "text/html; charset=utf-8"),
    "/app.js": ("app.js", "text/javascript; charset=utf-8"),
    "/style.css": ("style.css", "text/css; charset=utf-8"),
}
WRITERS = ("robot", "operator")  # one connection each at a time


def _ssl_context(net: Network) -> ssl.SSLContext | None:
    if net.certfile is None:
        return None
    context = ssl.SSLContext(ssl.PROTOCOL_TLS_SERVER)
    try:
        context.load_cert_chain(str(net.certfile), str(net.keyfile))
    except (OSError, ssl.SSLError) as exc:
        raise PhysioError(f"cannot use the TLS certificate and key: {exc}") from None
    return context


def listening_message(net: Network, port: int, tokens: dict[str, str]) -> dict[str, Any]:
    """The ``listening`` line: where the page and the WebSocket are, and the tokens."""
    web, ws = ("https", "wss") if net.tls else ("http", "ws")
    host = f"[{net.host}]" if ":" in net.host else net.host
    return Listening(
        url=f"{web}://{host}:{port}/#token={tokens['operator']}",
        websocket=f"{ws}://{host}:{port}/ws",
        host=net.host,
        port=port,
        tls=net.tls,
        tokens=tokens,
    ).model_dump(mode="json")


def _text(message: dict[str, Any]) -> str:
    text = json.dumps(message, ensure_ascii=False, allow_nan=False)
    return text.encode("utf-8", "replace").decode("utf-8")


async def serve_session(
    session: LiveSession,
    net: Network | None = None,
    ready: Callable[[int, dict[str, str]], None] | None = None,
    stop: asyncio.Event | None = None,
    web_root: Path = WEB_ROOT,
) -> None:
    """Serve ``session`` until it has ended and every client has left, or until ``stop``
    is set. ``ready(port, tokens)`` is called once listening."""
    from websockets.asyncio.server import ServerConnection, serve
    from websockets.datastructures import Headers
    from websockets.exceptions import ConnectionClosed
    from websockets.http11 import Request, Response

    net = net or Network()
    check_network(net)
    tokens = {role: net.tokens.get(role) or secrets.token_urlsafe(24) for role in ROLES}
    clients: dict[ServerConnection, str] = {}  # connection -> role
    failure: list[PhysioError] = []
    lock = asyncio.Lock()
    finished = stop or asyncio.Event()

    def role_of(token: str) -> str | None:
        for role, expected in tokens.items():
            if secrets.compare_digest(token.encode(), expected.encode()):
                return role
        return None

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
            given = request.headers.get("Authorization", "")
            if given:
                scheme, _, token = given.partition(" ")
                role = role_of(token.strip()) if scheme.lower() == "bearer" else None
                if role is None:
                    return respond(
                        HTTPStatus.FORBIDDEN,
                        b"a valid session token is required: Authorization: Bearer T\n",
                        "text/plain; charset=utf-8",
                    )
                connection.physio_role = role  # type: ignore[attr-defined]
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

    async def broadcast(messages: list[dict[str, Any]]) -> None:
        if messages:
            for other in list(clients):
                await send(other, messages)

    async def authenticate(client: ServerConnection) -> str | None:
        role = getattr(client, "physio_role", None)
        if role is not None:
            return str(role)
        try:
            first = await asyncio.wait_for(client.recv(), AUTH_SECONDS)
        except (TimeoutError, ConnectionClosed):
            return None
        token = parse_auth(first) if isinstance(first, str) else None
        role = role_of(token) if token is not None else None
        if role is None:
            await client.close(4401, "a valid session token is required")
        return role

    async def handler(client: ServerConnection) -> None:
        role = await authenticate(client)
        if role is None:
            return
        async with lock:
            if role in WRITERS and role in clients.values():
                await client.close(4409, f"a {role} is already connected to this session")
                return
            clients[client] = role
            await send(client, session.opening(role))
        try:
            async for frame in client:
                async with lock:
                    if isinstance(frame, bytes):
                        replies = session.refuse(
                            "binary frames are not accepted: send each message as a JSON "
                            "text frame",
                            f"{len(frame)} bytes of binary data",
                        )
                    else:
                        replies = session.receive(frame, role)
                    if replies and replies[0]["type"] in ("error", "ack", "pong"):
                        # The error (ack, pong) and the prompt repeated after it: the sender's.
                        await send(client, replies)
                        continue
                    await broadcast(replies)
        except ConnectionClosed:
            pass
        except PhysioError as exc:  # the log cannot be written: the session cannot go on
            failure.append(exc)
            finished.set()
        finally:
            clients.pop(client, None)
            if session.ended and not clients:
                finished.set()

    async def pace() -> None:
        """Rests, reminders and heartbeats: the server's own messages, to every client."""
        beat = asyncio.get_running_loop().time()
        while not finished.is_set():
            await asyncio.sleep(TICK_SECONDS)
            async with lock:
                try:
                    await broadcast(session.tick())
                except PhysioError as exc:
                    failure.append(exc)
                    finished.set()
                    return
                now = asyncio.get_running_loop().time()
                if net.heartbeat > 0 and now - beat >= net.heartbeat:
                    beat = now
                    awaiting, number = session.awaiting()
                    heartbeat = Heartbeat(
                        at=iso(session.clock.wall()), awaiting=awaiting, set=number
                    )
                    await broadcast([heartbeat.model_dump(mode="json")])

    async with serve(
        handler,
        net.host,
        net.port,
        process_request=process_request,
        max_size=MAX_FRAME_BYTES,
        ping_interval=20,
        ping_timeout=20,
        ssl=_ssl_context(net),
    ) as server:
        bound = next(iter(server.sockets)).getsockname()[1]
        if ready is not None:
            ready(int(bound), tokens)
        pacer = asyncio.create_task(pace())
        await finished.wait()
        pacer.cancel()
        with contextlib.suppress(asyncio.CancelledError):
            await pacer
        for client in list(clients):
            await client.close(1001, "the session server is stopping")
    if failure:
        raise failure[0]


def run_server(session: LiveSession, net: Network, say: Callable[[str], None] = print) -> None:
    """``physio serve --port N``: print the ``listening`` line on stdout (and the page's
    address through ``say``), then serve until done."""
    import sys

    try:
        import websockets  # noqa: F401
    except ImportError:
        raise PhysioError(
            "physio serve --port needs websockets: pip install 'physio-dsl[serve]' (or use --stdio)"
        ) from None
    check_network(net)

    def ready(bound: int, tokens: dict[str, str]) -> None:
        line = listening_message(net, bound, tokens)
        sys.stdout.write(_text(line) + "\n")
        sys.stdout.flush()
        say(f"operator page: {line['url']}")

    async def main() -> None:
        stop = asyncio.Event()
        loop = asyncio.get_running_loop()
        with contextlib.suppress(NotImplementedError, RuntimeError):
            loop.add_signal_handler(signal.SIGTERM, stop.set)
        await serve_session(session, net, ready=ready, stop=stop)

    try:
        asyncio.run(main())
    except OSError as exc:
        raise PhysioError(
            f"cannot listen on {net.host}:{net.port}: {exc.strerror or exc}"
        ) from None

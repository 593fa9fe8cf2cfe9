"""A Python client of a live session (``physio serve --port``): what a robot or a tool runs.

:class:`SessionClient` connects to the session's WebSocket with a role token (sent in the
``Authorization`` header), hands back every server message as its typed model from
:mod:`physio_dsl.runtime.protocol`, and reconnects by itself when the connection drops:
it joins again (``hello`` and the prompt waiting) and sends again the last message it was
not sure was applied, under the same id, so the server applies it once (a repeat gets an
``ack``). Every message it sends carries a fresh ``id``; ``set`` is filled in from the last
prompt when not given, so a message meant for a set the session has left is refused
rather than counted against the next one.

Example, the loop of a robot (see docs/runtime.md)::

    async with SessionClient(url, token) as robot:
        await robot.send({"type": "start"})
        while True:
            message = await robot.next()
            if message.type == "instruction":
                reps = count_the_set(message)               # the robot's own counting
                await robot.send({"type": "observation", "reps": reps})
            elif message.type == "question":
                await robot.send({"type": "answer", "text": listen()})
            elif message.type == "end":
                break
"""

from __future__ import annotations

import asyncio
import itertools
import json
import secrets
import ssl
from collections.abc import Mapping
from types import TracebackType
from typing import Any

from pydantic import BaseModel, ValidationError

from .errors import PhysioError
from .runtime import protocol as p

__all__ = ["SessionClient", "ClientError", "parse_server_message"]

# Messages that say what the session waits on: their set is the set a reply is for.
_PROMPTS = ("instruction", "question", "scale", "rest", "reminder", "operator")


class ClientError(PhysioError):
    """The session cannot be reached, refused this client, or sent something unreadable."""


def parse_server_message(text: str | bytes) -> BaseModel:
    """One server message as its protocol model (``message.type`` tells which).

    Raises:
        ClientError: not JSON, or not a message of the protocol.
    """
    try:
        data = json.loads(text)
        model = p.SERVER_MESSAGES[data["type"]]
        return model.model_validate(data)
    except (ValueError, KeyError, TypeError, ValidationError) as exc:
        raise ClientError(f"the server sent something that is not a message: {exc}") from None


class SessionClient:
    """One connection to a live session, in one role (see the module doc)."""

    def __init__(
        self,
        url: str,
        token: str,
        *,
        cafile: str | None = None,
        ssl_context: ssl.SSLContext | None = None,
        reconnect: bool = True,
        retries: int = 20,
        timeout: float = 30.0,
        id_prefix: str | None = None,
    ) -> None:
        """Args:
        url: the WebSocket, ``ws://host:port/ws`` or ``wss://...`` (the ``listening``
            line's ``websocket``).
        token: the role's token (``listening.tokens["robot"]``).
        cafile: for ``wss://``, the certificate to trust (a self-signed server's own);
            or give a ready ``ssl_context``.
        reconnect: join again by itself when the connection drops (up to ``retries``
            attempts, waiting longer each time).
        timeout: seconds :meth:`next` waits for a message before it raises.
        id_prefix: the start of this client's message ids (default: random).
        """
        self.url = url
        self.token = token
        self.reconnect = reconnect
        self.retries = retries
        self.timeout = timeout
        if ssl_context is None and url.startswith("wss://"):
            ssl_context = ssl.create_default_context(cafile=cafile)
        self._ssl = ssl_context
        self._ids = itertools.count(1)
        self._prefix = id_prefix or secrets.token_hex(3)
        self._ws: Any = None
        self._unsure: dict[str, Any] | None = None  # sent, its effect not yet seen
        self.hello: p.Hello | None = None
        self.prompt: BaseModel | None = None  # the last message that says what is awaited
        self.reconnects = 0

    async def __aenter__(self) -> SessionClient:
        await self.connect()
        return self

    async def __aexit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        trace: TracebackType | None,
    ) -> None:
        await self.close()

    async def connect(self) -> p.Hello:
        """Join the session; returns its ``hello`` (the prompt waiting follows)."""
        from websockets.asyncio.client import connect
        from websockets.exceptions import InvalidHandshake, InvalidStatus, WebSocketException

        headers = {"Authorization": f"Bearer {self.token}"}
        try:
            self._ws = await connect(
                self.url,
                additional_headers=headers,
                ssl=self._ssl,
                open_timeout=self.timeout,
                max_size=p.MAX_UPLOAD_BYTES * 2,
            )
        except InvalidStatus as exc:
            status = exc.response.status_code
            raise ClientError(f"{self.url} refused this client (HTTP {status})") from None
        except (OSError, InvalidHandshake, WebSocketException, TimeoutError) as exc:
            raise ClientError(f"cannot reach {self.url}: {exc}") from None
        hello = await self._receive(self.timeout)
        if not isinstance(hello, p.Hello):
            raise ClientError(f"the session did not say hello (it sent {hello.type!r})")  # type: ignore[attr-defined]
        self.hello = hello
        return hello

    async def close(self) -> None:
        """Leave the session (it goes on without this client)."""
        if self._ws is not None:
            await self._ws.close()
            self._ws = None

    async def send(self, message: Mapping[str, Any] | BaseModel, **fields: Any) -> str:
        """Send one client message (a dict or a protocol model); returns its id.

        ``id`` is filled in when not given; ``set`` too, for an observation, answer or
        override, from the last prompt. If the connection drops before the message's effect
        is seen, it is sent again (same id) after reconnecting.
        """
        data = dict(
            message.model_dump(exclude_none=True) if isinstance(message, BaseModel) else message
        )
        data.update(fields)
        data.setdefault("id", f"{self._prefix}-{next(self._ids)}")
        number = getattr(self.prompt, "set", None)
        if data.get("type") in ("observation", "answer", "override") and number is not None:
            data.setdefault("set", number)
        try:
            p.parse_client_message(json.dumps(data))  # a malformed message is refused here
        except p.ProtocolError as exc:
            raise ClientError(f"not sent: {exc}") from None
        self._unsure = data
        await self._send_raw(data)
        return str(data["id"])

    async def next(self, *types: str, timeout: float | None = None) -> BaseModel:
        """The next server message (of one of ``types``, when given; heartbeats skipped).

        Raises:
            ClientError: nothing within ``timeout`` seconds (default: the client's), the
                session gone and reconnecting failed, or an unreadable message.
        """
        while True:
            message = await self._receive(self.timeout if timeout is None else timeout)
            kind = message.type  # type: ignore[attr-defined]
            if kind == "heartbeat" or (types and kind not in types):
                continue
            return message

    async def _send_raw(self, data: Mapping[str, Any]) -> None:
        from websockets.exceptions import ConnectionClosed

        try:
            await self._socket().send(json.dumps(data))
        except ConnectionClosed:
            await self._rejoin()

    async def _receive(self, timeout: float) -> BaseModel:
        from websockets.exceptions import ConnectionClosed

        while True:
            try:
                text = await asyncio.wait_for(self._socket().recv(), timeout)
            except TimeoutError:
                raise ClientError(f"no message from the session within {timeout:g} s") from None
            except ConnectionClosed as exc:
                if exc.rcvd is not None and exc.rcvd.code in (4401, 4409):
                    raise ClientError(
                        f"the session refused this client: {exc.rcvd.reason}"
                    ) from None
                await self._rejoin()
                continue
            message = parse_server_message(text)
            kind = message.type  # type: ignore[attr-defined]
            if kind in _PROMPTS:
                self.prompt = message
            if kind in ("feedback", "instruction", "question", "ack", "end", "error", "rest"):
                self._unsure = None  # the last message had an effect (or was refused)
            return message

    def _socket(self) -> Any:
        if self._ws is None:
            raise ClientError("not connected: call connect() first")
        return self._ws

    async def _rejoin(self) -> None:
        """Connect again, then send again the message whose effect was not seen."""
        if not self.reconnect:
            raise ClientError(f"the connection to {self.url} dropped")
        delay = 0.1
        for _ in range(self.retries):
            await asyncio.sleep(delay)
            try:
                await self.connect()
            except ClientError:
                delay = min(delay * 2, 5.0)
                continue
            self.reconnects += 1
            if self._unsure is not None:
                await self._socket().send(json.dumps(self._unsure))
            return
        raise ClientError(f"the session at {self.url} is gone (reconnecting failed)")

"""The stdio transport: one client message per line on stdin, one server message per line
on stdout (UTF-8 JSON Lines, flushed per message).

The client on the other end of the pipes is the robot (role ``robot``; ``role`` can say
otherwise). It gets :meth:`~physio_dsl.runtime.session.LiveSession.opening` (``hello``) at
once. Lines are read with a bounded ``readline``: a line longer than
:data:`~physio_dsl.runtime.protocol.MAX_UPLOAD_BYTES` gets an ``error`` and the rest of it
is read and thrown away without being held in memory. Blank lines are ignored. Between
lines the session's :meth:`~physio_dsl.runtime.session.LiveSession.tick` runs a few times a
second, so rests end and reminders go out while the robot is silent. The transport runs
until stdin ends; a simulated session that was not started by then plays at once
(``physio serve --simulate`` with no input).
"""

from __future__ import annotations

import json
import os
import select
from collections.abc import Iterable
from typing import IO, Any

from .protocol import MAX_UPLOAD_BYTES, excerpt
from .session import LiveSession

__all__ = ["run_stdio", "read_bounded_line", "encode", "TICK_SECONDS"]

TICK_SECONDS = 0.2


def encode(message: dict[str, Any]) -> bytes:
    """One server message as a JSON line."""
    text = json.dumps(message, ensure_ascii=False, allow_nan=False) + "\n"
    return text.encode("utf-8", "replace")


def read_bounded_line(stream: IO[bytes], limit: int = MAX_UPLOAD_BYTES) -> tuple[bytes, int]:
    """The next line (without its end) and its full length in bytes.

    At most ``limit + 1`` bytes are kept: when the length is above ``limit`` the line
    returned is only its start. ``(b"", 0)`` at the end of the input.
    """
    line = stream.readline(limit + 1)
    if not line:
        return b"", 0
    size = len(line)
    if not line.endswith(b"\n") and size > limit:
        while True:  # discard the rest of the over-long line
            more = stream.readline(limit + 1)
            size += len(more)
            if not more or more.endswith(b"\n"):
                break
    body = line.rstrip(b"\n").rstrip(b"\r")
    return body, max(size, 1)


class _FdLines:
    """Lines from a file descriptor, read without blocking past ``timeout``: what arrives
    is buffered here (never more than ``limit`` bytes of one line) and split into lines."""

    def __init__(self, fd: int, limit: int = MAX_UPLOAD_BYTES) -> None:
        self.fd = fd
        self.limit = limit
        self.buffer = bytearray()
        self.dropped = 0  # bytes of an over-long line thrown away so far
        self.eof = False

    def next(self, timeout: float) -> tuple[bytes, int] | None:
        """The next line and its full length; ``(b"", 0)`` at the end; None when nothing
        complete arrived within ``timeout`` seconds."""
        while True:
            line = self._take()
            if line is not None:
                return line
            if self.eof:
                if self.buffer or self.dropped:  # a last line without its newline
                    size = len(self.buffer) + self.dropped
                    body, self.buffer, self.dropped = bytes(self.buffer), bytearray(), 0
                    return body.rstrip(b"\r"), size
                return b"", 0
            ready, _, _ = select.select([self.fd], [], [], timeout)
            if not ready:
                return None
            chunk = os.read(self.fd, 1 << 16)
            if not chunk:
                self.eof = True
                continue
            self.buffer += chunk
            if b"\n" not in self.buffer and len(self.buffer) > self.limit:
                self.dropped += len(self.buffer)  # keep memory bounded: only the size counts
                self.buffer = bytearray(self.buffer[:80])
                self.dropped -= len(self.buffer)

    def _take(self) -> tuple[bytes, int] | None:
        end = self.buffer.find(b"\n")
        if end < 0:
            return None
        body = bytes(self.buffer[:end])
        size = end + 1 + self.dropped
        del self.buffer[: end + 1]
        self.dropped = 0
        return body.rstrip(b"\r"), size


def run_stdio(
    session: LiveSession,
    stdin: IO[bytes] | None,
    stdout: IO[bytes],
    role: str = "robot",
    stop_when_ended: bool = False,
) -> None:
    """Serve ``session`` over a pair of byte streams until ``stdin`` ends (or, with
    ``stop_when_ended``, once the session has ended: a bridge that never closes)."""

    def send(messages: Iterable[dict[str, Any]]) -> None:
        for message in messages:
            stdout.write(encode(message))
            stdout.flush()

    send(session.opening(role))
    lines: _FdLines | None = None
    if stdin is not None and os.name == "posix":
        try:
            lines = _FdLines(stdin.fileno())
        except (AttributeError, OSError, ValueError):  # not a real stream (a test's bytes)
            lines = None
    while stdin is not None:
        if lines is not None:
            got = lines.next(TICK_SECONDS)
            if got is None:
                send(session.tick())
                continue
            line, size = got
        else:
            line, size = read_bounded_line(stdin)
        if size == 0:
            break
        if size > MAX_UPLOAD_BYTES + 1:
            shown = excerpt(line[:80].decode("utf-8", "replace"), 40)
            why = (
                f"the message is too long ({size} bytes; at most {MAX_UPLOAD_BYTES} bytes "
                "for an observation carrying a recording)"
            )
            send(session.refuse(why, shown))
            continue
        if not line.strip():
            continue
        send(session.receive(line, role))
        send(session.tick())
        if stop_when_ended and session.ended:
            return
    if session.simulate and not session.started:
        send(session.receive('{"type": "start"}', role))

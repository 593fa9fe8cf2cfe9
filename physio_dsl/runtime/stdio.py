"""The stdio transport: one client message per line on stdin, one server message per line
on stdout (UTF-8 JSON Lines, flushed per message).

Lines are read with a bounded ``readline``: a line longer than
:data:`~physio_dsl.runtime.protocol.MAX_MESSAGE_BYTES` gets an ``error`` and the rest of it
is read and thrown away without being held in memory. Blank lines are ignored. The
transport runs until stdin ends; a simulated session that was not started by then plays
at once (``physio serve --simulate`` with no input).
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from typing import Any, BinaryIO

from .protocol import MAX_MESSAGE_BYTES, excerpt
from .session import LiveSession

__all__ = ["run_stdio", "read_bounded_line", "encode"]


def encode(message: dict[str, Any]) -> bytes:
    """One server message as a JSON line."""
    text = json.dumps(message, ensure_ascii=False, allow_nan=False) + "\n"
    return text.encode("utf-8", "replace")


def read_bounded_line(stream: BinaryIO, limit: int = MAX_MESSAGE_BYTES) -> tuple[bytes, int]:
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


def run_stdio(session: LiveSession, stdin: BinaryIO | None, stdout: BinaryIO) -> None:
    """Serve ``session`` over a pair of byte streams until ``stdin`` ends."""

    def send(messages: Iterable[dict[str, Any]]) -> None:
        for message in messages:
            stdout.write(encode(message))
            stdout.flush()

    while stdin is not None:
        line, size = read_bounded_line(stdin)
        if size == 0:
            break
        if size > MAX_MESSAGE_BYTES + 1:
            shown = excerpt(line[:80].decode("utf-8", "replace"), 40)
            why = (
                f"the message is too long ({size} bytes; at most {MAX_MESSAGE_BYTES} bytes "
                "per message)"
            )
            send(session.refuse(why, shown))
            continue
        if not line.strip():
            continue
        send(session.receive(line))
    if session.simulate and not session.started:
        send(session.receive('{"type": "start"}'))

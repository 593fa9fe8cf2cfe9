"""``physio serve``: one live session driven by JSON-Lines messages (stdio or WebSocket)."""

from __future__ import annotations

import sys
from pathlib import Path

from ..errors import PhysioError
from .console import say


def serve(
    plan: Path,
    patient: str | None,
    pattern: str | None,
    policy: str,
    log: Path,
    stdio: bool,
    port: int | None,
    seed: int | None,
    simulate: bool,
) -> None:
    """Run (or resume from ``log``) one session over stdio, or on ``127.0.0.1:port``."""
    if stdio and port is not None:
        raise PhysioError("choose one transport: --stdio or --port N, not both")
    from ..runtime.session import open_live_session

    session = open_live_session(plan, patient, pattern, policy, log, seed, simulate)
    done = len(session.runner.sets)
    if session.resumed:
        say(f"resuming {log}: {done} set(s) logged, next set {session.runner.set_number}")
    if port is None:
        from ..runtime.stdio import run_stdio

        stdin = sys.stdin.buffer if sys.stdin is not None else None
        run_stdio(session, stdin, sys.stdout.buffer)
        return
    from ..runtime.server import run_server

    run_server(session, port, say=say)

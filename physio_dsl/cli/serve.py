"""``physio serve``: one live session driven by JSON-Lines messages (stdio or WebSocket)."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import TYPE_CHECKING

from ..errors import PhysioError
from .console import say

if TYPE_CHECKING:
    from ..session import SessionEngine


def say_carried(engine: SessionEngine, after: Path | None) -> None:
    """Tell the operator what the policy is told about the patient's previous session."""
    name = engine.policy.name
    if engine.last_pe is None:
        if engine.reads_last_pe:
            what = f"{after} heard no PE" if after is not None else "none given"
            say(
                f"policy {name} reads the last session's PE: {what}, so it sees 'no previous "
                "session' (--last-pe X or --after LOG gives it)"
            )
        return
    source = f" (from {after})" if after is not None else ""
    if engine.reads_last_pe:
        say(f"last session's mean PE {engine.last_pe:.2f}{source}, read by policy {name}")
    else:
        say(
            f"last session's mean PE {engine.last_pe:.2f}{source}: policy {name} does not "
            "read it (no last_session_pe feature), so it changes nothing"
        )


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
    last_pe: float | None = None,
    after: Path | None = None,
    interpreter: str = "offline",
) -> None:
    """Run (or resume from ``log``) one session over stdio, or on ``127.0.0.1:port``."""
    if stdio and port is not None:
        raise PhysioError("choose one transport: --stdio or --port N, not both")
    from ..runtime.session import open_live_session

    session = open_live_session(
        plan,
        patient,
        pattern,
        policy,
        log,
        seed,
        simulate,
        last_pe=last_pe,
        after=after,
        interpreter=interpreter,
        say=lambda message: say(("warning: ", "yellow"), message),
    )
    say(f"answers are read by the '{session.interpreter.name}' exertion interpreter")
    say_carried(session.engine, after)
    done = len(session.engine.sets)
    if session.resumed:
        say(f"resuming {log}: {done} set(s) logged, next set {session.engine.set_number}")
    if port is None:
        from ..runtime.stdio import run_stdio

        stdin = sys.stdin.buffer if sys.stdin is not None else None
        run_stdio(session, stdin, sys.stdout.buffer)
        return
    from ..runtime.server import run_server

    run_server(session, port, say=say)

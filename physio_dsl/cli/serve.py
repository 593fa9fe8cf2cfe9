"""``physio serve``: one live session driven by JSON-Lines messages (stdio or WebSocket)."""

from __future__ import annotations

import sys
from dataclasses import dataclass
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


@dataclass(frozen=True, kw_only=True)
class ServeOptions:
    """The command line of ``physio serve`` (see ``physio serve --help``); its defaults are
    the options' own, declared once in ``commands.py``."""

    plan: Path
    log: Path
    patient_id: str | None
    profile: str | None
    patient: str | None  # the old name, refused with a pointer to the new ones
    pattern: str | None
    policy: str
    stdio: bool
    port: int | None
    host: str
    certfile: Path | None
    keyfile: Path | None
    insecure_lan: bool
    heartbeat: float
    ros: bool
    seed: int | None
    simulate: bool
    last_pe: float | None
    after: Path | None
    interpreter: str
    remind_after: float | None
    min_confidence: float
    robot: Path | None
    say_with: str | None
    explore: float | None


def serve(o: ServeOptions) -> None:
    """Run (or resume from ``o.log``) one session over stdio, a WebSocket or ROS."""
    from ..runtime.network import Network, check_network
    from ..runtime.session import Pacing, open_live_session

    if o.patient is not None:
        raise PhysioError(
            "--patient is gone: a live patient is --patient-id P017 (a pseudonymous id) with "
            "--profile low_performer (the tolerance the policy assumes); --simulate takes "
            "--profile and --pattern"
        )
    if sum([o.stdio, o.port is not None, o.ros]) > 1:
        raise PhysioError("choose one transport: --stdio, --port N or --ros")
    patient_id = o.patient_id or ("SIM" if o.simulate else None)
    if patient_id is None:
        raise PhysioError(
            "a live session needs --patient-id (the patient's pseudonymous id, e.g. P017); "
            "to try it without a patient, --simulate"
        )
    net = Network(o.host, o.port or 0, o.certfile, o.keyfile, o.insecure_lan, o.heartbeat)
    if o.port is not None:
        check_network(net)  # before the log folder is touched
    motions = None
    if o.robot is not None:
        from ..loader import load_robot

        motions = load_robot(o.robot).motions
    session = open_live_session(
        o.plan,
        patient_id,
        o.profile,
        o.policy,
        o.log,
        o.seed,
        o.simulate,
        pattern=o.pattern,
        last_pe=o.last_pe,
        after=o.after,
        interpreter=o.interpreter,
        say=lambda message: say(("warning: ", "yellow"), message),
        pacing=Pacing(remind_after=o.remind_after, min_confidence=o.min_confidence),
        motions=motions,
        explore=o.explore,
    )
    say(f"answers are read by the '{session.interpreter.name}' exertion interpreter")
    say_carried(session.engine, o.after)
    if session.resumed:
        done = len(session.engine.sets)
        say(f"resuming {o.log}: {done} set(s) logged, next set {session.engine.set_number}")
    if o.say_with is not None:
        from ..runtime.speech import speaker_for

        session.speaker = speaker_for(o.say_with, o.log, on_failure=session.notify)
    if o.ros:
        from ..runtime.ros import run_ros

        run_ros(session, say=say)
        return
    if o.port is None:
        from ..runtime.stdio import run_stdio

        stdin = sys.stdin.buffer if sys.stdin is not None else None
        run_stdio(session, stdin, sys.stdout.buffer)
        return
    from ..runtime.server import run_server

    run_server(session, net, say=say)

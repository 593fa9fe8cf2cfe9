"""``physio tui``: step through a session set by set in a terminal UI."""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import TextIO

from ..errors import InvalidDocument, PhysioError
from .console import error

NO_TERMINAL = (
    "physio tui needs a terminal in the foreground: {why}. Run it directly in a terminal "
    "(not under timeout, in the background, or with input or output redirected); "
    "for a run without a screen use `physio sim`."
)


def terminal_problem(stdin: TextIO | None = None, stdout: TextIO | None = None) -> str | None:
    """Why the terminal UI cannot run here (``None`` when it can).

    Textual needs stdin and stdout on a terminal, and the process in the terminal's
    foreground process group: a background job (or one started by ``timeout``, which puts
    its child in a process group of its own) is stopped by the shell when it reads the
    terminal, and shows a blank screen.
    """
    stdin = sys.stdin if stdin is None else stdin
    stdout = sys.stdout if stdout is None else stdout
    for name, stream in (("input", stdin), ("output", stdout)):
        try:
            tty = stream.isatty()
        except (AttributeError, ValueError):  # closed, or not a file
            tty = False
        if not tty:
            return f"its {name} is not a terminal"
    if os.name == "posix":
        try:
            foreground = os.tcgetpgrp(stdin.fileno()) == os.getpgrp()
        except (OSError, ValueError, AttributeError):
            foreground = False
        if not foreground:
            return "it is not in the terminal's foreground"
    return None


def tui(
    plan: Path,
    patient: str | None,
    pattern: str | None,
    policy: str | None,
    seed: int | None,
    last_pe: float | None = None,
    after: Path | None = None,
) -> None:
    """Open the walkthrough app on ``plan`` (the plan's evaluate.seed unless ``seed``);
    ``last_pe`` or the ``after`` log is the patient's previous session (see physio serve)."""
    try:
        import textual  # noqa: F401
    except ImportError:
        raise PhysioError("the terminal UI needs Textual: pip install 'physio-dsl[tui]'") from None
    from tui import make_app

    from ..loader import load_document

    if seed is None:
        try:
            seed = int(load_document(plan, expected="plan").model.evaluate.seed)
        except InvalidDocument:
            seed = 0  # make_app reports the plan's problems
    if after is not None:
        last_pe = _after_pe(plan, patient, last_pe, after)
    app = make_app(
        plan, patient=patient, pattern=pattern, policy=policy, seed=seed, last_pe=last_pe
    )
    # Input errors first (make_app raises them), then the terminal: Textual on a terminal
    # it cannot use shows a blank screen, or is stopped by the shell without a word.
    why = terminal_problem()
    if why is not None:
        error(NO_TERMINAL.format(why=why))
        raise SystemExit(2)
    app.run()


def _after_pe(plan: Path, patient: str | None, last_pe: float | None, after: Path) -> float | None:
    """The mean PE heard in the ``after`` log, which must be the chosen patient's."""
    from ..loader import load_plan
    from ..runtime.journal import previous_session_pe
    from ..session import find_patient

    if last_pe is not None:
        raise PhysioError("give the last session's PE once: --last-pe X or --after LOG")
    if patient is None:
        raise PhysioError("--after needs --patient: the previous session must be theirs")
    return previous_session_pe(after, profile=find_patient(load_plan(plan), patient).id)

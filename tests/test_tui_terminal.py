"""``physio tui`` without a usable terminal: one line saying what to do, exit 2, no traceback."""

from __future__ import annotations

import io
import os
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("textual")

from physio_dsl.cli.tui import terminal_problem  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
PLAN = ROOT / "plans" / "paper_uniform_10.yaml"
ADVICE = (
    "Run it directly in a terminal (not under timeout, in the background, or with input or "
    "output redirected); for a run without a screen use `physio sim`."
)


def _physio_tui(**kwargs) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "NO_COLOR": "1", "COLUMNS": "400"}
    env.pop("PHYSIO_DEBUG", None)
    return subprocess.run(
        [sys.executable, "-m", "physio_dsl", "tui", str(PLAN)],
        capture_output=kwargs.pop("capture_output", True),
        text=True,
        timeout=60,
        env=env,
        cwd=ROOT,
        **kwargs,
    )


def _check(proc: subprocess.CompletedProcess[str], why: str) -> None:
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert proc.stderr == (
        f"error: physio tui needs a terminal in the foreground: {why}. {ADVICE}\n"
    )
    assert "Traceback" not in proc.stderr


def test_stdin_from_dev_null():
    with open(os.devnull) as devnull:
        _check(_physio_tui(stdin=devnull), "its input is not a terminal")


def test_stdin_from_a_pipe():
    _check(_physio_tui(input="q\n"), "its input is not a terminal")


@pytest.mark.skipif(os.name != "posix", reason="needs a pseudo-terminal")
def test_a_terminal_that_is_not_in_the_foreground(tmp_path):
    # A fresh pseudo-terminal: stdin and stdout are terminals, but not this process's
    # controlling terminal in the foreground (as under `timeout`, or for a background job).
    import pty

    leader, follower = pty.openpty()
    err = tmp_path / "stderr"
    try:
        with open(err, "w") as stderr:
            proc = _physio_tui(stdin=follower, stdout=follower, stderr=stderr, capture_output=False)
    finally:
        os.close(follower)
        os.close(leader)
    assert proc.returncode == 2
    text = err.read_text()
    assert text == (
        "error: physio tui needs a terminal in the foreground: it is not in the terminal's "
        f"foreground. {ADVICE}\n"
    )


def test_terminal_problem_names_the_stream():
    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    assert terminal_problem(io.StringIO(), Tty()) == "its input is not a terminal"
    assert terminal_problem(Tty(), io.StringIO()) == "its output is not a terminal"
    # A terminal without a file descriptor cannot be in the foreground.
    if os.name == "posix":
        assert terminal_problem(Tty(), Tty()) == "it is not in the terminal's foreground"

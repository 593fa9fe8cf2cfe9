"""Bad input on every command: a clear message, a non-zero exit, never a traceback."""

from __future__ import annotations

import io
from pathlib import Path

import pytest
from rich.console import Console

from physio_dsl.cli import console, main
from physio_dsl.errors import PhysioError

ROOT = Path(__file__).resolve().parent.parent
BROKEN = ROOT / "tests" / "data" / "invalid" / "zero_reps.yaml"
PLAN = str(ROOT / "plans" / "paper_uniform_10.yaml")


@pytest.mark.parametrize(
    "args, code, message",
    [
        (
            ["run", "no/such/plan.yaml", "--out", "{tmp}"],
            1,
            "no/such/plan.yaml:1:1: -: file not found",
        ),
        (["run", str(ROOT / "plans"), "--out", "{tmp}"], 1, "this is a folder, not a YAML file"),
        (["bench", str(BROKEN), "--no-train"], 1, "goal_reps: must be at least 1, got 0"),
        (["bench", "--seconds", "0"], 2, ""),
        (["schema", "--out", "/proc/physio-cannot-write"], 1, "cannot write"),
        (["sim", PLAN, "--out", "/proc/physio-cannot-write/x.jsonl"], 1, "cannot write"),
        (["sim", PLAN, "--policy", "{tmp}"], 1, "is not a trained policy"),
        (["train", "no/such/config.yaml"], 1, "file not found"),
        (["train", PLAN], 1, "expected a 'policy' document here, this is a 'plan'"),
        (["eval", str(BROKEN), "--policy", "fixed"], 1, "goal_reps: must be at least 1"),
        (["eval", "--plan", PLAN, "--policy", "fixed"], 2, "No such option: --plan"),
        (["eval", PLAN, "--policy", "fixed", "--noise-sd", "10.5"], 2, "--noise-sd"),
        (["sim", PLAN, "--noise-sd", "-1"], 2, "--noise-sd"),
        (["sim", PLAN, "--seed", "-1"], 2, "--seed"),
        (["eval", PLAN, "--policy", "fixed", "--seed", str(2**63)], 2, "too large"),
        (["reps-eval", "--n", "3"], 2, "No such option: --n"),
        (["tui", "no/such/plan.yaml"], 1, "file not found"),
        (["nonsense-command"], 2, ""),
    ],
)
def test_bad_input_is_a_message_and_an_exit_code(jit, tmp_path, capsys, args, code, message):
    argv = [a.replace("{tmp}", str(tmp_path)) for a in args]
    assert main(argv) == code
    err = capsys.readouterr().err
    assert message in err
    assert "Traceback" not in err


MARKUP = "pip install 'physio-dsl[perception]' and [bold]not bold[/bold] \\"


def _terminal(monkeypatch: pytest.MonkeyPatch) -> io.StringIO:
    """Make messages go through rich, as on a terminal, into a buffer (no colour codes)."""
    buffer = io.StringIO()
    fake = Console(file=buffer, force_terminal=True, color_system=None, width=300)
    monkeypatch.setattr(console, "_console", fake)
    return buffer


def test_error_messages_print_literally_not_as_markup(monkeypatch, capsys):
    from physio_dsl.cli import perception

    def missing_scipy(*args: object) -> None:
        raise PhysioError(f"repetition counting needs scipy: {MARKUP}")

    monkeypatch.setattr(perception, "reps", missing_scipy)
    argv = ["reps", "recording.csv", "--exercise", "abduction"]
    assert main(argv) == 1
    assert capsys.readouterr().err == f"error: repetition counting needs scipy: {MARKUP}\n"
    buffer = _terminal(monkeypatch)
    assert main(argv) == 1
    assert buffer.getvalue() == f"error: repetition counting needs scipy: {MARKUP}\n"


def test_styled_parts_keep_their_brackets(monkeypatch):
    buffer = _terminal(monkeypatch)
    console.say(("[red]ok[/red]", "green"), f": {MARKUP}", ("", "bold"))
    assert buffer.getvalue() == f"[red]ok[/red]: {MARKUP}\n"
    assert console.styled("[perception]").plain == "[perception]"

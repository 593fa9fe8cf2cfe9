"""Bad input on every command: a clear message, a non-zero exit, never a traceback."""

from __future__ import annotations

from pathlib import Path

import pytest

from physio_dsl.cli import main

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
        (["bench", "--plan", str(BROKEN), "--no-train"], 1, "goal_reps: must be at least 1, got 0"),
        (["bench", "--seconds", "0"], 2, ""),
        (["schema", "--out", "/proc/physio-cannot-write"], 1, "cannot write"),
        (["sim", PLAN, "--out", "/proc/physio-cannot-write/x.jsonl"], 1, "cannot write"),
        (["sim", PLAN, "--policy", "{tmp}"], 1, "is not a trained policy"),
        (["train", "no/such/config.yaml"], 1, "file not found"),
        (["train", PLAN], 1, "expected a 'policy' document here, this is a 'plan'"),
        (["eval", "--plan", str(BROKEN), "--policy", "fixed"], 1, "goal_reps: must be at least 1"),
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

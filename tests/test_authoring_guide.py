"""docs/authoring.md runs as written: every ``$`` command of its ``console`` blocks, in order,
from a temporary folder, with the printed output compared where the guide shows it.

The guide's rules, for whoever edits it:

- ``$ cd DIR`` changes the folder the next commands run in; any other ``$`` line runs in
  bash and must exit 0 (unless it is ``physio validate`` shown printing problems, which
  must exit 1; ``warning:`` lines alone are not problems).
- The lines under a command are its output (stdout and stderr together). A line ``...``
  stands for any number of lines, and ``...`` inside a line for any text. A command with
  no lines under it is only run. In ``physio run``'s output, numbers with a decimal point
  and runs of spaces are compared loosely (training and simulation details may move the
  second decimal; the layout is what the guide documents).
- ``<!-- file: PATH -->`` just before a ``yaml`` block writes that block to PATH (what the
  reader does in their editor).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
GUIDE = ROOT / "docs" / "authoring.md"
BIN = str(Path(sys.executable).parent)

_FENCE = re.compile(r"^```(\w*)\s*$")
_FILE = re.compile(r"^<!--\s*file:\s*(\S+)\s*-->\s*$")


@dataclass
class Command:
    line: int
    command: str
    output: list[str] = field(default_factory=list)


@dataclass
class WriteFile:
    line: int
    path: str
    text: str


def parse_guide(text: str) -> list[Command | WriteFile]:
    """The guide's steps in order: commands with their shown output, and files to write."""
    steps: list[Command | WriteFile] = []
    lines = text.splitlines()
    i = 0
    pending_file: str | None = None
    while i < len(lines):
        marker = _FILE.match(lines[i])
        fence = _FENCE.match(lines[i])
        if marker:
            pending_file = marker.group(1)
            i += 1
            continue
        if not fence:
            if lines[i].strip():
                pending_file = None
            i += 1
            continue
        lang, start = fence.group(1), i + 1
        i = start
        while i < len(lines) and not lines[i].startswith("```"):
            i += 1
        body = lines[start:i]
        i += 1
        if lang == "yaml" and pending_file:
            steps.append(WriteFile(start + 1, pending_file, "\n".join(body) + "\n"))
        elif lang == "console":
            for n, line in enumerate(body, start + 1):
                if line.startswith("$ "):
                    steps.append(Command(n, line[2:]))
                elif steps and isinstance(steps[-1], Command):
                    steps[-1].output.append(line)
                else:
                    raise AssertionError(f"authoring.md:{n}: output before any command")
        pending_file = None
    return steps


def _pattern(expected: list[str]) -> re.Pattern[str]:
    parts = []
    for line in expected:
        if line.strip() == "...":
            parts.append(r"(?:[^\n]*\n)*?")
        else:
            parts.append(".*".join(re.escape(p) for p in line.rstrip().split("...")) + r"\n")
    return re.compile("".join(parts))


def _loose(text: str) -> str:
    text = re.sub(r"\d+\.\d+", "N", text)
    return re.sub(r"[ \t]+", " ", text)


def matches(expected: list[str], actual: str, loose: bool = False) -> bool:
    """Whether ``actual`` (the command's whole output) is what the guide shows."""
    shown = "\n".join(line.rstrip() for line in actual.rstrip("\n").splitlines()) + "\n"
    want = list(expected)
    while want and not want[-1].strip():
        want.pop()
    if loose:
        shown = _loose(shown)
        want = [_loose(line) for line in want]
    return _pattern(want).fullmatch(shown) is not None


def test_matching_rules():
    assert matches(["a", "...", "d"], "a\nb\nc\nd\n")
    assert matches(["a", "...", "b"], "a\nb\n")
    assert matches(["x ... z"], "x y z\n")
    assert not matches(["a", "b"], "a\nc\n")
    assert not matches(["a"], "a\nmore\n")
    assert matches(["r 7.09 / 18"], "r   17.93 / 18\n", loose=True)
    steps = parse_guide(
        "<!-- file: p.yaml -->\n```yaml\nk: 1\n```\n\n```console\n$ ls\np.yaml\n$ cd x\n```\n"
    )
    assert steps == [
        WriteFile(3, "p.yaml", "k: 1\n"),
        Command(7, "ls", ["p.yaml"]),
        Command(9, "cd x"),
    ]


def _env() -> dict[str, str]:
    env = {
        k: v for k, v in os.environ.items() if k not in ("FORCE_COLOR", "TTY_COMPATIBLE", "COLUMNS")
    }
    env["PATH"] = BIN + os.pathsep + env.get("PATH", "")
    env["NO_COLOR"] = "1"
    return env


def test_the_guide_covers_the_clinicians_workflow():
    commands = [s.command for s in parse_guide(GUIDE.read_text("utf-8")) if isinstance(s, Command)]
    for needed in ("physio init", "physio show", "physio validate", "physio run"):
        assert any(c.startswith(needed) for c in commands), needed
    assert any("--episodes" in c for c in commands if c.startswith("physio run"))


def test_the_guide_shows_a_warning_and_a_pattern_too_long_for_a_short_plan():
    """Issue 25, items 2 and 13: the guide's short plan shows both, as validate prints them
    (its slow twin below runs them)."""
    steps = parse_guide(GUIDE.read_text("utf-8"))
    shown = [line for s in steps if isinstance(s, Command) for line in s.output]
    assert any(": warning: safety.max_increase: " in line for line in shown)
    assert any("can drop at set 15, after the last set (8)" in line for line in shown)
    written = [s.path for s in steps if isinstance(s, WriteFile)]
    assert written.count("plans/after_stroke.yaml") == 2
    assert "patients/patterns/drastic_decline_short.yaml" in written


@pytest.mark.slow
def test_every_command_of_the_guide_runs_as_shown(tmp_path):
    steps = parse_guide(GUIDE.read_text("utf-8"))
    cwd = tmp_path
    env = _env()
    ran = 0
    for step in steps:
        where = f"docs/authoring.md:{step.line}"
        if isinstance(step, WriteFile):
            target = cwd / step.path
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(step.text, encoding="utf-8")
            continue
        if step.command.startswith("cd "):
            cwd = (cwd / step.command[3:].strip()).resolve()
            assert cwd.is_dir(), where
            continue
        done = subprocess.run(
            ["bash", "-c", step.command],
            cwd=cwd,
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            timeout=600,
        )
        ran += 1
        shows_problems = any(re.match(r"^\S+:\d+:\d+: (?!warning: )", line) for line in step.output)
        expected_code = 1 if shows_problems and step.command.startswith("physio validate") else 0
        assert done.returncode == expected_code, f"{where}: $ {step.command}\n{done.stdout}"
        if step.output:
            loose = step.command.startswith("physio run")
            assert matches(step.output, done.stdout, loose), (
                f"{where}: $ {step.command}\n--- the guide shows:\n"
                + "\n".join(step.output)
                + "\n--- it printed:\n"
                + done.stdout
            )
    assert ran >= 5

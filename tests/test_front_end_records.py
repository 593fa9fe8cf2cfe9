"""The front ends over the session engine give the records they gave before it moved.

``tests/data/front_ends/`` holds what a scripted live session, two simulated sessions of
``physio serve --simulate`` (the paper plan, and a plan with safety limits and rests) and a
TUI pilot session sent and logged on ``main`` at 74683f5, before the engine's clean-up
(issue 21). Each is played again here and compared line by line; only what names this run
(the session id, the plan's and the log's paths) is left out. Regenerate the files only for
a change that is meant to change a record: ``python tests/test_front_end_records.py``.
"""

from __future__ import annotations

import asyncio
import json
import sys
import tempfile
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).absolute().parent.parent
if str(ROOT) not in sys.path:  # ``import tui`` finds the repository's package, not tests/tui
    sys.path.insert(0, str(ROOT))

from tests.test_runtime_script import PATIENT_ID, PLAN, drive  # noqa: E402

DATA = ROOT / "tests" / "data" / "front_ends"
SAFETY_PLAN = DATA / "strengthening.yaml"  # the shipped plan as it was then, kept
# Message fields that name this run, not what happened in it.
RUN_FIELDS = ("session", "plan", "log")


def _lines(items: list[dict[str, Any]]) -> list[str]:
    return [json.dumps(m) + "\n" for m in items]


def _messages(seen: list[dict[str, Any]]) -> list[str]:
    return _lines([{k: v for k, v in m.items() if k not in RUN_FIELDS} for m in seen])


def runtime_sessions(folder: Path) -> dict[str, list[str]]:
    """The messages and log lines of the three runtime sessions, played in ``folder``."""
    from physio_dsl.runtime.clock import ManualClock
    from physio_dsl.runtime.session import open_live_session

    live = open_live_session(
        PLAN,
        PATIENT_ID,
        "average_performer",
        "heuristic",
        folder / "live",
        interpreter="rules",
        clock=ManualClock(),
    )
    out = {"live_messages": _messages(drive(live))}
    for name, plan, profile, pattern, seed in (
        ("sim", PLAN, "low_performer", "struggling_day", 5),
        ("safety", SAFETY_PLAN, None, None, 2),
    ):
        session = open_live_session(
            plan,
            PATIENT_ID,
            profile,
            "random",
            folder / name,
            seed=seed,
            simulate=True,
            pattern=pattern,
            interpreter="rules",
            clock=ManualClock(),
        )
        seen = list(session.opening()) + session.receive('{"type": "start"}')
        out[f"{name}_messages"] = _messages(seen)
    for name in ("live", "sim", "safety"):
        lines = (folder / name / "session.jsonl").read_text().splitlines(keepends=True)
        out[f"{name}_log"] = lines
    return out


def tui_session(folder: Path) -> list[str]:
    """The session log a TUI pilot exports: policy sets, a wizard's reps, a role-played
    set, a restart of the block and the rest played by the policy."""
    from tui import make_app

    async def pilot() -> None:
        app = make_app(
            PLAN,
            "low_performer",
            "struggling_day",
            "heuristic",
            1,
            animate=False,
            export_dir=folder,
        )
        async with app.run_test(size=(100, 40)) as p:
            await p.press("space", "space", "w", "7", "enter", "space", "b", "space")
            await p.press("p", "6", "enter", "4", "enter")
            for _ in range(14):
                await p.press("space")
            await p.press("e")
            await p.pause()

    asyncio.run(pilot())
    (log,) = folder.glob("*.jsonl")
    return log.read_text().splitlines(keepends=True)


def _expected(name: str) -> list[str]:
    return (DATA / f"{name}.jsonl").read_text().splitlines(keepends=True)


@pytest.fixture(scope="module")
def runtime(tmp_path_factory: pytest.TempPathFactory) -> dict[str, list[str]]:
    return runtime_sessions(tmp_path_factory.mktemp("front_ends"))


@pytest.mark.parametrize(
    "name",
    [
        "live_messages",
        "live_log",
        "sim_messages",
        "sim_log",
        "safety_messages",
        "safety_log",
    ],
)
def test_runtime_session_as_before(runtime: dict[str, list[str]], name: str) -> None:
    expected = _expected(name)
    assert len(runtime[name]) == len(expected)
    for number, (got, want) in enumerate(zip(runtime[name], expected, strict=True), 1):
        assert got == want, f"{name} line {number}"


def test_tui_pilot_session_as_before(tmp_path: Path) -> None:
    assert tui_session(tmp_path) == _expected("tui_log")


if __name__ == "__main__":
    DATA.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        for key, lines in runtime_sessions(Path(tmp)).items():
            (DATA / f"{key}.jsonl").write_text("".join(lines))
    with tempfile.TemporaryDirectory() as tmp:
        (DATA / "tui_log.jsonl").write_text("".join(tui_session(Path(tmp))))

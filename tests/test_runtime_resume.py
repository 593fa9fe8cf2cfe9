"""Resuming ``physio serve`` from its log: kill -9 mid-session and resume gives the same log
as an uninterrupted run (what happened identical; the times are the times it happened); a
torn last line is dropped; a log of another session (corrupt header, another plan or seed,
a tampered line, an older format) is refused with exit 1 and left untouched."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from physio_dsl.cli import main
from physio_dsl.errors import PhysioError
from physio_dsl.runtime.session import open_live_session
from physio_dsl.sim.records import WHEN_COLUMNS

from .test_runtime_script import ARGS, PLAN, ROOT, Served, drive, drive_served


def _open(log: Path, seed: int | None = None):  # type: ignore[no-untyped-def]
    return open_live_session(PLAN, "P001", "average_performer", "heuristic", log, seed)


def _snapshot(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def _what(log: Path) -> list[dict[str, object]]:
    """The log's lines without their times (when each set and rest happened)."""
    rows = [json.loads(line) for line in (log / "session.jsonl").read_text().splitlines()]
    return [{k: v for k, v in row.items() if k not in WHEN_COLUMNS} for row in rows]


def _untimed(message: dict[str, object]) -> dict[str, object]:
    return {k: v for k, v in message.items() if k != "started_at"}


def test_kill_9_at_set_7_then_resume_gives_the_uninterrupted_log(tmp_path: Path) -> None:
    whole = tmp_path / "whole"
    served = Served(whole)
    reference = drive_served(served)
    assert served.close() == 0

    cut = tmp_path / "cut"
    served = Served(cut)
    drive_served(served, kill_after_set=7)
    assert served.proc.returncode == -9
    assert len((cut / "session.jsonl").read_text().splitlines()) == 7

    served = Served(cut)
    resumed = drive_served(served)
    assert served.close() == 0
    hello = resumed[0]
    assert hello["type"] == "hello" and hello["resumed"] is True and hello["next_set"] == 8
    assert [h["set"] for h in hello["history"]] == list(range(1, 8))
    # The same next instruction as the uninterrupted run gave for set 8.
    first = next(m for m in resumed if m["type"] == "instruction")
    expected = next(m for m in reference if m["type"] == "instruction" and m["set"] == 8)
    assert _untimed(first) == _untimed(expected)
    assert _what(cut) == _what(whole) and len(_what(cut)) == 18
    # The lines logged before the kill are kept as they were, byte for byte.
    kept = (cut / "session.jsonl").read_text().splitlines()[:7]
    assert [json.loads(line) for line in kept][6]["set"] == 7
    assert reference[-1]["sets_done"] == resumed[-1]["sets_done"] == 18


def test_kill_9_while_a_question_waits_then_resume(tmp_path: Path) -> None:
    whole = tmp_path / "whole"
    served = Served(whole)
    drive_served(served)
    assert served.close() == 0
    cut = tmp_path / "cut"
    served = Served(cut)
    drive_served(served, kill_at=("question", 9))  # set 9 observed, not yet answered
    assert len((cut / "session.jsonl").read_text().splitlines()) == 8
    served = Served(cut)
    resumed = drive_served(served)
    assert served.close() == 0
    assert resumed[0]["next_set"] == 9 and resumed[1]["type"] == "instruction"
    assert _what(cut) == _what(whole)


def test_a_torn_last_line_is_dropped_and_the_session_resumes(tmp_path: Path) -> None:
    whole = tmp_path / "whole"
    drive(_open(whole))

    log = tmp_path / "torn"
    drive(_open(log), until_set=10)
    text = (log / "session.jsonl").read_bytes()
    assert len(text.splitlines()) == 10
    (log / "session.jsonl").write_bytes(text + b'{"episode":0,"set":11,"pha')
    session = _open(log)
    assert session.resumed and session.engine.set_number == 11
    assert (log / "session.jsonl").read_bytes() == text
    drive(session)
    assert _what(log) == _what(whole)


def test_a_resumed_finished_session_says_hello_and_end(tmp_path: Path) -> None:
    log = tmp_path / "log"
    drive(_open(log))
    session = _open(log)
    hello, end = session.opening()  # joining a session that has ended
    assert hello["next_set"] == 19 and len(hello["history"]) == 18 and hello["resumed"]
    assert end["type"] == "end" and end["sets_done"] == 18
    out = session.receive('{"type": "start"}')
    assert [m["type"] for m in out] == ["end"]


@pytest.fixture(scope="module")
def logged(tmp_path_factory: pytest.TempPathFactory) -> Path:
    log = tmp_path_factory.mktemp("logged") / "log"
    drive(_open(log), until_set=4)
    return log


def _refused(tmp_path: Path, source: Path, capsys: pytest.CaptureFixture[str], *args: str) -> str:
    log = tmp_path / "copy"
    log.mkdir()
    for name, data in _snapshot(source).items():
        (log / name).write_bytes(data)
    return _refused_in(log, capsys, *args)


def _refused_in(log: Path, capsys: pytest.CaptureFixture[str], *args: str) -> str:
    before = _snapshot(log)
    plan = args[0] if args else str(PLAN)
    rest = list(args[1:]) if args else []
    code = main(["serve", plan, *ARGS, "--log", str(log), *rest])
    err = capsys.readouterr().err
    assert code == 1, err
    assert "Traceback" not in err
    assert _snapshot(log) == before
    return err


def test_a_corrupt_header_is_refused_and_the_log_untouched(
    tmp_path: Path, logged: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = tmp_path / "copy"
    log.mkdir()
    for name, data in _snapshot(logged).items():
        (log / name).write_bytes(data)
    (log / "session.json").write_text('{"format": "physio-session/1", "plan": ')
    err = _refused_in(log, capsys)
    assert "session.json is corrupt" in err and "another --log" in err


def test_another_plan_on_resume_is_refused(
    tmp_path: Path, logged: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    other = ROOT / "plans" / "paper_complex.yaml"
    err = _refused(tmp_path, logged, capsys, str(other))
    assert "is not the plan this session was started with" in err


def test_another_seed_on_resume_is_refused(
    tmp_path: Path, logged: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    err = _refused(tmp_path, logged, capsys, str(PLAN), "--seed", "5")
    assert "seed is 5, the log has 0" in err


def test_a_tampered_line_is_refused(
    tmp_path: Path, logged: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = tmp_path / "copy"
    log.mkdir()
    for name, data in _snapshot(logged).items():
        (log / name).write_bytes(data)
    rows = [json.loads(line) for line in (log / "session.jsonl").read_text().splitlines()]
    rows[2]["requested_reps"] += 1  # what the policy asked: the replay asks it again
    (log / "session.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    err = _refused_in(log, capsys)
    assert "does not replay" in err and "set 3" in err and "requested_reps" in err


def test_a_log_without_its_header_is_refused(tmp_path: Path) -> None:
    log = tmp_path / "log"
    log.mkdir()
    (log / "session.jsonl").write_text("{}\n")
    with pytest.raises(PhysioError, match="not a session folder"):
        _open(log)


@pytest.mark.parametrize("policy", ["random", "belief"])
def test_a_resumed_session_of_a_stateful_policy_goes_on_as_it_would_have(
    tmp_path: Path, policy: str
) -> None:
    """Random (its RNG) and belief (its posterior) policies: after a resume the rest of the
    session, and so the whole log, is what an uninterrupted run gives."""

    def start(log: Path):  # type: ignore[no-untyped-def]
        return open_live_session(PLAN, "P001", "low_performer", policy, log, 3)

    whole = tmp_path / "whole"
    drive(start(whole))
    cut = tmp_path / "cut"
    drive(start(cut), until_set=6)
    drive(start(cut))
    assert _what(cut) == _what(whole)

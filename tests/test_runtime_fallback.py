"""A live session never stalls on a library: answers in words read by the default
interpreter, a broken embedding backend or IMU counter falling back (said once on stderr
and in the log), and every error followed by the prompt the session still waits on."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path
from typing import Any

import pytest

from physio_dsl.perception import embed
from physio_dsl.runtime.session import LiveSession, open_live_session

from .test_runtime_script import PLAN, ROOT, TIMEOUT, serve_command

# Answers in words with the score a physiotherapist gives them on Borg CR10 (anchors:
# "very hard" 7, "moderate"/"fine" 3, "easy" 2; "a bit tiring" is somewhat hard, 4).
WORDS = {
    3: ("it was ok a bit tiring", 4.0),
    6: ("That felt fine.", 3.0),
    9: ("It was very hard.", 7.0),
    12: ("Quite easy.", 2.0),
    15: ("That was a little difficult.", 4.0),
    18: ("Very hard.", 7.0),
}
needs_wordllama = pytest.mark.skipif(not embed.available(), reason="wordllama is not installed")


def _words_reply(message: dict[str, Any]) -> list[dict[str, Any]]:
    if message["type"] == "instruction":
        return [{"type": "observation", "reps": message["instructed_reps"]}]
    if message["type"] == "question":
        return [{"type": "answer", "text": WORDS[message["set"]][0]}]
    return []


def _serve_in_words(log: Path, env: dict[str, str]) -> tuple[list[dict[str, Any]], str]:
    """A whole ``physio serve --stdio`` session answered in words: messages and stderr."""
    script: list[dict[str, Any]] = [{"type": "start"}]
    proc = subprocess.Popen(
        serve_command(log, "--stdio"),
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        cwd=ROOT,
        env=env,
    )
    assert proc.stdin is not None and proc.stdout is not None
    seen: list[dict[str, Any]] = []
    try:
        while script:
            proc.stdin.write(json.dumps(script.pop(0)).encode() + b"\n")
            proc.stdin.flush()
            while True:  # read until the server waits for the robot again (or ends)
                line = proc.stdout.readline()
                assert line, proc.stderr.read().decode() if proc.stderr else ""
                message = json.loads(line)
                seen.append(message)
                script += _words_reply(message)
                if message["type"] in ("instruction", "question", "end", "error"):
                    break
            if seen[-1]["type"] in ("end", "error"):
                break
        proc.stdin.close()
        assert proc.wait(timeout=TIMEOUT) == 0
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait(timeout=TIMEOUT)
    assert proc.stderr is not None
    return seen, proc.stderr.read().decode()


def _rows(log: Path) -> list[dict[str, Any]]:
    return [json.loads(line) for line in (log / "session.jsonl").read_text().splitlines()]


def _assert_completed_in_words(seen: list[dict[str, Any]], rows: list[dict[str, Any]]) -> None:
    kinds = [m["type"] for m in seen]
    assert "error" not in kinds and kinds[-1] == "end" and seen[-1]["sets_done"] == 18
    assert [r["set"] for r in rows] == list(range(1, 19))
    heard = {r["set"]: r["reported_pe"] for r in rows if r["reported_pe"] is not None}
    assert heard == {number: score for number, (_, score) in WORDS.items()}
    assert {r["set"]: r["answer"] for r in rows if r["answer"]} == {
        number: text for number, (text, _) in WORDS.items()
    }


def test_a_stdio_session_answered_in_words_uses_the_default_interpreter(tmp_path: Path) -> None:
    log = tmp_path / "log"
    seen, stderr = _serve_in_words(log, {**os.environ, "PYTHONPATH": str(ROOT)})
    rows = _rows(log)
    _assert_completed_in_words(seen, rows)
    expected = "embed" if embed.available() else "rules"
    assert {r["reading"] for r in rows if r["reported_pe"] is not None} == {expected}
    assert all(r["notes"] == [] for r in rows) and "warning" not in stderr
    assert f"read by the '{expected}' exertion interpreter" in stderr


# A tokenizers that imports but cannot encode, like tokenizers 1.0 under code written for
# 0.2x (no no_padding, no encode_batch): the embedding backend breaks at run time.
BROKEN_TOKENIZERS = """
class Tokenizer:
    @staticmethod
    def from_file(path):
        return Tokenizer()
"""


@needs_wordllama
def test_a_broken_embedding_backend_falls_back_to_the_rules_and_says_so_once(
    tmp_path: Path,
) -> None:
    fake = tmp_path / "site"
    (fake / "tokenizers").mkdir(parents=True)
    (fake / "tokenizers" / "__init__.py").write_text(BROKEN_TOKENIZERS)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(fake), str(ROOT)])}
    log = tmp_path / "log"
    seen, stderr = _serve_in_words(log, env)
    rows = _rows(log)
    _assert_completed_in_words(seen, rows)
    assert {r["reading"] for r in rows if r["reported_pe"] is not None} == {"rules"}
    warned = [line for line in stderr.splitlines() if "exertion interpreter failed" in line]
    assert len(warned) == 1, stderr
    assert "'embed'" in warned[0] and "AttributeError" in warned[0] and "'rules'" in warned[0]
    # The log says so in the first set's line, once.
    notes = [(r["set"], note) for r in rows for note in r["notes"]]
    assert len(notes) == 1 and notes[0][0] == 1 and "'embed'" in notes[0][1]
    assert "Traceback" not in stderr


def _session(tmp_path: Path, **kw: Any) -> LiveSession:
    said: list[str] = []
    session = open_live_session(
        PLAN, "P001", "average_performer", "heuristic", tmp_path / "log", say=said.append, **kw
    )
    session.said = said  # type: ignore[attr-defined]
    assert [m["type"] for m in session.receive('{"type": "start"}')] == ["instruction"]
    return session


def _to_question(session: LiveSession) -> None:
    for _ in range(3):
        out = session.receive('{"type": "observation", "reps": 10}')
    assert out[-1]["type"] == "question", out


@needs_wordllama
def test_an_embedding_that_breaks_mid_session_falls_back_on_that_answer(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    session = _session(tmp_path)
    assert session.interpreter.name == "embed"

    def broken(self: Any, text: str) -> Any:
        raise RuntimeError("the weights file went away")

    # Several cues make the hybrid reader ask the embedding (a single cue would not; the
    # pain is read apart and is not one of them).
    monkeypatch.setattr(embed.EmbeddingIndex, "query", broken)
    _to_question(session)
    out = session.receive('{"type": "answer", "text": "Tough and tiring, my arm aches a bit."}')
    assert out[0]["type"] == "feedback" and out[-1]["type"] == "instruction"
    row = session.journal.records[-1]  # type: ignore[union-attr]
    assert row["reading"] == "rules" and row["reported_pe"] is not None
    assert len(row["notes"]) == 1 and "the weights file went away" in row["notes"][0]
    assert session.said == row["notes"]  # type: ignore[attr-defined]
    assert session.interpreter.name == "rules"


def test_an_internal_error_is_followed_by_the_prompt_waiting(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    session = _session(tmp_path, interpreter="rules")
    _to_question(session)
    question = session.pending()
    assert [m["type"] for m in question] == ["question"]

    def bug(self: Any, *args: Any, **kwargs: Any) -> Any:
        raise AttributeError("'Tokenizer' object has no attribute 'no_padding'")

    monkeypatch.setattr(LiveSession, "_read_answer", bug)
    out = session.receive('{"type": "answer", "text": "it was ok a bit tiring"}')
    assert out[0]["type"] == "error" and out[0]["error"].startswith("internal error")
    assert (out[0]["awaiting"], out[0]["set"]) == ("answer", 3)
    assert out[1:] == question  # the robot is asked again, not left waiting
    monkeypatch.undo()
    out = session.receive('{"type": "answer", "text": "it was ok a bit tiring"}')
    assert out[0]["type"] == "feedback" and out[0]["reported_pe"] == 4.0


def test_an_imu_counter_that_cannot_run_asks_for_the_count_and_says_so_once(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import physio_dsl.perception as perception
    from physio_dsl.perception.synthetic import SyntheticSet, synthesize, write_logged_folder

    recording = write_logged_folder(
        synthesize(SyntheticSet(exercise="abduction", reps=7, seed=3)), tmp_path / "imu"
    )

    def no_scipy(*args: Any, **kwargs: Any) -> Any:  # scipy's import failing inside
        raise ImportError("No module named 'scipy'")

    monkeypatch.setattr(perception, "count_reps", no_scipy)
    session = _session(tmp_path, interpreter="rules")
    for _ in range(2):
        out = session.receive(json.dumps({"type": "observation", "imu": str(recording)}))
        assert out[0]["type"] == "error" and "count the reps and send" in out[0]["error"]
        assert out[1]["type"] == "instruction" and out[1]["set"] == 1
    assert len(session.said) == 1 and "ImportError" in session.said[0]  # type: ignore[attr-defined]
    out = session.receive('{"type": "observation", "reps": 9}')
    assert out[0]["type"] == "feedback"
    row = session.journal.records[-1]  # type: ignore[union-attr]
    assert row["counted_by"] == "robot" and row["notes"] == session.said  # type: ignore[attr-defined]


def test_serve_names_an_unknown_interpreter_before_touching_the_log(tmp_path: Path) -> None:
    log = tmp_path / "log"
    proc = subprocess.run(
        [*serve_command(log, "--stdio", "--interpreter", "gpt")],
        stdin=subprocess.DEVNULL,
        capture_output=True,
        cwd=ROOT,
        timeout=TIMEOUT,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )
    assert proc.returncode == 1
    assert "unknown exertion interpreter 'gpt'" in proc.stderr.decode()
    assert not log.exists()

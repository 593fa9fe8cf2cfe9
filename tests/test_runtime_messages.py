"""Every bad client message gets one ``error`` naming the problem and what the session
waits for, then that prompt again, and the session goes on;
pause/resume, quit, IMU observations, answers asked again; the protocol's schemas and
``docs/runtime.md`` agree."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from physio_dsl.runtime import protocol
from physio_dsl.runtime.session import LiveSession, open_live_session

from .test_runtime_script import PLAN, ROOT

DOC = ROOT / "docs" / "runtime.md"


@pytest.fixture()
def session(tmp_path: Path) -> LiveSession:
    s = open_live_session(PLAN, "P001", "average_performer", "heuristic", tmp_path / "log")
    assert [m["type"] for m in s.opening()] == ["hello"]  # on joining
    out = s.receive('{"type": "start"}')
    assert [m["type"] for m in out] == ["instruction"]
    return s


# What a session waiting for each thing repeats after an error.
REPEATED = {"observation": "instruction", "answer": "question", "resume": "state", "nothing": "end"}


def _one_error(
    session: LiveSession, raw: str | bytes, awaiting: str = "observation"
) -> dict[str, Any]:
    """One ``error`` saying what the session waits for, then that prompt again, unchanged."""
    before = (session.engine.set_number, len(session.engine.sets), session.paused)
    waiting = session.pending()
    out = session.receive(raw)
    assert out[0]["type"] == "error", out
    assert set(out[0]) == {"type", "error", "received", "id", "awaiting", "set"}
    assert out[0]["awaiting"] == awaiting
    number = session.engine.set_number if awaiting in ("observation", "answer") else None
    assert out[0]["set"] == number
    assert [m["type"] for m in out[1:]] == [REPEATED[awaiting]] and out[1:] == waiting, out
    assert (session.engine.set_number, len(session.engine.sets), session.paused) == before
    return out[0]


BAD: list[tuple[str | bytes, str]] = [
    ("not json", "not JSON"),
    ("{", "not JSON"),
    ("[1, 2]", "an array, not a JSON object"),
    ('"observation"', "a string, not a JSON object"),
    ("42", "a number, not a JSON object"),
    ("null", "null, not a JSON object"),
    ("{}", "no 'type'"),
    ('{"reps": 3}', "no 'type'"),
    ('{"type": "dance"}', "unknown message type 'dance'"),
    ('{"type": 7}', "unknown message type '7'"),
    ('{"type": "observation"}', "either 'reps', 'imu' or 'imu_data'"),
    ('{"type": "observation", "reps": 3, "imu": "a.csv"}', "either 'reps', 'imu' or 'imu_data'"),
    ('{"type": "observation", "imu_data": "not base64!"}', "not base64"),
    ('{"type": "observation", "reps": 3, "set": 2}', "for set 2, but the session is at set 1"),
    ('{"type": "answer", "text": "fine", "confidence": 1.5}', "'confidence' should be less"),
    ('{"type": "end_rest"}', "no rest is being timed"),
    ('{"type": "observation", "reps": -3}', "'reps' should be greater than or equal to 0"),
    ('{"type": "observation", "reps": "ten"}', "'reps' should be a valid integer"),
    ('{"type": "observation", "reps": 3.5}', "'reps' should be a valid integer"),
    ('{"type": "observation", "reps": true}', "'reps' should be a valid integer"),
    ('{"type": "observation", "reps": 201}', "less than or equal to 200"),
    ('{"type": "observation", "reps": 3, "extra": 1}', "has no field 'extra'"),
    ('{"type": "observation", "reps": NaN}', "not JSON"),
    ('{"type": "observation", "imu": "/no/such/file.csv"}', "/no/such/file.csv"),
    ('{"type": "answer", "pe": 5}', "no question is waiting"),
    ('{"type": "answer", "pe": 11}', "'pe' should be less than or equal to 10"),
    ('{"type": "answer", "pe": "high"}', "'pe' should be a valid number"),
    ('{"type": "answer"}', "either 'text' or 'pe'"),
    ('{"type": "answer", "pe": 4, "confidence": 0.9}', "go with a 'text' answer"),
    ('{"type": "override", "reps": 0}', "greater than or equal to 1"),
    ('{"type": "override", "reps": 5, "confirm": "yes"}', "'confirm' should be a valid boolean"),
    ('{"type": "start"}', "already started"),
    (b"\xff\xfe\xfd", "not UTF-8"),
    (b"\x00\x01\x02binary", "not JSON"),
    ("x" * (10 * 1024 * 1024), "too long"),
    ("[" * 60_000 + "]" * 60_000, "too long"),
    ("[" * 30_000 + "]" * 30_000, "not JSON"),
    ("", "empty"),
]


@pytest.mark.parametrize(("raw", "says"), BAD, ids=[f"bad{i}" for i in range(len(BAD))])
def test_a_bad_message_is_one_error_and_the_session_goes_on(
    session: LiveSession, raw: str | bytes, says: str
) -> None:
    error = _one_error(session, raw)
    assert says in error["error"]
    assert len(error["received"]) <= 200
    # ... and the session goes on: set 1 can still be done.
    out = session.receive('{"type": "observation", "reps": 9, "set": 1}')
    assert [m["type"] for m in out] == ["feedback", "instruction"]
    assert out[1]["set"] == 2


def test_pause_and_resume(session: LiveSession) -> None:
    assert session.receive('{"type": "pause"}') == [{"type": "state", "paused": True}]
    for raw in (
        '{"type": "observation", "reps": 9}',
        '{"type": "override", "reps": 9}',
        '{"type": "answer", "pe": 3}',
    ):
        assert "paused" in _one_error(session, raw, "resume")["error"]
    assert session.opening()[1] == {"type": "state", "paused": True}
    out = session.receive('{"type": "resume"}')
    assert out[0] == {"type": "state", "paused": False}
    assert out[1]["type"] == "instruction" and out[1]["set"] == 1
    assert session.receive('{"type": "observation", "reps": 9}')[0]["type"] == "feedback"


def test_an_off_topic_answer_is_asked_again(session: LiveSession) -> None:
    for _ in range(2):
        session.receive('{"type": "observation", "reps": 10}')
    out = session.receive('{"type": "observation", "reps": 10}')
    assert out == [{"type": "question", "set": 3, "text": out[0]["text"], "attempt": 1}]
    error = _one_error(session, '{"type": "observation", "reps": 1}', "answer")
    assert "observation" in error["received"]
    again = session.receive('{"type": "answer", "text": "Where is my wife?"}')
    assert again[0]["type"] == "question" and again[0]["attempt"] == 2
    again = session.receive('{"type": "answer", "text": "   "}')
    assert again[0]["attempt"] == 3
    out = session.receive('{"type": "answer", "text": "That was a little difficult."}')
    assert out[0]["type"] == "feedback" and out[0]["reported_pe"] == 4.0
    row = session.journal.records[-1]  # type: ignore[union-attr]
    assert row["answer"] == "That was a little difficult." and row["reported_pe"] == 4.0
    assert row["attempts"] == 3  # asked three times before it was answered


def test_an_imu_recording_is_counted(session: LiveSession, tmp_path: Path) -> None:
    pytest.importorskip("scipy")
    from physio_dsl.perception.synthetic import SyntheticSet, synthesize, write_logged_folder

    folder = write_logged_folder(
        synthesize(SyntheticSet(exercise="abduction", reps=7, seed=3)), tmp_path / "imu"
    )
    out = session.receive(json.dumps({"type": "observation", "imu": str(folder)}))
    assert out[0]["type"] == "feedback" and out[0]["observed_reps"] == 7
    row = session.journal.records[-1]  # type: ignore[union-attr]
    assert row["counted_by"] == "imu" and row["imu_file"] == str(folder)
    bad = tmp_path / "Inertial.csv"
    bad.write_text("Time (s),nonsense\n1,2,3\n")
    error = _one_error(session, json.dumps({"type": "observation", "imu": str(bad)}))
    assert str(bad) in error["error"]


def test_quit_ends_and_later_messages_are_errors(session: LiveSession) -> None:
    out = session.receive('{"type": "quit"}')
    assert out[0]["type"] == "end" and out[0]["sets_done"] == 0
    assert "ended" in _one_error(session, '{"type": "observation", "reps": 3}', "nothing")["error"]
    assert "ended" in _one_error(session, '{"type": "start"}', "nothing")["error"]


def test_messages_before_start_are_errors(tmp_path: Path) -> None:
    s = open_live_session(PLAN, "P001", "average_performer", "heuristic", tmp_path / "log")
    assert s.opening()[0]["type"] == "hello" and len(s.opening()) == 1
    out = s.receive('{"type": "observation", "reps": 3}')
    assert out == [
        {
            "type": "error",
            "error": 'the session has not started: send {"type": "start"} first',
            "received": "observation",
            "id": None,
            "awaiting": "start",
            "set": None,
        }
    ]


def test_every_server_message_is_valid_against_its_model(tmp_path: Path) -> None:
    from .test_runtime_script import drive

    s = open_live_session(PLAN, "P001", "average_performer", "heuristic", tmp_path / "log")
    for message in drive(s):
        model = protocol.SERVER_MESSAGES[message["type"]]
        assert model.model_validate(message).model_dump(mode="json") == message


def test_the_document_shows_every_message_schema() -> None:
    text = DOC.read_text(encoding="utf-8")
    begin, end = "<!-- BEGIN GENERATED SCHEMAS -->", "<!-- END GENERATED SCHEMAS -->"
    assert begin in text and end in text
    generated = text.split(begin, 1)[1].split(end, 1)[0].strip()
    assert generated == protocol.render_schemas().strip(), (
        "docs/runtime.md is out of date: python -m physio_dsl.runtime.protocol --write-docs"
    )
    for name in [*protocol.CLIENT_MESSAGES, *protocol.SERVER_MESSAGES]:
        assert f"#### `{name}`" in generated


def test_lone_surrogates_and_huge_numbers_are_errors(session: LiveSession) -> None:
    from physio_dsl.runtime.stdio import encode

    error = _one_error(session, '{"type": "\\ud800"}')
    assert "unknown message type" in error["error"]
    encode(error).decode("utf-8")  # echoed back as valid UTF-8
    assert (
        "not JSON"
        in _one_error(session, '{"type": "observation", "reps": 1' + "0" * 5000 + "}")["error"]
    )


def test_a_count_past_the_goal_is_taken_as_counted(session: LiveSession) -> None:
    # An over-eager patient: the counter's 150 is what happened (the protocol allows 200).
    replies = session.receive('{"type": "observation", "reps": 150}')
    assert [r["type"] for r in replies if r["type"] == "error"] == []
    feedback = next(r for r in replies if r["type"] == "feedback")
    assert feedback["observed_reps"] == 150
    # ... and the robot says what was counted, not "all 10 reps".
    assert feedback["utterance"] == "Well done: 150 reps, 140 more than the 10 asked."

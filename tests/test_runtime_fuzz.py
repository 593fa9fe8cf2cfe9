"""Whatever a client sends, the session answers with valid server messages and never
raises (hypothesis: random bytes, random text, random JSON, messages with random fields)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from physio_dsl.runtime import protocol  # noqa: E402
from physio_dsl.runtime.session import LiveSession, open_live_session  # noqa: E402

from .test_runtime_script import PLAN  # noqa: E402

JSON = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(-(2**70), 2**70)
    | st.floats(allow_nan=False, allow_infinity=False)
    | st.text(max_size=20),
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4)
    ),
    max_leaves=12,
)
# No quit (it would end the session at once); observations and answers most often.
TYPES = st.sampled_from(
    [*(t for t in protocol.CLIENT_MESSAGES if t != "quit"), "", "Observation", "hello"]
    + ["observation", "answer"] * 3
)
FIELDS = {
    "reps": st.integers(-5, 260) | JSON,
    "imu": st.sampled_from(["", "/no/such/recording", "."]) | JSON,
    "text": st.sampled_from(["That felt fine.", "Where is my wife?", "7", "", "eleven"]) | JSON,
    "pe": st.floats(-1, 12) | JSON,
    "confirm": st.booleans() | JSON,
    "extra": JSON,
}


def _is_str(value: object) -> bool:
    return isinstance(value, str)


MESSAGES = st.fixed_dictionaries({"type": TYPES}, optional=FIELDS).map(json.dumps)
# Well-formed messages too, so that the session moves on through its sets.
VALID = st.one_of(
    st.builds(lambda n: {"type": "observation", "reps": n}, st.integers(0, 120)),
    st.builds(lambda x: {"type": "answer", "pe": x}, st.floats(0, 10)),
    st.builds(lambda t: {"type": "answer", "text": t}, FIELDS["text"].filter(_is_str)),
    st.builds(
        lambda n, c: {"type": "override", "reps": n, "confirm": c},
        st.integers(1, 100),
        st.booleans(),
    ),
    st.just({"type": "resume"}),
    st.just({"type": "start"}),
).map(json.dumps)
RAW = st.one_of(
    VALID,
    VALID,
    VALID,
    MESSAGES,
    JSON.map(json.dumps),
    st.text(max_size=80),
    st.binary(max_size=80),
)


@pytest.fixture(scope="module")
def session(tmp_path_factory: pytest.TempPathFactory) -> LiveSession:
    log = tmp_path_factory.mktemp("fuzz") / "log"
    return open_live_session(PLAN, "P001", "average_performer", "heuristic", log)


@settings(
    max_examples=250,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(raws=st.lists(RAW, min_size=1, max_size=6))
def test_anything_a_client_sends_gets_valid_messages(
    session: LiveSession, raws: list[str | bytes]
) -> None:
    for raw in raws:
        out = session.receive(raw)
        assert out, raw
        for message in out:
            model = protocol.SERVER_MESSAGES[message["type"]]
            assert model.model_validate(message).model_dump(mode="json") == message
            json.dumps(message, ensure_ascii=False).encode("utf-8")
            if message["type"] == "error":
                assert "internal error" not in message["error"], (raw, message)
    # The log stays one line per finished set, in order.
    log: Any = session.journal
    lines = Path(log.log_path).read_text().splitlines() if log.log_path.exists() else []
    assert [json.loads(line)["set"] for line in lines] == list(range(1, len(lines) + 1))
    assert len(lines) == len(session.engine.sets)


def test_the_fuzzed_session_resumes_from_its_log(session: LiveSession) -> None:
    """Whatever was overridden, confirmed, counted and answered replays from the log."""
    log: Any = session.journal
    again = open_live_session(PLAN, "P001", "average_performer", "heuristic", log.folder)
    assert len(again.engine.sets) == len(session.engine.sets)
    assert list(again.engine.records()) == list(session.engine.records())

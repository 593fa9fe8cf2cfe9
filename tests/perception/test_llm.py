"""The LLM interpreter against a fake chat-completions server on 127.0.0.1."""

from __future__ import annotations

import contextlib
import json
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any

import pytest

from physio_dsl.cli import main
from physio_dsl.errors import PhysioError
from physio_dsl.perception import interpret_exertion, make_interpreter
from physio_dsl.perception.llm import (
    BORG_CR10_EXPLANATION,
    FEW_SHOT_EXAMPLES,
    LLMConfig,
    LLMError,
    LLMInterpreter,
    build_messages,
    parse_reply,
)


@dataclass
class FakeLLM:
    """What the fake server received, and what it should answer next."""

    url: str
    requests: list[dict[str, Any]] = field(default_factory=list)
    headers: list[dict[str, str]] = field(default_factory=list)
    replies: dict[str, str] = field(default_factory=dict)
    status: int = 200
    delay_s: float = 0.0
    raw: bytes | None = None


@pytest.fixture
def fake_llm() -> Iterator[FakeLLM]:
    """A chat-completions server on a free local port, shut down after the test."""
    state = FakeLLM(url="")
    # Set at teardown so a handler still sleeping out `delay_s` returns at once.
    stopping = threading.Event()

    class Handler(BaseHTTPRequestHandler):
        def do_POST(self) -> None:  # noqa: N802 - the stdlib's name
            body = json.loads(self.rfile.read(int(self.headers["Content-Length"])))
            state.requests.append({"path": self.path, **body})
            state.headers.append(dict(self.headers))
            if stopping.wait(state.delay_s):
                return
            answer = state.replies.get(body["messages"][-1]["content"], '{"score": null}')
            payload = (
                state.raw
                or json.dumps(
                    {"choices": [{"message": {"role": "assistant", "content": answer}}]}
                ).encode()
            )
            self.send_response(state.status)
            self.send_header("Content-Type", "application/json")
            self.send_header("Content-Length", str(len(payload)))
            self.end_headers()
            # The client may have given up first (the timeout test): nothing to tell it.
            with contextlib.suppress(ConnectionError):
                self.wfile.write(payload)

        def log_message(self, *args: object) -> None:
            pass

    class Server(ThreadingHTTPServer):
        # Request threads are joined at server_close, so none outlives its test and
        # writes into the next test's captured stderr.
        daemon_threads = False
        block_on_close = True

    server = Server(("127.0.0.1", 0), Handler)
    server.timeout = 5
    thread = threading.Thread(
        target=server.serve_forever, kwargs={"poll_interval": 0.05}, daemon=True
    )
    thread.start()
    state.url = f"http://127.0.0.1:{server.server_address[1]}/v1"
    try:
        yield state
    finally:
        stopping.set()
        server.shutdown()
        server.server_close()
        thread.join(timeout=5)


def test_prompt_follows_the_paper_design() -> None:
    messages = build_messages("How about this?")
    assert messages[0] == {"role": "system", "content": BORG_CR10_EXPLANATION}
    assert "Borg CR10" in messages[0]["content"] and "10 = maximal" in messages[0]["content"]
    assert len(FEW_SHOT_EXAMPLES) == 12
    shots = messages[1:-1]
    assert len(shots) == 24
    assert [m["role"] for m in shots] == ["user", "assistant"] * 12
    assert shots[0]["content"] == "That felt fine."
    assert json.loads(shots[1]["content"]) == {"score": 3}
    assert messages[-1] == {"role": "user", "content": "How about this?"}


def test_scores_through_the_endpoint(fake_llm: FakeLLM) -> None:
    fake_llm.replies["It was a bit of a slog."] = '{"score": 5, "reason": "effortful"}'
    reader = LLMInterpreter(LLMConfig(fake_llm.url, "test-model", api_key="sekret"))
    reading = interpret_exertion("It was a bit of a slog.", reader)
    assert reading.score == 5.0
    assert reading.evidence == ["llm test-model: effortful"]
    request = fake_llm.requests[0]
    assert request["path"] == "/v1/chat/completions"
    assert request["model"] == "test-model" and request["temperature"] == 0.0
    assert len(request["messages"]) == 26
    assert fake_llm.headers[0]["Authorization"] == "Bearer sekret"


def test_null_score_means_off_topic(fake_llm: FakeLLM) -> None:
    reader = LLMInterpreter(LLMConfig(fake_llm.url + "/chat/completions", "m"))
    assert reader.interpret("Where is my wife?").score is None
    assert fake_llm.requests[0]["path"] == "/v1/chat/completions"
    assert "Authorization" not in fake_llm.headers[0]


def test_http_error_is_a_clear_error(fake_llm: FakeLLM) -> None:
    fake_llm.status = 500
    fake_llm.raw = b"model overloaded"
    reader = LLMInterpreter(LLMConfig(fake_llm.url, "m"))
    with pytest.raises(LLMError, match="answered HTTP 500: model overloaded"):
        reader.interpret("fine")


def test_timeout_is_bounded(fake_llm: FakeLLM) -> None:
    fake_llm.delay_s = 1.0
    reader = LLMInterpreter(LLMConfig(fake_llm.url, "m", timeout_s=0.2))
    started = time.monotonic()
    with pytest.raises(LLMError, match="did not answer within 0.2 s"):
        reader.interpret("fine")
    assert time.monotonic() - started < 1.0


def test_not_json_and_no_choices(fake_llm: FakeLLM) -> None:
    reader = LLMInterpreter(LLMConfig(fake_llm.url, "m"))
    fake_llm.raw = b"<html>"
    with pytest.raises(LLMError, match="did not send JSON"):
        reader.interpret("fine")
    fake_llm.raw = b'{"error": "nope"}'
    with pytest.raises(LLMError, match=r"no choices\[0\].message.content"):
        reader.interpret("fine")


def test_unreachable_endpoint_falls_back_to_offline_and_says_so_once(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # Port 9 (discard) on localhost is closed on test machines: the connection is refused.
    config = LLMConfig("http://127.0.0.1:9/v1", "m", timeout_s=2)
    with pytest.raises(LLMError, match="cannot reach the LLM endpoint"):
        LLMInterpreter(config).interpret("That felt fine.")
    monkeypatch.setenv("PHYSIO_LLM_URL", "http://127.0.0.1:9/v1")
    monkeypatch.setenv("PHYSIO_LLM_MODEL", "m")
    said: list[str] = []
    reader = make_interpreter("llm", on_fallback=said.append)
    assert reader.name == "llm"  # the endpoint is only tried with the first answer
    first = interpret_exertion("That felt fine.", reader)
    second = interpret_exertion("Very hard.", reader)
    assert (first.score, second.score) == (3.0, 7.0)
    assert first.evidence == ["'fine' (neutral) = 3"]
    assert first.source == second.source == reader.name != "llm"  # offline took over
    assert len(said) == 1 and said[0].startswith("the 'llm' exertion interpreter failed")
    assert "cannot reach the LLM endpoint" in said[0] and f"'{reader.name}'" in said[0]


@pytest.mark.parametrize(
    ("reply", "expected"),
    [
        ('{"score": 4, "reason": "somewhat hard"}', (4.0, "somewhat hard")),
        ('```json\n{"score": 6.5}\n```', (6.5, "")),
        ("7", (7.0, "")),
        ("null", (None, "")),
        ('{"score": null, "reason": "off-topic"}', (None, "off-topic")),
        ("Score: 3", (3.0, "")),
    ],
)
def test_parse_reply(reply: str, expected: tuple[float | None, str]) -> None:
    assert parse_reply(reply) == expected


@pytest.mark.parametrize("reply", ['{"score": 14}', "no idea", '{"score": "high"}'])
def test_parse_reply_rejects_non_scores(reply: str) -> None:
    with pytest.raises(LLMError):
        parse_reply(reply)


def test_config_from_environment() -> None:
    config = LLMConfig.from_env(
        {
            "PHYSIO_LLM_URL": "http://127.0.0.1:8080/v1/",
            "PHYSIO_LLM_MODEL": "llama",
            "PHYSIO_LLM_API_KEY": "k",
            "PHYSIO_LLM_TIMEOUT": "3",
        }
    )
    assert config == LLMConfig("http://127.0.0.1:8080/v1/", "llama", "k", 3.0)
    assert config.endpoint == "http://127.0.0.1:8080/v1/chat/completions"
    with pytest.raises(PhysioError, match="needs PHYSIO_LLM_URL and PHYSIO_LLM_MODEL set"):
        LLMConfig.from_env({})
    with pytest.raises(PhysioError, match="must start with http"):
        LLMConfig.from_env({"PHYSIO_LLM_URL": "ftp://x", "PHYSIO_LLM_MODEL": "m"})


def test_cli_uses_the_llm_from_the_environment(
    fake_llm: FakeLLM, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    fake_llm.replies["Grim."] = '{"score": 8, "reason": "grim"}'
    monkeypatch.setenv("PHYSIO_LLM_URL", fake_llm.url)
    monkeypatch.setenv("PHYSIO_LLM_MODEL", "fake")
    monkeypatch.delenv("PHYSIO_LLM_API_KEY", raising=False)
    assert main(["pe", "Grim.", "Is it lunch?", "--interpreter", "llm", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out == [
        {
            "text": "Grim.",
            "score": 8.0,
            "evidence": ["llm fake: grim"],
            "source": "llm",
            "pain": "none",
            "body_part": None,
        },
        {
            "text": "Is it lunch?",
            "score": None,
            "evidence": [],
            "source": "llm",
            "pain": "none",
            "body_part": None,
        },
    ]


def test_cli_llm_without_configuration_is_a_user_error(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.delenv("PHYSIO_LLM_URL", raising=False)
    monkeypatch.delenv("PHYSIO_LLM_MODEL", raising=False)
    assert main(["pe", "fine", "--interpreter", "llm"]) == 1
    err = capsys.readouterr().err
    assert "needs PHYSIO_LLM_URL" in err and "Traceback" not in err


def test_the_pain_is_read_by_the_rules_whatever_the_model_says(fake_llm: FakeLLM) -> None:
    fake_llm.replies["Sharp pain in my elbow, a seven."] = '{"score": 7}'
    reader = LLMInterpreter(LLMConfig(fake_llm.url, "m"))
    reading = reader.interpret("Sharp pain in my elbow, a seven.")
    assert (reading.score, reading.pain, reading.body_part) == (7.0, "strong", "elbow")
    # An answer the model calls off-topic still reports its pain, for the safety rules.
    unread = reader.interpret("ooh my back")
    assert (unread.score, unread.pain, unread.body_part) == (None, "mentioned", "back")

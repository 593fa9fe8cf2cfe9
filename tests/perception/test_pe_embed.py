"""The wordllama backend: rules stay authoritative, off-topic still abstains, nothing goes
to the network, and without wordllama everything falls back to the rules alone.

Labels are set by hand from the Borg CR10 scale, not read from the code's output.
"""

from __future__ import annotations

import importlib.util
import socket
import subprocess
import sys

import pytest

from physio_dsl.errors import PhysioError
from physio_dsl.perception import embed, exertion
from physio_dsl.perception.exertion import interpret_exertion, make_interpreter
from physio_dsl.perception.offline import OfflineInterpreter

needs_wordllama = pytest.mark.skipif(not embed.available(), reason="wordllama not installed")


@pytest.fixture
def no_network(monkeypatch: pytest.MonkeyPatch) -> None:
    """Any attempt to open a connection fails the test."""

    def refuse(*args: object, **kwargs: object) -> None:
        raise AssertionError("the exertion interpreter tried to use the network")

    monkeypatch.setattr(socket.socket, "connect", refuse)
    monkeypatch.setattr(socket, "create_connection", refuse)


@pytest.fixture
def without_wordllama(monkeypatch: pytest.MonkeyPatch):
    """wordllama made unimportable, with every cache that may hold it cleared."""
    real = importlib.util.find_spec

    def find_spec(name: str, *args: object, **kwargs: object):
        if name == "wordllama" or name.startswith("wordllama."):
            return None
        return real(name, *args, **kwargs)

    monkeypatch.setattr(importlib.util, "find_spec", find_spec)
    monkeypatch.setitem(sys.modules, "wordllama", None)  # a plain import fails too
    for cached in (embed.encoder, embed.default_index, exertion._default_interpreter):
        cached.cache_clear()
    yield
    for cached in (embed.encoder, embed.default_index, exertion._default_interpreter):
        cached.cache_clear()


def test_fallback_to_rules_without_wordllama(without_wordllama: None) -> None:
    assert not embed.available()
    reader = make_interpreter("offline")
    assert isinstance(reader, OfflineInterpreter)
    assert interpret_exertion("That was very hard.").score == 7.0
    assert interpret_exertion("Where is my wife?").score is None
    with pytest.raises(PhysioError, match="wordllama is not installed"):
        make_interpreter("embed")


@needs_wordllama
def test_offline_is_embed_when_installed() -> None:
    assert make_interpreter("offline").name == "embed"
    assert make_interpreter("rules").name == "rules"


@needs_wordllama
@pytest.mark.parametrize(
    ("text", "label"),
    [
        ("I'd give it a three out of ten.", 3.0),  # a rating is the patient's own score
        ("Seven.", 7.0),
        ("Very hard.", 7.0),  # CR10 anchors
        ("Moderate, I'd say.", 3.0),
        ("Extremely strong, maximal.", 10.0),
        ("Somewhat hard.", 4.0),
    ],
)
def test_rules_stay_authoritative(text: str, label: float, no_network: None) -> None:
    assert make_interpreter("embed").interpret(text).score == label


@needs_wordllama
@pytest.mark.parametrize(
    "text",
    [
        "Could you open the window please?",
        "My grandson starts school next week.",
        "What's the name of this hospital?",
        "Is there any more of that orange squash?",
        "The telly in my room is broken.",
    ],
)
def test_off_topic_still_abstains(text: str, no_network: None) -> None:
    assert make_interpreter("embed").interpret(text).score is None


@needs_wordllama
def test_nothing_touches_the_network(no_network: None) -> None:
    for cached in (embed.encoder, embed.default_index):
        cached.cache_clear()
    reading = make_interpreter("embed").interpret("My arms are like lead after that.")
    assert reading.score is not None and 5.0 <= reading.score <= 8.0


@needs_wordllama
def test_leave_one_file_out_index_excludes_the_file() -> None:
    from physio_dsl.perception.examples import labelled_examples

    EXAMPLES = labelled_examples()
    full = embed.default_index()
    left = embed.default_index(frozenset({"pe_dev_g"}))
    n_g = sum(1 for source, label, _ in EXAMPLES if source == "pe_dev_g" and label is not None)
    assert len(full._labels) - len(left._labels) == n_g > 0


def test_examples_never_include_the_lead_s_held_out_set() -> None:
    from physio_dsl.perception.examples import labelled_examples

    assert "pe_heldout5" not in {source for source, _, _ in labelled_examples()}


def test_validate_does_not_import_the_embeddings() -> None:
    code = (
        "import sys\n"
        "from physio_dsl.cli import entry\n"
        "sys.argv = ['physio', 'validate', 'perception']\n"
        "try:\n    entry()\nexcept SystemExit:\n    pass\n"
        "bad = [m for m in ('wordllama', 'tokenizers', 'safetensors') if m in sys.modules]\n"
        "assert not bad, bad\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr


@needs_wordllama
@pytest.mark.parametrize(
    ("text", "pain", "part"),
    [
        # Several cues beside the pain: the score is averaged with the neighbours (asked
        # about the answer without its pain), the pain stays the rules'.
        ("it was tough and tiring and a twinge in the shoulder", "mentioned", "shoulder"),
        ("really hard and exhausting and my wrist is agony", "strong", "wrist"),
        ("hard work and i am knackered and my knee aches", "mentioned", "knee"),
    ],
)
def test_the_embedding_path_keeps_the_pain(
    text: str, pain: str, part: str, no_network: None
) -> None:
    reading = make_interpreter("embed").interpret(text)
    assert any(e.startswith("averaged with") for e in reading.evidence)  # the blended path
    assert (reading.pain, reading.body_part) == (pain, part)


def test_examples_never_include_the_transcript_and_pain_held_out_sets() -> None:
    from physio_dsl.perception.examples import SOURCES, labelled_examples

    held_out = {"pe_transcripts", "pain_answers"}
    assert not held_out & {source for source, _, _ in labelled_examples()}
    assert not any(name in str(s) for s in SOURCES for name in held_out)

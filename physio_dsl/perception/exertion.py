"""Perceived exertion from a spoken answer: a Borg CR10 score (0-10), or ``None``.

The robot asks "How did you find that exercise?" after each block. An interpreter turns the
answer into a score; ``None`` means the answer said nothing about exertion ("Where is my
wife?", microphone noise), so the robot should ask again. The default interpreter is the
offline one (rules, no network; with wordllama installed, the rules with a nearest-neighbour
reader over labelled answers behind them, still no network); an LLM one can be chosen
explicitly. Every optional backend has the rules behind it: when it breaks, the next one
reads the answer and the failure is reported once (:mod:`.fallback`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from functools import lru_cache

from ..errors import PhysioError
from .nbest import interpret_nbest
from .reading import ExertionInterpreter, ExertionReading

__all__ = [
    "INTERPRETERS",
    "ExertionInterpreter",
    "ExertionReading",
    "interpret_exertion",
    "make_interpreter",
]

INTERPRETERS: tuple[str, ...] = ("offline", "rules", "embed", "llm")


def make_interpreter(
    name: str = "offline", on_fallback: Callable[[str], None] | None = None
) -> ExertionInterpreter:
    """An interpreter by name, with the rules behind every optional backend.

    Args:
        name: ``offline`` (default: the embedding reader when wordllama is installed,
            falling back to the rules), ``rules`` (the rules alone), ``embed`` (the rules
            with the wordllama nearest-neighbour reader behind them; needs the
            ``perception`` extra) or ``llm`` (configured from env vars; falls back to
            ``offline``).
        on_fallback: called once with a sentence when a backend fails and the next one
            takes over (default: a warning on stderr). See :mod:`.fallback`.

    Raises:
        PhysioError: for an unknown name, ``embed`` without wordllama, or ``llm`` without
            ``PHYSIO_LLM_URL`` and ``PHYSIO_LLM_MODEL`` set.
    """
    from .embed import available
    from .fallback import Backend, FallbackInterpreter
    from .offline import OfflineInterpreter

    if name == "rules":
        return OfflineInterpreter()
    offline: list[Backend] = [("rules", OfflineInterpreter)]
    if available():
        offline.insert(0, ("embed", _embedding_reader))
    if name == "offline":
        if len(offline) == 1:
            return OfflineInterpreter()
        return FallbackInterpreter(offline, on_fallback).prepare()
    if name == "embed":
        if len(offline) == 1:
            raise PhysioError(
                "interpreter 'embed': wordllama is not installed (pip install "
                "'physio-dsl[perception]')"
            )
        return FallbackInterpreter(offline, on_fallback).prepare()
    if name == "llm":
        from .llm import LLMConfig, LLMInterpreter

        config = LLMConfig.from_env()
        return FallbackInterpreter(
            [("llm", lambda: LLMInterpreter(config)), *offline], on_fallback
        ).prepare()
    raise PhysioError(f"unknown exertion interpreter '{name}' (one of: {', '.join(INTERPRETERS)})")


def _embedding_reader() -> ExertionInterpreter:
    """The rules with the embedding reader behind them, its index built now (so a broken
    tokenizer or weight file fails here, not on an answer)."""
    from .embed import default_index
    from .hybrid import HybridInterpreter

    default_index()
    return HybridInterpreter()


@lru_cache(maxsize=1)
def _default_interpreter() -> ExertionInterpreter:
    return make_interpreter("offline")


def interpret_exertion(
    text: str,
    interpreter: ExertionInterpreter | str | None = None,
    *,
    alternatives: Sequence[tuple[str, float | None]] = (),
    confidence: float | None = None,
) -> ExertionReading:
    """Read a Borg CR10 score from a patient's answer.

    Args:
        text: What the patient said (a speech-recognition transcript).
        interpreter: An interpreter object, a name (``offline``, ``rules``, ``embed``,
            ``llm``), or ``None`` for the offline one (embeddings behind the rules when
            wordllama is installed).
        alternatives: The recogniser's other hypotheses (n-best, best first), each with
            its confidence or ``None``: then every hypothesis is read and the reading most
            of them agree on wins (:mod:`.nbest`).
        confidence: The recogniser's confidence in ``text``, used with ``alternatives``.

    Returns:
        The score and the cues it came from; ``score`` is ``None`` for an off-topic answer.
        ``pain`` and ``body_part`` say what pain the answer reports, apart from the score.

    Example:
        >>> interpret_exertion("That was a little difficult.").score
        4.0
    """
    if interpreter is None:
        interpreter = _default_interpreter()
    elif isinstance(interpreter, str):
        interpreter = make_interpreter(interpreter)
    if alternatives:
        return interpret_nbest([(text, confidence), *alternatives], interpreter)
    reading = interpreter.interpret(text)
    if reading.source:
        return reading
    return dataclasses.replace(reading, source=interpreter.name)

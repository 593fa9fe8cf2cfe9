"""Perceived exertion from a spoken answer: a Borg CR10 score (0-10), or ``None``.

The robot asks "How did you find that exercise?" after each block. An interpreter turns the
answer into a score; ``None`` means the answer said nothing about exertion ("Where is my
wife?", microphone noise), so the robot should ask again. The default interpreter is the
offline one (rules, no network; with wordllama installed, the rules with a nearest-neighbour
reader over labelled answers behind them, still no network); an LLM one can be chosen
explicitly.
"""

from __future__ import annotations

from functools import lru_cache

from ..errors import PhysioError
from .reading import ExertionInterpreter, ExertionReading

__all__ = [
    "INTERPRETERS",
    "ExertionInterpreter",
    "ExertionReading",
    "interpret_exertion",
    "make_interpreter",
]

INTERPRETERS: tuple[str, ...] = ("offline", "rules", "embed", "llm")


def make_interpreter(name: str = "offline") -> ExertionInterpreter:
    """An interpreter by name.

    Args:
        name: ``offline`` (default: ``embed`` when wordllama is installed, else ``rules``),
            ``rules`` (the rules alone), ``embed`` (the rules with the wordllama
            nearest-neighbour reader behind them; needs the ``perception`` extra) or ``llm``
            (configured from env vars).

    Raises:
        PhysioError: for an unknown name, ``embed`` without wordllama, or ``llm`` without
            ``PHYSIO_LLM_URL`` and ``PHYSIO_LLM_MODEL`` set.
    """
    if name == "offline":
        from .embed import available

        name = "embed" if available() else "rules"
    if name == "embed":
        from .embed import EmbeddingUnavailable, encoder
        from .hybrid import HybridInterpreter

        try:
            encoder()  # loaded once now: a missing file fails here, not mid-session
        except EmbeddingUnavailable as exc:
            raise PhysioError(f"interpreter 'embed': {exc}") from None
        return HybridInterpreter()
    if name == "rules":
        from .offline import OfflineInterpreter

        return OfflineInterpreter()
    if name == "llm":
        from .llm import LLMConfig, LLMInterpreter

        return LLMInterpreter(LLMConfig.from_env())
    raise PhysioError(f"unknown exertion interpreter '{name}' (one of: {', '.join(INTERPRETERS)})")


@lru_cache(maxsize=1)
def _default_interpreter() -> ExertionInterpreter:
    return make_interpreter("offline")


def interpret_exertion(
    text: str, interpreter: ExertionInterpreter | str | None = None
) -> ExertionReading:
    """Read a Borg CR10 score from a patient's answer.

    Args:
        text: What the patient said (a speech-recognition transcript).
        interpreter: An interpreter object, a name (``offline``, ``rules``, ``embed``,
            ``llm``), or ``None`` for the offline one (embeddings behind the rules when
            wordllama is installed).

    Returns:
        The score and the cues it came from; ``score`` is ``None`` for an off-topic answer.

    Example:
        >>> interpret_exertion("That was a little difficult.").score
        4.0
    """
    if interpreter is None:
        interpreter = _default_interpreter()
    elif isinstance(interpreter, str):
        interpreter = make_interpreter(interpreter)
    return interpreter.interpret(text)

"""Interpreters in order of preference: when one fails, the next reads the answer.

The optional backends (the wordllama embedding, an LLM endpoint) can break at run time: a
library upgrade that changed its API, a file missing from a wheel, an endpoint that is
down. A live session must not stop on that with a patient in the room. A
:class:`FallbackInterpreter` holds a chain such as ``embed → rules`` or ``llm → embed →
rules``; the first interpreter that can be built and reads an answer without raising gives
the reading. One that fails is dropped for the rest of the process and the failure is
reported once, through ``on_fallback`` (the CLI says it on stderr, the live session also
writes it to its log). Every reading names the interpreter that produced it
(:attr:`~.reading.ExertionReading.source`). The last interpreter in the chain (the rules,
which need nothing optional) is not guarded: its errors are bugs and propagate.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence

from ..errors import PhysioError, warn
from .reading import ExertionInterpreter, ExertionReading

__all__ = ["Backend", "FallbackInterpreter"]

Backend = tuple[str, Callable[[], ExertionInterpreter]]
"""An interpreter's name and how to build it (called once, when it is first needed)."""


class FallbackInterpreter:
    """The first interpreter of a chain that works (see the module doc)."""

    def __init__(
        self,
        chain: Sequence[Backend],
        on_fallback: Callable[[str], None] | None = None,
    ) -> None:
        if not chain:
            raise ValueError("a fallback chain needs at least one interpreter")
        self._chain = list(chain)
        self._built: dict[int, ExertionInterpreter] = {}
        self._at = 0
        self.on_fallback = on_fallback or warn
        self.failures: list[str] = []
        """Every fallback so far, in the words given to ``on_fallback``."""

    @property
    def name(self) -> str:
        """The interpreter that reads answers now."""
        return self._chain[self._at][0]

    @property
    def chain(self) -> tuple[str, ...]:
        """The names still in use, first to last."""
        return tuple(name for name, _ in self._chain[self._at :])

    def prepare(self) -> FallbackInterpreter:
        """Build the first interpreter that can be built now, so that a broken backend is
        found (and reported) before the first answer rather than during it."""
        while self._at not in self._built:
            name, build = self._chain[self._at]
            try:
                self._built[self._at] = build()
            except Exception as exc:
                if self._at == len(self._chain) - 1:
                    raise
                self._drop(name, exc)
        return self

    def interpret(self, text: str) -> ExertionReading:
        """Read ``text`` with the first interpreter that works."""
        while True:
            name, build = self._chain[self._at]
            last = self._at == len(self._chain) - 1
            try:
                interpreter = self._built.get(self._at)
                if interpreter is None:
                    interpreter = self._built[self._at] = build()
                reading = interpreter.interpret(text)
            except Exception as exc:  # an optional backend broke: the next one reads it
                if last:
                    raise
                self._drop(name, exc)
                continue
            return dataclasses.replace(reading, source=name)

    def _drop(self, name: str, exc: Exception) -> None:
        self._at += 1
        detail = str(exc).strip()
        if isinstance(exc, PhysioError):  # already a sentence for people
            why = detail
        else:  # a library's own error: its type says most
            why = f"{type(exc).__name__}: {detail}" if detail else type(exc).__name__
        message = (
            f"the '{name}' exertion interpreter failed ({why}); answers are read by "
            f"'{self.name}' from now on"
        )
        self.failures.append(message)
        self.on_fallback(message)

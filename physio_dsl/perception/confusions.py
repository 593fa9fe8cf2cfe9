"""What a speech recogniser writes for the words of a CR10 answer, read from package data.

``data/confusions.yaml`` lists, from how the words sound, the forms a recogniser writes for
the number words ("four": for, fore, pour) and for the scale's own words ("moderate": mod
rate, mother rate; "hard": heart, hired). It is read on first use (:func:`confusions`),
validated by :class:`ConfusionsFile` (with the lexicon's phrase rules) and kept for the
rest of the process. Where a form is read as the word meant is decided by the readers:
numbers by :mod:`.numbers` (rating positions only), words by :mod:`.speech`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    ValidationInfo,
    field_validator,
    model_validator,
)

from ._data import data_file, read_data_model
from .lexicon import Phrase, PhraseKey, line_of, listed_once

__all__ = ["Confusions", "ConfusionsFile", "confusions", "load_confusions"]

NumberWord = Literal[
    "zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten"
]
NUMBER_VALUES: dict[str, float] = {
    w: float(v)
    for v, w in enumerate(
        ("zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten")
    )
}


class ConfusionsFile(BaseModel):
    """The shape of ``confusions.yaml``: misheard number words and misheard scale words."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    numbers: dict[NumberWord, list[Phrase]]
    """Per number word, the single words a recogniser writes for it."""
    everyday: list[Phrase]
    """Forms of ``numbers`` that are everyday words: read only after a word asking for a
    number, or alone after a hedge."""
    common: list[Phrase]
    """Forms of ``numbers`` in every sentence ("then"): read only after "a"/"an" or before a
    scale."""
    before_scale: list[Phrase] = []
    """Forms of ``numbers`` that are words of the scale ("fine"): read only before a
    scale."""
    words: dict[PhraseKey, Phrase]
    """Misheard forms of the scale's words and the words meant ("heart": "hard")."""
    everyday_words: list[Phrase]
    """Forms of ``words`` that are everyday words: read only at the end of a clause."""

    @field_validator("everyday", "common", "before_scale", "everyday_words")
    @classmethod
    def _once_each(cls, forms: list[str], info: ValidationInfo) -> list[str]:
        return listed_once(forms, info)

    @model_validator(mode="after")
    def _each_form_once(self, info: ValidationInfo) -> ConfusionsFile:
        heard: dict[str, str] = {}
        for number, forms in self.numbers.items():
            for i, form in enumerate(forms):
                where = f"numbers: {number} item {i + 1}{line_of(info, ('numbers', number, i))}"
                if " " in form:
                    raise ValueError(f"{where}: '{form}' is more than one word")
                if form in NUMBER_VALUES:
                    raise ValueError(f"{where}: '{form}' is a number word, not a mishearing")
                if form in heard:
                    raise ValueError(f"{where}: '{form}' is also listed under {heard[form]}")
                heard[form] = f"numbers: {number}"
        for form, meant in self.words.items():
            if form in heard:
                raise ValueError(
                    f"words: '{form}'{line_of(info, ('words', form))} is also listed under "
                    f"{heard[form]}"
                )
            if form == meant:
                raise ValueError(f"words: '{form}'{line_of(info, ('words', form))} means itself")
        for name, forms, known in (
            ("everyday", self.everyday, heard),
            ("common", self.common, heard),
            ("before_scale", self.before_scale, heard),
            ("everyday_words", self.everyday_words, self.words),
        ):
            for i, form in enumerate(forms):
                if form not in known:
                    listed = "numbers" if name != "everyday_words" else "words"
                    raise ValueError(
                        f"{name} item {i + 1} '{form}'{line_of(info, (name, i))} is not a form "
                        f"listed under {listed}"
                    )
        for one, other in (
            ("everyday", "common"),
            ("everyday", "before_scale"),
            ("common", "before_scale"),
        ):
            both = set(getattr(self, one)) & set(getattr(self, other))
            if both:
                raise ValueError(f"'{sorted(both)[0]}' is in both {one} and {other}: keep one")
        return self


@dataclass(frozen=True)
class Confusions:
    """The validated confusions as the readers use them."""

    numbers: dict[str, float]
    """Heard form -> the number meant."""
    everyday: frozenset[str]
    common: frozenset[str]
    before_scale: frozenset[str]
    words: dict[tuple[str, ...], tuple[str, ...]]
    """Heard tokens -> the tokens meant."""
    everyday_words: frozenset[tuple[str, ...]]

    @classmethod
    def from_file(cls, data: ConfusionsFile) -> Confusions:
        """The lookup tables of a validated file."""
        return cls(
            numbers={f: NUMBER_VALUES[n] for n, forms in data.numbers.items() for f in forms},
            everyday=frozenset(data.everyday),
            common=frozenset(data.common),
            before_scale=frozenset(data.before_scale),
            words={tuple(k.split()): tuple(v.split()) for k, v in data.words.items()},
            everyday_words=frozenset(tuple(w.split()) for w in data.everyday_words),
        )


def load_confusions(path: Path | str) -> Confusions:
    """Read and validate a confusions YAML file.

    Raises:
        InvalidDocument: naming the file, the line and the form of each problem (a form
            listed twice, a form that is itself a number word, an unknown field).
    """
    return Confusions.from_file(read_data_model(path, ConfusionsFile))


@lru_cache(maxsize=1)
def confusions() -> Confusions:
    """The shipped confusions (``data/confusions.yaml``), read and validated once."""
    with resources.as_file(data_file("confusions.yaml")) as path:
        return load_confusions(path)

"""The exertion lexicon: phrases with a Borg CR10 value and a kind, read from package data.

The vocabulary is data, not code: ``data/lexicon.yaml`` (shipped with the package) holds
the cues grouped by kind (``effort``, ``neutral``, ``pain``, ``fatigue``, ``need``) as
phrase -> CR10 value, and the word sets that modify a cue or tie it to the exercise. It is
read on first use (:func:`lexicon`), validated by :class:`LexiconFile` and kept for the
rest of the process; importing the package reads nothing.

Values follow the CR10 anchors: nothing at all 0, very very light 0.5, very light 1,
light 2, moderate 3, somewhat hard 4, hard 5, very hard 7, maximal 10. A bare word has its
plain value ("hard" 5); modifiers ("very", "a bit") and negation move it (see
:mod:`physio_dsl.perception.offline`). Phrases are written as the tokenizer sees them:
contractions expanded ("can't" -> "can not"), lower case. A phrase stands once in the
file: the loader rejects a phrase listed twice, so no entry can silently override another.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    ValidationInfo,
    field_validator,
    model_validator,
)

from ..schema.borg import BORG_MAX, BORG_MIN
from ._data import data_file, read_data_model

__all__ = [
    "Lexicon",
    "LexiconFile",
    "Phrase",
    "PhraseKey",
    "lexicon",
    "line_of",
    "listed_once",
    "load_lexicon",
]

Kind = Literal["effort", "neutral", "pain", "fatigue", "need"]

_PHRASE = re.compile(r"[a-z0-9]+(?: [a-z0-9]+)*")


_HOW = (
    "write a phrase as the reader sees it: lower case, words separated by one space, "
    "contractions expanded ('can not', 'i am'), no punctuation"
)


def _text(value: Any) -> str:
    if not isinstance(value, str):
        # An unquoted no / yes / on / off is true or false to YAML, 10 a number.
        raise ValueError(f"YAML reads this as {value!r}, not as text: put it in quotes")
    return value


def _phrase(value: Any) -> str:
    """A list item: a phrase as the tokenizer writes it (the message names it)."""
    if not _PHRASE.fullmatch(_text(value)):
        raise ValueError(f"{value!r}: {_HOW}")
    return str(value)


def _phrase_key(value: Any) -> str:
    """A mapping key: a phrase as the tokenizer writes it (the problem names the key)."""
    if not _PHRASE.fullmatch(_text(value)):
        raise ValueError(_HOW)
    return str(value)


Phrase = Annotated[str, BeforeValidator(_phrase)]
PhraseKey = Annotated[str, BeforeValidator(_phrase_key)]
Score = Annotated[float, Field(ge=BORG_MIN, le=BORG_MAX)]


def line_of(info: ValidationInfo, loc: tuple[str | int, ...]) -> str:
    """', line N' for ``loc`` when the validation context carries the source document."""
    doc = (info.context or {}).get("doc")
    if doc is None:
        return ""
    return f", line {doc.position(loc, at_key=True)[0]}"


def listed_once(items: list[str], info: ValidationInfo) -> list[str]:
    """``items`` (the list field being validated), or a ValueError naming the first item
    listed twice, both places and their lines."""
    first: dict[str, int] = {}
    name = str(info.field_name)
    for i, item in enumerate(items):
        if item in first:
            raise ValueError(
                f"'{item}' is listed twice in {name} (item {first[item] + 1}"
                f"{line_of(info, (name, first[item]))}; item {i + 1}{line_of(info, (name, i))})"
                ": keep one"
            )
        first[item] = i
    return items


class LexiconFile(BaseModel):
    """The shape of ``lexicon.yaml``: the cues by kind, then the word sets the rules use."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    cues: dict[Kind, dict[PhraseKey, Score]]
    """Per kind, each phrase's plain Borg CR10 value (0-10)."""
    hedges: list[Phrase]
    """Phrases that carry no exertion although they contain a cue ("hard to say")."""
    intensifiers: dict[PhraseKey, Annotated[float, Field(ge=0.0)]]
    """Words before a cue that move it away from moderate, in steps ("very" 1)."""
    attenuators: list[Phrase]
    """Words that soften a cue towards moderate ("a bit tired" 4)."""
    negators: list[Phrase]
    """Words that turn a cue round ("not hard" 2)."""
    mild_negation: list[Phrase]
    """After a negator, these make it mild ("not too bad" 3, not 2)."""
    fatigue_weak: list[Phrase]
    """With one in the clause, "weak" is the patient's fatigue (5), not the CR10 anchor (2)."""
    body_parts: list[Phrase]
    """Body parts: a complaint about one is about the patient."""
    comparative_after: list[Phrase]
    """After a cue, these make it a comparison ("harder than last week")."""
    off_topic_words: list[Phrase]
    """Things that are not the exercise (the weather, the grandson, the match)."""
    exercise_words: list[Phrase]
    """Words that tie an answer to the exercise (set, reps, stretch)."""
    exertion_verbs: list[Phrase]
    """Verbs after "hard to" / "easy to" that keep it about effort ("hard to lift")."""
    spoken_forms: dict[PhraseKey, str]
    """Spoken and texted forms and the words they stand for ("outta": "out of")."""
    strong_pain: list[Phrase]
    """Pain cues that are strong pain by themselves ("sharp pain", "agony", "killing me"):
    read as ``strong`` whatever their modifiers (see :mod:`.pain`)."""
    pain_sensations: list[Phrase]
    """Cues of another kind that report pain when said of a body part ("my shoulder is
    burning", "my hip is stiff"): mentioned pain, the exertion read as before."""
    function_words: list[Phrase]
    """Small words inside phrases: known, never corrected, never a correction."""
    known_words: list[Phrase]
    """Everyday words the English word lists lack: known, never corrected."""

    @field_validator(
        "hedges",
        "attenuators",
        "negators",
        "mild_negation",
        "fatigue_weak",
        "body_parts",
        "comparative_after",
        "off_topic_words",
        "exercise_words",
        "exertion_verbs",
        "function_words",
        "known_words",
        "strong_pain",
        "pain_sensations",
    )
    @classmethod
    def _once_each(cls, words: list[str], info: ValidationInfo) -> list[str]:
        return listed_once(words, info)

    @model_validator(mode="after")
    def _one_kind_per_phrase(self, info: ValidationInfo) -> LexiconFile:
        where: dict[str, tuple[str, float]] = {}
        for kind, phrases in self.cues.items():
            for phrase, value in phrases.items():
                if phrase in where:
                    other, was = where[phrase]
                    raise ValueError(
                        f"'{phrase}' is listed twice: under {other} ({was:g}"
                        f"{line_of(info, ('cues', other, phrase))}) and under {kind} ({value:g}"
                        f"{line_of(info, ('cues', kind, phrase))}); keep the one you mean"
                    )
                where[phrase] = (kind, value)
        for i, phrase in enumerate(self.strong_pain):
            if where.get(phrase, ("", 0.0))[0] != "pain":
                raise ValueError(
                    f"strong_pain item {i + 1} '{phrase}'{line_of(info, ('strong_pain', i))} "
                    "is not a pain cue: list it under cues: pain first"
                )
        for i, phrase in enumerate(self.pain_sensations):
            if phrase not in where:
                raise ValueError(
                    f"pain_sensations item {i + 1} '{phrase}'"
                    f"{line_of(info, ('pain_sensations', i))} is not a cue: list it under cues"
                )
        for i, hedge in enumerate(self.hedges):
            if hedge in where:
                cue_kind, value = where[hedge]
                raise ValueError(
                    f"'{hedge}' is both a hedge (item {i + 1}{line_of(info, ('hedges', i))}) and "
                    f"a {cue_kind} cue ({value:g}{line_of(info, ('cues', cue_kind, hedge))}): "
                    "keep one"
                )
        return self


@dataclass(frozen=True)
class Lexicon:
    """The validated lexicon as the rules read it: plain dicts and sets, fast to look up."""

    cues: dict[str, tuple[float, str]]
    """Phrase -> (CR10 value, kind)."""
    hedges: frozenset[str]
    intensifiers: dict[str, float]
    attenuators: frozenset[str]
    negators: frozenset[str]
    mild_negation: frozenset[str]
    fatigue_weak: frozenset[str]
    body_parts: frozenset[str]
    comparative_after: frozenset[str]
    off_topic_words: frozenset[str]
    exercise_words: frozenset[str]
    exertion_verbs: frozenset[str]
    spoken_forms: dict[str, tuple[str, ...]]
    """Form -> the tokens it stands for (none: the form is dropped)."""
    strong_pain: frozenset[str]
    pain_sensations: frozenset[str]
    function_words: frozenset[str]
    known_words: frozenset[str]
    max_phrase: int
    """Words in the longest cue or hedge: how far the phrase matcher looks ahead."""

    @classmethod
    def from_file(cls, data: LexiconFile) -> Lexicon:
        """The lookup tables of a validated file."""
        cues: dict[str, tuple[float, str]] = {
            p: (v, kind) for kind, phrases in data.cues.items() for p, v in phrases.items()
        }
        return cls(
            cues=cues,
            hedges=frozenset(data.hedges),
            intensifiers=dict(data.intensifiers),
            attenuators=frozenset(data.attenuators),
            negators=frozenset(data.negators),
            mild_negation=frozenset(data.mild_negation),
            fatigue_weak=frozenset(data.fatigue_weak),
            body_parts=frozenset(data.body_parts),
            comparative_after=frozenset(data.comparative_after),
            off_topic_words=frozenset(data.off_topic_words),
            exercise_words=frozenset(data.exercise_words),
            exertion_verbs=frozenset(data.exertion_verbs),
            spoken_forms={k: tuple(v.split()) for k, v in data.spoken_forms.items()},
            strong_pain=frozenset(data.strong_pain),
            pain_sensations=frozenset(data.pain_sensations),
            function_words=frozenset(data.function_words),
            known_words=frozenset(data.known_words),
            max_phrase=max(len(p.split()) for p in (*cues, *data.hedges)),
        )


def load_lexicon(path: Path | str) -> Lexicon:
    """Read and validate a lexicon YAML file.

    Raises:
        InvalidDocument: naming the file, the line and the phrase of each problem (a phrase
            listed twice, a score outside 0-10, a phrase the reader could never see).
    """
    return Lexicon.from_file(read_data_model(path, LexiconFile))


@lru_cache(maxsize=1)
def lexicon() -> Lexicon:
    """The shipped lexicon (``data/lexicon.yaml``), read and validated once per process."""
    with resources.as_file(data_file("lexicon.yaml")) as path:
        return load_lexicon(path)

"""Shared vocabulary and the strict base model every YAML document kind builds on."""

import sys
from collections.abc import Iterable, Sequence
from typing import Annotated, Any, Literal

from pydantic import AfterValidator, BaseModel, ConfigDict, Field

from .borg import BORG_MAX, BORG_MIN
from .field_help import Docstrings, module_docstrings

__all__ = [
    "BorgScore",
    "EXERCISES",
    "MODES",
    "TOLERANCES",
    "PAPER_PATTERNS",
    "ExerciseId",
    "ModeId",
    "ToleranceId",
    "LibraryDocument",
    "MAX_REPS",
    "RunDocument",
    "Slug",
    "StrictModel",
    "closest_hint",
    "repeated",
    "unique_by",
]

# Order matters: these tuples define the integer codes the compiler hands to the kernels.
# EXERCISES are the paper's three, whose codes never change; a plan's other exercises (ids
# from the exercise catalogues, schema/perception.py) take the next codes
# (ExercisePlan.exercise_codes).
EXERCISES: tuple[str, ...] = ("abduction", "flexion", "rotation")
MODES: tuple[str, ...] = ("assistive", "active", "resistive")
TOLERANCES: tuple[str, ...] = ("low", "average", "high")
PAPER_PATTERNS: tuple[str, ...] = (
    "struggling_day",
    "drastic_decline",
    "slow_decline",
    "linear",
    "good_day",
    "linear_increase",
)

# Most reps a set may be instructed: a plan's goals and every limit on a set's reps.
MAX_REPS = 100

# A perceived exertion on the Borg CR10 scale (borg.py): every PE a document declares.
BorgScore = Annotated[float, Field(ge=BORG_MIN, le=BORG_MAX)]
ModeId = Literal["assistive", "active", "resistive"]
ToleranceId = Literal["low", "average", "high"]
Slug = Annotated[
    str,
    Field(
        pattern=r"^[a-z][a-z0-9_]*$",
        max_length=64,
        description="Lower-case identifier: letters, digits and underscores, from a letter.",
    ),
]
# An exercise by its id in an exercise catalogue. Any text here: the loader checks that a
# catalogue the plan can see declares it (loader/exercises.py), and suggests the closest.
ExerciseId = Annotated[
    str,
    Field(
        min_length=1,
        max_length=64,
        examples=list(EXERCISES),
        description="An exercise id from an exercise catalogue the plan can see.",
    ),
]


def repeated(names: Iterable[str | None]) -> list[str]:
    """The names that occur more than once, sorted (``None`` is no name and never counts)."""
    seen: set[str] = set()
    again: set[str] = set()
    for name in names:
        if name is not None:
            (again if name in seen else seen).add(name)
    return sorted(again)


def closest_hint(
    written: str, known: Sequence[str], cutoff: float = 0.6, likely: Sequence[str] = ()
) -> str:
    """``"; did you mean 'X'?"`` naming the first of ``likely``, or else the name in ``known``
    spelt most like ``written`` (difflib's ratio at least ``cutoff``); "" when none is."""
    import difflib  # only for a mistake: checking good files never loads it

    close = list(likely) or difflib.get_close_matches(written, known, n=1, cutoff=cutoff)
    return f"; did you mean '{close[0]}'?" if close else ""


def unique_by(attr: str, message: str) -> AfterValidator:
    """Validator of a list field whose items must differ in ``attr`` (``""``: the items
    themselves, names): the error is ``message`` and the repeated values
    (``Annotated[list[X], unique_by(...)]``)."""

    def check(items: list[Any]) -> list[Any]:
        dupes = repeated(getattr(item, attr) if attr else item for item in items)
        if dupes:
            raise ValueError(f"{message}, repeated: {', '.join(dupes)}")
        return items

    return AfterValidator(check)


# module name -> class qualname -> field name -> docstring; each module's read once.
_DOCSTRINGS: dict[str, Docstrings] = {}


def attribute_docstrings(cls: type) -> dict[str, str]:
    """The string literal under each annotated attribute in ``cls``'s own body.

    What pydantic's ``use_attribute_docstrings`` reads, but once per module, and from
    ``field_help.json`` while the module's source is the one it was written from (see
    :mod:`.field_help`), instead of a source lookup and tokenisation per class, which made
    importing the schema slow.
    """
    module = cls.__module__
    if module not in _DOCSTRINGS:
        path = getattr(sys.modules.get(module), "__file__", None)
        found = module_docstrings(module, path) if path and path.endswith(".py") else {}
        _DOCSTRINGS[module] = found
    return _DOCSTRINGS[module].get(cls.__qualname__, {})


class StrictModel(BaseModel):
    """Base of every schema model: unknown keys are errors (named with the allowed ones by
    :mod:`.unknown_fields`), docstrings become field help.

    Validators are built on first use (``defer_build``), so importing the schema costs
    little and ``physio validate`` builds only the document kinds it meets. An empty default
    is ``default_factory=lambda: []``, not ``list``: pydantic reads each factory's signature,
    and a builtin's is text, which inspect parses with tokenize's patterns (3 ms to compile).
    """

    model_config = ConfigDict(
        extra="forbid",
        frozen=True,
        populate_by_name=True,
        defer_build=True,
    )

    @classmethod
    def __pydantic_init_subclass__(cls, **kwargs: Any) -> None:
        # Field help from attribute docstrings, set before the (deferred) schema is built.
        super().__pydantic_init_subclass__(**kwargs)
        docs = attribute_docstrings(cls)
        for name, info in cls.__pydantic_fields__.items():
            if info.description is None and name in docs:
                info.description = docs[name]


# The header every document kind shares, declared once: ``kind`` first (each kind narrows
# it to its own literal and keeps its place), then the identifier, title and description.


class RunDocument(StrictModel):
    """A document run by name into a report folder of its own: a plan or a course."""

    kind: str
    """Document type."""
    name: Slug
    """Identifier of the document; names its report folder."""
    title: str = Field(default="", max_length=200)
    """Human-readable title."""
    description: str = Field(default="", max_length=4000)
    """Who it is for and why, in plain words."""


class LibraryDocument(StrictModel):
    """A document found by id in the library folders: a patient profile, a daily pattern
    or an exercise catalogue."""

    kind: str
    """Document type."""
    id: Slug
    """Identifier used on the command line and in reports, e.g. ``low_performer``."""
    title: str = Field(default="", max_length=200)
    """Human-readable name shown in reports and the TUI."""
    description: str = Field(default="", max_length=2000)
    """Who or what it describes, in plain words."""

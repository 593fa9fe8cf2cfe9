"""Exercises named by id, looked up in the exercise catalogues a plan can see.

A plan's ``blocks`` name exercises by id. They are looked up as patients are (see
:mod:`.library`): in the ``exercise_catalogue`` files of the plan's ``evaluate.library``
folder (and its ``exercises/`` subfolder) when it names one, otherwise of an ``exercises/``
folder in the plan's folder or above it (up to the repository root); and then, unlike
patients, always in the catalogue shipped with this package (``perception/exercises.yaml``:
the SPAR study's seven), so that every plan can name the paper's exercises. The first
catalogue declaring an id wins: a clinic's own catalogue can reword a shipped exercise.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import NamedTuple

from ..errors import InvalidDocument, Problem
from ..schema.common import closest_hint
from ..schema.perception import ExerciseCatalogue, ExerciseSensing
from .documents import display_path, validate_source
from .library import documents_of_kind
from .shipped import PACKAGE_PARENT
from .snapshot import remembered
from .yaml_source import SourceDoc, read_yaml

__all__ = [
    "CATALOGUE_KIND",
    "EXERCISES_FOLDER",
    "SHIPPED_CATALOGUE",
    "DeclaredExercise",
    "ExerciseIndex",
    "catalogue_files",
    "plan_ready",
]

CATALOGUE_KIND = "exercise_catalogue"
EXERCISES_FOLDER = "exercises"
# The catalogue ships inside the package (a wheel has no perception/ folder); a checkout's
# perception/exercises.yaml is a link to it, and names it as clinicians know it.
_IN_PACKAGE = Path(__file__).resolve().parents[1] / "data" / "exercises.yaml"
_IN_CHECKOUT = PACKAGE_PARENT / "perception" / "exercises.yaml"
SHIPPED_CATALOGUE = _IN_CHECKOUT if _IN_CHECKOUT.is_file() else _IN_PACKAGE

# Digest of a catalogue file's bytes -> its validated model (or its problems): every plan
# of a folder reads the same catalogues, and ``physio validate`` reads many plans.
_VALIDATED: dict[bytes, ExerciseCatalogue | InvalidDocument] = {}


class DeclaredExercise(NamedTuple):
    """One exercise as a catalogue declares it, and where."""

    id: str
    entry: ExerciseSensing
    catalogue: str  # the catalogue's id
    path: Path  # the catalogue file


def _folders(plan_dir: Path, library: Path | None) -> list[Path]:
    """The folders whose catalogues a plan sees, before the shipped one (module doc)."""
    if library is not None:
        return [library / EXERCISES_FOLDER, library]
    # library.default_libraries' search, exercises/ for patients/: the nearest one found.
    start = plan_dir.resolve()
    for folder in (start, *start.parents):
        candidate = folder / EXERCISES_FOLDER
        if candidate.is_dir():
            return [candidate.resolve()]
        if (folder / ".git").exists():
            break
    return []


def catalogue_files(plan_dir: Path, library: Path | None) -> list[Path]:
    """Every exercise catalogue file a plan in ``plan_dir`` sees, first wins (module doc);
    ``library``: the plan's ``evaluate.library`` folder, when it names one."""
    key = ("catalogue_files", plan_dir, library)
    return list(remembered(key, lambda: _catalogue_files(plan_dir, library)))


def _catalogue_files(plan_dir: Path, library: Path | None) -> list[Path]:
    found = [
        path.resolve() for path, _ in documents_of_kind(_folders(plan_dir, library), CATALOGUE_KIND)
    ]
    if SHIPPED_CATALOGUE.is_file() and SHIPPED_CATALOGUE.resolve() not in found:
        found.append(SHIPPED_CATALOGUE.resolve())
    return found


def _validated(path: Path) -> ExerciseCatalogue:
    """The catalogue in ``path``, validated once per content.

    Raises:
        InvalidDocument: its positioned problems.
    """
    doc: SourceDoc = read_yaml(path, display_path(path))
    known = _VALIDATED.get(doc.digest)
    if known is None:
        try:
            model = validate_source(doc, CATALOGUE_KIND)
            assert isinstance(model, ExerciseCatalogue)
            known = model
        except InvalidDocument as exc:
            known = exc
        _VALIDATED[doc.digest] = known
    if isinstance(known, InvalidDocument):
        raise known
    return known


class ExerciseIndex:
    """The exercises declared in a list of catalogue files, by id (first file wins)."""

    def __init__(self, files: Sequence[Path]) -> None:
        self.files = list(files)
        self.problems: list[tuple[Path, list[Problem]]] = []
        self._by_id: dict[str, DeclaredExercise] = {}
        for path in self.files:
            try:
                catalogue = _validated(path)
            except InvalidDocument as exc:
                self.problems.append((path, exc.problems))
                continue
            for exercise_id, entry in catalogue.exercises.items():
                self._by_id.setdefault(
                    exercise_id, DeclaredExercise(exercise_id, entry, catalogue.id, path)
                )

    def find(self, exercise_id: str) -> DeclaredExercise | None:
        """The exercise ``exercise_id``, or None."""
        return self._by_id.get(exercise_id)

    def known(self) -> list[str]:
        """The ids a plan can name, sorted."""
        return sorted(self._by_id)

    def unknown_message(self, exercise_id: str) -> str:
        """Why ``exercise_id`` is not an exercise here, with the closest known id."""
        known = self.known()
        same = [k for k in known if k == exercise_id.strip().lower()]
        # Ids share endings (_rotation, _row), so be strict, as for patient ids.
        hint = closest_hint(exercise_id, known, 0.75, likely=same)
        where = ", ".join(display_path(p) for p in self.files) or "none found"
        return (
            f"unknown exercise {exercise_id!r}{hint} (known: {', '.join(known)}, from {where}; "
            "a new one is declared in an exercise catalogue, see docs/exercises.md)"
        )


def plan_ready(declared: DeclaredExercise) -> str | None:
    """What an exercise's entry lacks for a plan to name it (words and picture), or None."""
    entry = declared.entry
    fields = (("demonstration", entry.demonstration), ("animation", entry.animation))
    missing = [name for name, value in fields if not value]
    if not missing:
        return None
    return (
        f"exercise '{declared.id}' (catalogue '{declared.catalogue}', "
        f"{display_path(declared.path)}) has no {' and no '.join(missing)}: the robot "
        f"cannot demonstrate it; add {'them' if len(missing) > 1 else 'it'} to its entry"
    )

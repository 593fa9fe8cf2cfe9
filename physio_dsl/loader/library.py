"""Patients and patterns named by id, looked up in a patient library folder.

A plan's ``evaluate.patients`` and ``evaluate.patterns`` entries are paths when they end in
``.yaml``/``.yml``, contain a path separator or exist next to the plan; anything else is an
id (``average_performer``, ``struggling_day``). Ids are looked up in the plan's
``evaluate.library`` folder when it names one (only there), otherwise in a ``patients/``
folder in the plan's folder or above it (up to the repository root), then in the patients
shipped with this package. Patterns are looked up in the library's ``patterns/`` subfolder
and in the library itself.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from ..errors import InvalidDocument
from .shipped import PACKAGE_PARENT
from .snapshot import remembered
from .yaml_source import YAML_SUFFIXES, read_yaml

__all__ = [
    "LIBRARY_FOLDER",
    "PATTERNS_FOLDER",
    "Library",
    "default_libraries",
    "documents_of_kind",
    "is_path_ref",
    "names_a_path",
    "yaml_files",
]

LIBRARY_FOLDER = "patients"
PATTERNS_FOLDER = "patterns"


def is_path_ref(ref: str, base: Path) -> bool:
    """True when ``ref`` names a file or folder (relative to ``base``) rather than an id."""
    return names_a_path(ref) or (base / ref).exists()


def names_a_path(ref: str) -> bool:
    """True when ``ref`` is written as a path: a YAML file's name, or a folder separator."""
    seps = [s for s in ("/", os.sep, os.altsep) if s]
    return ref.endswith(YAML_SUFFIXES) or any(s in ref for s in seps)


def default_libraries(plan_dir: Path) -> list[Path]:
    """Where ids are looked up when a plan names no library, in order.

    A ``patients/`` folder in the plan's folder or an ancestor (stopping at the repository
    root, the first folder holding ``.git``), then the package's shipped ``patients/``.
    The folder is resolved first: a relative one (``.`` when the plan is named from
    its own folder) has no parents, and the search must find the same library from anywhere.
    """
    return list(remembered(("default_libraries", plan_dir), lambda: _search_up(plan_dir)))


def _search_up(plan_dir: Path) -> list[Path]:
    found: list[Path] = []
    start = plan_dir.resolve()
    for folder in (start, *start.parents):
        candidate = folder / LIBRARY_FOLDER
        if candidate.is_dir():
            found.append(candidate.resolve())
            break
        if (folder / ".git").exists():
            break
    shipped = (PACKAGE_PARENT / LIBRARY_FOLDER).resolve()
    if shipped.is_dir() and shipped not in found:
        found.append(shipped)
    return found


def yaml_files(folder: Path) -> list[Path]:
    """The ``.yaml`` and ``.yml`` files directly in ``folder``, sorted (what its
    ``glob("*.yaml")`` and ``glob("*.yml")`` find)."""
    return list(remembered(("yaml_files", folder), lambda: _yaml_files(folder)))


def _yaml_files(folder: Path) -> list[Path]:
    # One listing, not pathlib's two globs, which match and build a path per entry.
    try:
        names = os.listdir(folder)
    except OSError:
        return []
    return [folder / name for name in sorted(names) if name.endswith(YAML_SUFFIXES)]


def documents_of_kind(folders: list[Path], kind: str) -> list[tuple[Path, dict[str, Any]]]:
    """The YAML files directly in ``folders`` (missing ones skipped) whose ``kind:`` is
    ``kind``, with their data, in folder then name order; unreadable files are passed over
    (they are reported where they are named)."""
    found: list[tuple[Path, dict[str, Any]]] = []
    for folder in folders:
        if not folder.is_dir():
            continue
        for path in yaml_files(folder):
            try:
                data = read_yaml(path).data
            except InvalidDocument:
                continue
            if isinstance(data, dict) and data.get("kind") == kind:
                found.append((path, data))
    return found


class Library:
    """The documents of one kind in a list of library folders, by id (first folder wins)."""

    def __init__(self, folders: list[Path], kind: str) -> None:
        self.folders = folders
        self.kind = kind
        self._index: dict[str, Path] | None = None
        self._known: list[str] = []

    def _search(self) -> list[Path]:
        if self.kind == "pattern":
            return [f for lib in self.folders for f in (lib / PATTERNS_FOLDER, lib)]
        return list(self.folders)

    def index(self) -> dict[str, Path]:
        """Every id (and file name without ``.yaml``) of this kind, to its file."""
        if self._index is None:
            key = ("library", tuple(self.folders), self.kind)
            self._index, self._known = remembered(key, self._read_index)
        return self._index

    def _read_index(self) -> tuple[dict[str, Path], list[str]]:
        ids: dict[str, Path] = {}
        stems: dict[str, Path] = {}
        for path, data in documents_of_kind(self._search(), self.kind):
            doc_id = data.get("id")
            if isinstance(doc_id, str):
                ids.setdefault(doc_id, path)
            stems.setdefault(path.stem, path)
        index = {**{s: p for s, p in stems.items() if s not in ids}, **ids}
        return index, sorted(ids) or sorted(stems)

    def known(self) -> list[str]:
        """The ids a user can write, sorted."""
        self.index()
        return self._known

    def find(self, ref: str) -> Path | None:
        """The file of id ``ref``, or None."""
        return self.index().get(ref)

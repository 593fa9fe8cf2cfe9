"""Resolve references between files: plans name patients, patterns, rewards and policies."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any, NamedTuple

from ..errors import InvalidDocument, Problem
from ..schema import BUILTIN_POLICIES, PatientProfile, PerformancePattern, RewardSpec
from ..schema.common import closest_hint, repeated
from .documents import Loaded, display_path, document_kind, load_document
from .exercises import DeclaredExercise, ExerciseIndex, catalogue_files, plan_ready
from .library import Library, default_libraries, is_path_ref, yaml_files
from .yaml_source import Loc, SourceDoc, read_yaml

__all__ = ["PolicyRef", "Resolver"]


class PolicyRef(NamedTuple):
    """A policy named by a plan: a built-in name, or a policy config file."""

    name: str
    path: Path | None = None

    @property
    def is_builtin(self) -> bool:
        """True for the built-in policies (fixed, random, heuristic, oracle)."""
        return self.path is None


def _peek_kind(path: Path) -> str | None:
    try:
        return document_kind(read_yaml(path))
    except InvalidDocument:
        return None


class Resolver:
    """Collects referenced documents and every problem met on the way (never stops early)."""

    def __init__(self, owner: SourceDoc) -> None:
        self.owner = owner
        self.problems: list[Problem] = []

    def raise_problems(self) -> None:
        """Raise :class:`InvalidDocument` with every problem met, each once (none: return)."""
        if self.problems:
            raise InvalidDocument(list(dict.fromkeys(self.problems)))

    def _here(self, loc: Loc, message: str) -> None:
        self.problems.append(self.owner.problem(loc, message))

    def files(
        self, loc: Loc, refs: list[str], kind: str, libraries: Sequence[Path] | None = None
    ) -> list[Loaded[Any]]:
        """Load every file named in ``refs`` (files or folders) as documents of ``kind``.

        With ``libraries`` (folders, possibly none found), a ref that is not a path is an id
        looked up there (see :mod:`.library`); without, every ref is a path.
        """
        loaded: list[Loaded[Any]] = []
        base = self.owner.path.parent
        library = Library(list(libraries), kind) if libraries is not None else None
        for i, ref in enumerate(refs):
            target = base / ref
            if library is not None and not is_path_ref(ref, base):
                found = self._by_id(library, (*loc, i), ref)
                item = self.one(found, kind, (*loc, i), ref) if found else None
                if item is not None:
                    loaded.append(item)
                continue
            if target.is_dir():
                paths = [p for p in yaml_files(target) if _peek_kind(p) in (kind, None)]
                if not paths:
                    self._here((*loc, i), f"no {kind} files in folder '{ref}'")
            elif target.is_file():
                paths = [target]
            else:
                self._here(
                    (*loc, i), f"{kind} file not found: '{ref}' (looked for {display_path(target)})"
                )
                continue
            for path in paths:
                item = self.one(path, kind, (*loc, i), ref)
                if item is not None:
                    loaded.append(item)
        self._unique_ids(loc, loaded)
        return loaded

    def _by_id(self, library: Library, loc: Loc, ref: str) -> Path | None:
        found = library.find(ref)
        if found is not None:
            return found
        known = library.known()
        if not known:
            where = ", ".join(display_path(f) for f in library.folders) or "none found"
            self._here(
                loc,
                f"unknown {library.kind} '{ref}': no {library.kind} files in the "
                f"patient library ({where})",
            )
            return None
        # A typo or a shortened id; ids share suffixes (_performer, _day), so be strict.
        hint = closest_hint(ref, known, 0.75, likely=[k for k in known if k.startswith(ref)])
        self._here(loc, f"unknown {library.kind} '{ref}'{hint} (known: {', '.join(known)})")
        return None

    def one(self, path: Path, kind: str, loc: Loc, ref: str) -> Loaded[Any] | None:
        """Load one referenced file; its own problems are reported too."""
        try:
            return load_document(path, expected=kind)
        except InvalidDocument as exc:
            self._here(loc, f"referenced {kind} file '{ref}' is invalid (see its problems)")
            self.problems.extend(exc.problems)
            return None

    def _unique_ids(self, loc: Loc, loaded: list[Loaded[Any]]) -> None:
        ids = [getattr(item.model, "id", None) for item in loaded]
        dupes = repeated(ids)
        if dupes:
            self._here(loc, f"the same id is declared twice: {', '.join(dupes)}")

    def patients(
        self, loc: Loc, refs: list[str], libraries: Sequence[Path] | None = None
    ) -> list[PatientProfile]:
        """Patient profiles named in ``refs`` (ids too, given ``libraries``)."""
        return [item.model for item in self.files(loc, refs, "patient", libraries)]

    def patterns(
        self, loc: Loc, refs: list[str], libraries: Sequence[Path] | None = None
    ) -> list[PerformancePattern]:
        """Performance patterns named in ``refs`` (ids too, given ``libraries``)."""
        return [item.model for item in self.files(loc, refs, "pattern", libraries)]

    def libraries(self, loc: Loc, ref: str | None) -> list[Path]:
        """The folders ids are looked up in: ``ref`` (relative to the owner) when given,
        else the default ones (see :func:`.library.default_libraries`)."""
        base = self.owner.path.parent
        if ref is None:
            return default_libraries(base)
        target = base / ref
        if not target.is_dir():
            self._here(
                loc,
                f"patient library folder not found: '{ref}' (looked for {display_path(target)})",
            )
            return []
        return [target]

    def exercises(
        self, loc: Loc, ids: Sequence[str], library: str | None
    ) -> dict[str, DeclaredExercise]:
        """The exercises ``ids`` as their catalogues declare them (items of the owner's ``loc``),
        looked up in the catalogues the owner sees (``library``: its ``evaluate.library``,
        relative to it; see :mod:`.exercises`)."""
        base = self.owner.path.parent
        index = ExerciseIndex(catalogue_files(base, None if library is None else base / library))
        for path, problems in index.problems:
            self._here(
                loc, f"exercise catalogue '{display_path(path)}' is invalid (see its problems)"
            )
            self.problems.extend(problems)
        found: dict[str, DeclaredExercise] = {}
        for i, exercise_id in enumerate(ids):
            declared = index.find(exercise_id)
            if declared is None:
                self._here((*loc, i), index.unknown_message(exercise_id))
                continue
            lacking = plan_ready(declared)
            if lacking:
                self._here((*loc, i), lacking)
                continue
            found[exercise_id] = declared
        return found

    def reward(self, loc: Loc, ref: RewardSpec | str | None) -> RewardSpec | None:
        """The reward named (or given inline); ``None`` means the default (Eq. 2)."""
        if ref is None or isinstance(ref, RewardSpec):
            return ref
        target = self.owner.path.parent / ref
        if not target.is_file():
            self._here(loc, f"reward file not found: '{ref}' (looked for {display_path(target)})")
            return None
        item = self.one(target, "reward", loc, ref)
        return item.model if item is not None else None

    def policies(self, loc: Loc, refs: list[str]) -> list[PolicyRef]:
        """Built-in names or policy config files."""
        out: list[PolicyRef] = []
        for i, ref in enumerate(refs):
            if ref in BUILTIN_POLICIES:
                out.append(PolicyRef(ref))
                continue
            target = self.owner.path.parent / ref
            if not target.is_file():
                self._here(
                    (*loc, i),
                    f"'{ref}' is neither a built-in policy ({', '.join(BUILTIN_POLICIES)}) "
                    f"nor an existing policy file (looked for {display_path(target)})",
                )
                continue
            item = self.one(target, "policy", (*loc, i), ref)
            if item is not None:
                out.append(PolicyRef(item.model.name, target))
        return out

    def plan_path(self, loc: Loc, ref: str | None) -> Path | None:
        """A referenced plan file, checked to exist and to be a plan."""
        return self._document_path(loc, ref, "plan")

    def course_path(self, loc: Loc, ref: str | None) -> Path | None:
        """A referenced course file, checked to exist and to be a course."""
        return self._document_path(loc, ref, "course")

    def _document_path(self, loc: Loc, ref: str | None, kind: str) -> Path | None:
        """The file ``ref`` names (relative to the owner), when it exists and is a ``kind``."""
        if ref is None:
            return None
        target = self.owner.path.parent / ref
        if not target.is_file():
            self._here(loc, f"{kind} file not found: '{ref}' (looked for {display_path(target)})")
            return None
        if _peek_kind(target) != kind:
            self._here(loc, f"'{ref}' is not a valid {kind} file")
            return None
        return target

"""Load one YAML document into its pydantic model, reporting problems with positions."""

from __future__ import annotations

import functools
import os
from pathlib import Path
from typing import Any, Generic, NamedTuple, TypeVar

from pydantic import BaseModel, ValidationError

from ..errors import InvalidDocument
from ..schema import DOCUMENT_KINDS, RobotSpec
from .diagnostics import problems_from_validation
from .yaml_source import SourceDoc, read_yaml

__all__ = ["Loaded", "load_document", "load_robot", "display_path", "document_kind"]

M = TypeVar("M", bound=BaseModel)


class Loaded(NamedTuple, Generic[M]):
    """A validated model together with the source it came from."""

    model: M
    source: SourceDoc

    @property
    def path(self) -> Path:
        """The file it was read from."""
        return self.source.path


def display_path(path: Path) -> str:
    """The path as the user would recognise it: relative to the working folder if inside."""
    return _display(str(path), os.getcwd())


@functools.lru_cache(maxsize=1024)
def _display(path: str, cwd: str) -> str:
    # Resolving costs a system call per path component; the same files are named often,
    # and many files from one folder: the folder is resolved once. Plain strings, not
    # pathlib: validate names some two hundred files, and pathlib's parsing was most of it.
    folder, name = os.path.split(path)
    if name in ("", ".", "..") or os.path.islink(path):
        real = os.path.realpath(os.path.join(cwd, path))
    else:
        real = os.path.join(_resolved(os.path.join(cwd, folder)), name)
    root = _resolved(cwd)
    if real == root:
        return "."
    inside = root if root.endswith(os.sep) else root + os.sep
    return real[len(inside) :] if real.startswith(inside) else path


@functools.lru_cache(maxsize=256)
def _resolved(folder: str) -> str:
    # The folder's parent resolved once (cached), then one look at its last part: a run
    # names some sixty folders, most of them inside a few, and realpath looks at every part.
    head, name = os.path.split(folder)
    if name in ("", ".", "..") or head == folder or not head:
        return os.path.realpath(folder)
    real = os.path.join(_resolved(head), name)
    return os.path.realpath(real) if os.path.islink(real) else real


def document_kind(doc: SourceDoc) -> str:
    """The document's ``kind:``, or raise a positioned problem if it is missing or unknown."""
    data = doc.data
    kind = data.get("kind") if isinstance(data, dict) else None
    if isinstance(kind, str) and kind in DOCUMENT_KINDS:
        return kind
    kinds = ", ".join(DOCUMENT_KINDS)
    if not isinstance(data, dict):
        got = type(data).__name__ if data is not None else "nothing"
        raise InvalidDocument(
            [doc.problem((), f"expected a YAML mapping with a 'kind:' field ({kinds}), got {got}")]
        )
    if kind is None:
        raise InvalidDocument([doc.problem(("kind",), f"missing 'kind:' (one of: {kinds})")])
    raise InvalidDocument(
        [doc.problem(("kind",), f"unknown document kind {kind!r} (one of: {kinds})")]
    )


def validate_source(doc: SourceDoc, expected: str | None = None) -> BaseModel:
    """Validate parsed YAML against the model of its kind."""
    kind = document_kind(doc)
    if expected is not None and kind != expected:
        raise InvalidDocument(
            [doc.problem(("kind",), f"expected a '{expected}' document here, this is a '{kind}'")]
        )
    model_cls = DOCUMENT_KINDS[kind]
    key = (doc.digest, kind)
    if doc.digest and key in _VALID:
        return _VALID[key]
    try:
        model = model_cls.model_validate(doc.data)
    except ValidationError as exc:
        from ..schema.unknown_fields import explain_unknown_fields

        explained = explain_unknown_fields(model_cls, exc)
        raise InvalidDocument(problems_from_validation(explained, doc)) from None
    except RecursionError:
        raise InvalidDocument([doc.problem((), "the document is nested too deeply")]) from None
    if doc.digest:
        if len(_VALID) >= _CACHE_SIZE:
            del _VALID[next(iter(_VALID))]
        _VALID[key] = model
    return model


# (content digest, kind) -> the validated model. Models are frozen and validation does not
# depend on where the file is, so a patient named by three plans is validated once.
_VALID: dict[tuple[bytes, str], BaseModel] = {}
_CACHE_SIZE = 256


def load_document(path: Path | str, expected: str | None = None) -> Loaded[Any]:
    """Read, parse and validate one file (no cross-file checks).

    Raises:
        InvalidDocument: with one problem per error found.
    """
    path = path if isinstance(path, Path) else Path(path)  # Path(a Path) parses it again
    doc = read_yaml(path, display_path(path))
    return Loaded(validate_source(doc, expected), source=doc)


def load_robot(path: str | Path) -> RobotSpec:
    """A robot motion table (``kind: robot``).

    Raises:
        InvalidDocument: with positioned problems when the file is not a valid table.
    """
    model: RobotSpec = load_document(path, expected="robot").model
    return model

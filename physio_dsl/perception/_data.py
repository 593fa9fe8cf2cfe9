"""Where the perception package keeps its data files (package data, see pyproject.toml), and
how a YAML one is read."""

from __future__ import annotations

from importlib import resources
from importlib.resources.abc import Traversable
from pathlib import Path
from typing import TYPE_CHECKING, TypeVar

if TYPE_CHECKING:
    from pydantic import BaseModel

__all__ = ["data_file", "data_lines", "read_data_model"]

M = TypeVar("M", bound="BaseModel")


def data_file(name: str) -> Traversable:
    """The file ``name`` in ``physio_dsl/perception/data/``."""
    return resources.files("physio_dsl.perception") / "data" / name


def data_lines(name: str) -> list[str]:
    """The lines of the text file ``name`` in ``data/``, without ``#`` comments and blanks."""
    text = data_file(name).read_text(encoding="utf-8")
    return [s for s in (ln.strip() for ln in text.splitlines()) if s and not s.startswith("#")]


def read_data_model(path: Path | str, model: type[M]) -> M:
    """The YAML file ``path`` validated as ``model``, which finds the parsed document in
    its validation context (``context["doc"]``) to place problems of its own.

    Raises:
        InvalidDocument: naming the file, the line and the field of each problem.
    """
    from pydantic import ValidationError

    from ..errors import InvalidDocument
    from ..loader import display_path, read_yaml
    from ..loader.diagnostics import problems_from_validation
    from ..schema.unknown_fields import explain_unknown_fields

    doc = read_yaml(Path(path), display_path(Path(path)))
    try:
        return model.model_validate(doc.data, context={"doc": doc})
    except ValidationError as exc:
        explained = explain_unknown_fields(model, exc)
        raise InvalidDocument(problems_from_validation(explained, doc)) from None

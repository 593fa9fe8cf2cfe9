"""Where the perception package keeps its data files (package data, see pyproject.toml)."""

from __future__ import annotations

from importlib import resources
from importlib.resources.abc import Traversable

__all__ = ["data_file", "data_lines"]


def data_file(name: str) -> Traversable:
    """The file ``name`` in ``physio_dsl/perception/data/``."""
    return resources.files("physio_dsl.perception") / "data" / name


def data_lines(name: str) -> list[str]:
    """The lines of the text file ``name`` in ``data/``, without ``#`` comments and blanks."""
    text = data_file(name).read_text(encoding="utf-8")
    return [s for s in (ln.strip() for ln in text.splitlines()) if s and not s.startswith("#")]

"""Where the shipped content (plans, patients, policies) lives, found relative to the package."""

from __future__ import annotations

from pathlib import Path

from ..errors import PhysioError

__all__ = [
    "PACKAGE_PARENT",
    "PAPER_PLAN",
    "content_root",
    "shipped_path",
]

PAPER_PLAN = "plans/paper_uniform_10.yaml"

# physio_dsl/loader/shipped.py -> the repository (or source tree) root two levels up.
PACKAGE_PARENT = Path(__file__).resolve().parents[2]


def content_root() -> Path:
    """The folder holding ``plans/``, ``patients/`` and ``policies/``.

    The package's own tree comes first (an editable or source install), then the current
    working folder (a wheel install run from a checkout).
    """
    for root in (PACKAGE_PARENT, Path.cwd()):
        if (root / PAPER_PLAN).is_file():
            return root
    raise PhysioError(
        f"cannot find the shipped content ({PAPER_PLAN}) next to the package "
        f"({PACKAGE_PARENT}) or in the working folder; pass plan= explicitly"
    )


def shipped_path(relative: str) -> Path:
    """A shipped file by its path relative to the content root."""
    path = content_root() / relative
    if not path.exists():
        raise PhysioError(f"shipped file missing: {path}")
    return path

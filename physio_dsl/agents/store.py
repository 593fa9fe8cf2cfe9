"""Where trained policies live: one folder of policy folders, each named ``<name>-<hash>``.

``physio train``, ``physio run``, ``physio eval``, ``physio sim`` and the walkthrough's
policy picker all use this one store:

* its folder is ``policies/trained/`` under the working folder (next to the shipped policy
  configs in ``policies/``, ignored by git), or the folder in the environment variable
  ``PHYSIO_POLICY_DIR``; ``physio run --policies DIR`` overrides both for one run;
* a trained policy's folder is ``<config name>-<first 12 hex digits of its config hash>``
  (:func:`physio_dsl.agents.fingerprint.config_hash`), so the same config trained on the
  same cohort always lands in, and is reused from, the same folder, while a changed config
  gets a folder of its own;
* a policy can be named by its folder or by its config name: the name means the most
  recently trained folder of that name in the store.

``physio train --out FOLDER`` still writes one policy to a folder of your choosing; pass
that folder wherever a policy is asked for.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Iterator
from pathlib import Path

from ..errors import PhysioError
from .artifacts import read_meta

__all__ = [
    "ENV_VAR",
    "DEFAULT_ROOT",
    "HASH_DIGITS",
    "policy_root",
    "folder_name",
    "policy_folder",
    "search_roots",
    "stored_folders",
    "find_trained",
    "locate",
]

ENV_VAR = "PHYSIO_POLICY_DIR"
DEFAULT_ROOT = Path("policies") / "trained"
HASH_DIGITS = 12


def policy_root(root: Path | str | None = None) -> Path:
    """The store's folder: ``root`` if given, else ``$PHYSIO_POLICY_DIR``, else
    ``policies/trained`` (relative to the working folder)."""
    if root is not None:
        return Path(root)
    env = os.environ.get(ENV_VAR, "").strip()
    return Path(env).expanduser() if env else DEFAULT_ROOT


def folder_name(name: str, config_hash: str) -> str:
    """The folder name of a policy: ``<name>-<first 12 hex digits of the config hash>``."""
    if len(config_hash) < HASH_DIGITS:
        raise PhysioError(f"a config hash has at least {HASH_DIGITS} digits, got '{config_hash}'")
    return f"{name}-{config_hash[:HASH_DIGITS]}"


def policy_folder(name: str, config_hash: str, root: Path | str | None = None) -> Path:
    """Where the policy ``name`` with ``config_hash`` lives in the store."""
    return policy_root(root) / folder_name(name, config_hash)


def search_roots(plan_path: Path | None = None) -> list[Path]:
    """Where to look for trained policies: the store, then (for a plan in another project)
    ``policies/trained`` beside the plan's folder, i.e. that project's store."""
    roots = [policy_root()]
    if plan_path is not None:
        roots.append(Path(plan_path).resolve().parent.parent / DEFAULT_ROOT)
    return _unique(roots)


def _unique(roots: Iterable[Path]) -> list[Path]:
    seen: set[Path] = set()
    out = []
    for root in roots:
        real = Path(root).resolve()
        if real not in seen:
            seen.add(real)
            out.append(Path(root))
    return out


def stored_folders(roots: Iterable[Path | str]) -> Iterator[Path]:
    """Candidate policy folders in ``roots``, in name order, each folder once.

    Hidden folders (a write in progress, see :func:`physio_dsl.atomic.write_folder_atomic`)
    and plain files are skipped; whether a folder holds a readable policy is for the caller.
    """
    seen: set[Path] = set()
    for root in roots:
        try:
            entries = sorted(Path(root).iterdir())
        except OSError:  # no such folder, or not readable
            continue
        for folder in entries:
            if folder.name.startswith(".") or not folder.is_dir():
                continue
            real = folder.resolve()
            if real not in seen:
                seen.add(real)
                yield folder


def find_trained(name: str, roots: Iterable[Path | str] | None = None) -> Path | None:
    """The most recently trained policy folder whose config name is ``name``, or None."""
    best: tuple[str, float, Path] | None = None
    for folder in stored_folders(search_roots() if roots is None else roots):
        # <name>-<hash>, or plain <name> (how physio train named folders before the store)
        if folder.name != name and not folder.name.startswith(f"{name}-"):
            continue
        try:
            meta = read_meta(folder)
        except PhysioError:
            continue
        if meta["name"] != name:
            continue
        key = (str(meta.get("created", "")), (folder / "meta.json").stat().st_mtime, folder)
        if best is None or key[:2] > best[:2]:
            best = key
    return None if best is None else best[2]


def locate(name_or_path: str | Path) -> Path | None:
    """A trained policy's folder: ``name_or_path`` itself when it exists, else the newest
    folder of that config name in the store; None when it names neither."""
    path = Path(name_or_path)
    if path.exists():
        return path
    text = str(name_or_path)
    if os.sep in text or "/" in text:
        return None
    return find_trained(text)

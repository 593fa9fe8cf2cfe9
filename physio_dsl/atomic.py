"""Atomic writes of files and folders: written under a temporary name, then renamed.

An interrupted run never leaves a half-written file or folder: readers see the old one or
the new one. The temporary name is a hidden sibling (same folder, so the rename is atomic);
the result gets the usual permissions (the umask's), not the temporary file's private ones.
Every other module writes through these functions.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Callable, Iterable
from pathlib import Path

from .errors import PhysioError

__all__ = [
    "write_file_atomic",
    "write_folder_atomic",
    "write_text_atomic",
    "write_bytes_atomic",
    "write_lines_atomic",
]


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _cannot(path: Path, exc: OSError) -> PhysioError:
    return PhysioError(f"cannot write {path}: {exc.strerror or exc}")


def write_file_atomic(path: Path | str, write: Callable[[Path], None]) -> None:
    """Create ``path`` atomically: ``write(tmp)`` fills a temporary sibling, which is then
    flushed to disk and renamed into place. On any failure the temporary file is removed
    and a previous ``path`` is left as it was; OS errors become :class:`PhysioError`.
    """
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        os.close(fd)
    except OSError as exc:
        raise _cannot(path, exc) from None
    tmp = Path(name)
    try:
        write(tmp)
        fd = os.open(tmp, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException as exc:
        tmp.unlink(missing_ok=True)
        if isinstance(exc, OSError):
            raise _cannot(path, exc) from None
        raise


def write_folder_atomic(path: Path | str, fill: Callable[[Path], None]) -> Path:
    """Create the folder ``path`` atomically: ``fill(tmp)`` writes its files into a
    temporary sibling folder, which then replaces ``path`` (a previous folder of that name
    is removed only once the new one is in place). On any failure the temporary folder is
    removed and a previous ``path`` is untouched; OS errors become :class:`PhysioError`.
    """
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{path.name}.tmp-", dir=path.parent))
    except OSError as exc:
        raise _cannot(path, exc) from None
    try:
        # mkdtemp makes the folder private (0700); the result is as shareable as any folder.
        os.chmod(tmp, 0o777 & ~_umask())
        fill(tmp)
        old = None
        if path.exists():
            old = path.with_name(f".{path.name}.old-{os.getpid()}")
            os.replace(path, old)
        os.replace(tmp, path)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    except BaseException as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        if isinstance(exc, OSError):
            raise _cannot(path, exc) from None
        raise
    return path


def write_lines_atomic(path: Path | str, lines: Iterable[str], encoding: str = "utf-8") -> None:
    """Write text lines to ``path`` atomically (no newline translation)."""

    def write(tmp: Path) -> None:
        with tmp.open("w", encoding=encoding, newline="") as fh:
            fh.writelines(lines)

    write_file_atomic(path, write)


def write_text_atomic(path: Path | str, text: str, encoding: str = "utf-8") -> None:
    """Write ``text`` to ``path`` atomically."""
    write_lines_atomic(path, [text], encoding)


def write_bytes_atomic(path: Path | str, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically."""

    def write(tmp: Path) -> None:
        tmp.write_bytes(data)

    write_file_atomic(path, write)

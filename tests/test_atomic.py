"""Atomic file and folder writes: all or nothing, no temporary left behind, usual permissions."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from physio_dsl.atomic import (
    write_bytes_atomic,
    write_file_atomic,
    write_folder_atomic,
    write_lines_atomic,
    write_text_atomic,
)
from physio_dsl.errors import PhysioError


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def test_files_are_written_whole_with_the_usual_permissions(tmp_path):
    write_text_atomic(tmp_path / "sub" / "a.txt", "héllo\r\n")
    assert (tmp_path / "sub" / "a.txt").read_bytes() == "héllo\r\n".encode()
    write_bytes_atomic(tmp_path / "b.bin", b"\x00\x01")
    write_lines_atomic(tmp_path / "c.txt", iter(["1\n", "2\n"]))
    write_file_atomic(tmp_path / "d.txt", lambda tmp: tmp.write_text("d"))
    assert (tmp_path / "b.bin").read_bytes() == b"\x00\x01"
    assert (tmp_path / "c.txt").read_text() == "1\n2\n"
    assert (tmp_path / "d.txt").read_text() == "d"
    assert (tmp_path / "d.txt").stat().st_mode & 0o777 == 0o666 & ~_umask()
    assert not [p for p in tmp_path.rglob(".*")]


def test_a_failed_file_write_keeps_the_old_file(tmp_path):
    target = tmp_path / "log.jsonl"
    target.write_text("old\n")

    def lines():
        yield "new\n"
        raise RuntimeError("interrupted")

    with pytest.raises(RuntimeError):
        write_lines_atomic(target, lines())
    assert target.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["log.jsonl"]


def test_folders_are_replaced_whole(tmp_path):
    target = tmp_path / "policy"

    def fill(text: str):
        def write(tmp: Path) -> None:
            (tmp / "meta.json").write_text(text)

        return write

    assert write_folder_atomic(target, fill("1")) == target
    write_folder_atomic(target, fill("2"))
    assert (target / "meta.json").read_text() == "2"
    assert target.stat().st_mode & 0o777 == 0o777 & ~_umask()

    def broken(tmp: Path) -> None:
        (tmp / "meta.json").write_text("half")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        write_folder_atomic(target, broken)
    assert (target / "meta.json").read_text() == "2"
    assert [p.name for p in tmp_path.iterdir()] == ["policy"]


def test_os_errors_are_reported_in_words(tmp_path):
    (tmp_path / "file").write_text("x")
    with pytest.raises(PhysioError, match="cannot write"):
        write_text_atomic(tmp_path / "file" / "under_a_file.txt", "y")
    with pytest.raises(PhysioError, match="cannot write"):
        write_folder_atomic(tmp_path / "file" / "folder", lambda tmp: None)

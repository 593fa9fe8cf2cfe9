"""``physio validate`` reads each file once however many documents name it; outside a
validation run every load reads the file again (an edited file is never served stale)."""

from __future__ import annotations

from collections import Counter
from pathlib import Path
from typing import Any

import pytest

from physio_dsl.loader import read_yaml, validate_paths, yaml_source
from physio_dsl.loader.snapshot import remembered, snapshot

ROOT = Path(__file__).resolve().parents[1]


def _counting_reads(monkeypatch: pytest.MonkeyPatch) -> Counter[str]:
    reads: Counter[str] = Counter()
    real = yaml_source._read

    def counted(path: Path, shown: str) -> Any:
        reads[str(path.resolve())] += 1
        return real(path, shown)

    monkeypatch.setattr(yaml_source, "_read", counted)
    return reads


def test_validate_reads_each_file_once(monkeypatch: pytest.MonkeyPatch) -> None:
    reads = _counting_reads(monkeypatch)
    monkeypatch.chdir(ROOT)
    report = validate_paths([Path("plans"), Path("patients"), Path("policies")])
    assert report.ok
    # Every plan and policy names the shipped patients; each file is still read once.
    assert reads[str((ROOT / "patients" / "average_performer.yaml").resolve())] == 1
    assert max(reads.values()) == 1
    assert len(reads) >= len(report.files)


def test_outside_a_validation_run_an_edited_file_is_read_again(tmp_path: Path) -> None:
    path = tmp_path / "patient.yaml"
    path.write_text("kind: patient\nid: a\n", encoding="utf-8")
    assert read_yaml(path).data["id"] == "a"
    path.write_text("kind: patient\nid: b\n", encoding="utf-8")
    assert read_yaml(path).data["id"] == "b"


def test_a_snapshot_remembers_until_it_ends_and_never_a_failure() -> None:
    calls: list[int] = []

    def compute() -> int:
        calls.append(1)
        return len(calls)

    def fail() -> int:
        calls.append(1)
        raise ValueError("unreadable")

    assert remembered("k", compute) == 1 and remembered("k", compute) == 2  # outside: every call
    with snapshot():
        assert remembered("k", compute) == 3
        assert remembered("k", compute) == 3
        with snapshot():  # nested: the outer memory is kept
            assert remembered("k", compute) == 3
        for _ in range(2):
            with pytest.raises(ValueError):
                remembered("bad", fail)
    assert len(calls) == 5  # the failure was computed twice
    assert remembered("k", compute) == 6

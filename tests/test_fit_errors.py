"""``physio fit`` on bad input: one line naming the file, line and column; exit 1."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from physio_dsl.cli import main

pytest.importorskip("sklearn")

HEADER = "session,set,exercise,instructed_reps,achieved_reps,pe"


def minimal(rows: list[str]) -> str:
    return "\n".join([HEADER, *rows]) + "\n"


GOOD = [f"s{s},1,abduction,6,6,{pe}" for s, pe in enumerate([0.5, 1, 1.5, 2, 1.2, 0.8])]


@pytest.mark.parametrize(
    "name, text, expected",
    [
        (
            "missing.csv",
            "session,set,exercise,instructed_reps,pe\ns1,1,abduction,6,3\n",
            "missing.csv:2:1: achieved_reps: missing column(s) achieved_reps",
        ),
        (
            "range.csv",
            minimal(["s1,1,abduction,6,6,3", "s1,2,abduction,6,5,11"]),
            "range.csv:3:6: pe: perceived exertion 11 is outside the Borg CR10 scale 0-10",
        ),
        (
            "text.csv",
            minimal(["s1,1,abduction,six,6,3"]),
            "text.csv:2:4: instructed_reps: expected a number, got 'six'",
        ),
        (
            "half.csv",
            minimal(["s1,1,abduction,6,5.5,3"]),
            "half.csv:2:5: achieved_reps: expected a whole number, got '5.5'",
        ),
        (
            "twice.csv",
            minimal(["s1,1,abduction,6,6,3", "s1,1,abduction,6,6,3"]),
            "twice.csv:3:2: set: set 1 of session twice.csv#s1 appears twice",
        ),
        (
            "ragged.csv",
            minimal(["s1,1,abduction,6,6"]),
            "ragged.csv:2:1: -: 5 cells where the header has 6 columns",
        ),
        ("empty.csv", "", "empty.csv:1:1: -: the file is empty"),
        ("other.csv", "a,b\n1,2\n", "other.csv:2:1: session: missing column 'session'"),
        ("notes.txt", "hello\n", "notes.txt:1:1: -: unknown log format"),
        (
            "bad.jsonl",
            '{"episode": 0, "set": 1}\n{"episode": 0,\n',
            "bad.jsonl:1:1: goal_reps: missing column(s) goal_reps, instructed_reps",
        ),
        ("broken.jsonl", "{not json\n", "broken.jsonl:1:2: -: not valid JSON"),
        (
            "few.csv",
            minimal(GOOD),
            "few.csv: too few sessions for k = 3: 0 over-exertion session(s)",
        ),
    ],
)
def test_bad_logs(tmp_path, monkeypatch, capsys, name, text, expected):
    monkeypatch.chdir(tmp_path)
    Path(name).write_text(text)
    assert main(["fit", name, "--out", "out", "--method", "table-i"]) == 1
    err = capsys.readouterr().err
    assert expected in err
    assert "Traceback" not in err
    assert len(err.strip().splitlines()) == 1, err


def test_unknown_features_is_an_error(tmp_path, capsys):
    log = tmp_path / "x.csv"
    log.write_text(minimal(GOOD))
    assert main(["fit", str(log), "--out", str(tmp_path / "o"), "--features", "reps"]) == 1
    assert "--features is paper or anchors, got 'reps'" in capsys.readouterr().err


def test_unreadable_files(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    Path("sets.jsonl.gz").write_bytes(b"not gzip at all")
    Path("sets.parquet").write_bytes(b"not parquet")
    Path("latin.csv").write_bytes(HEADER.encode() + b"\ns\xe9,1,abduction,6,6,3\n")
    for name, message in [
        ("nowhere.jsonl", "nowhere.jsonl:1:1: -: no such file"),
        ("sets.jsonl.gz", "sets.jsonl.gz:1:1: -: cannot read"),
        ("latin.csv", "latin.csv:1:1: -: not a UTF-8 text file"),
    ] + ([("sets.parquet", "sets.parquet:1:1: -: not a Parquet file")] if _has_arrow() else []):
        assert main(["fit", name, "--out", "out"]) == 1
        err = capsys.readouterr().err
        assert message in err and "Traceback" not in err, err


def test_a_bad_pattern_folder_is_a_validation_error(tmp_path, capsys):
    folder = tmp_path / "patterns"
    folder.mkdir()
    (folder / "bad.yaml").write_text("kind: pattern\nid: bad\ncurve: {kind: constant, value: 9}\n")
    log = tmp_path / "x.jsonl"
    log.write_text(json.dumps({"episode": 0}) + "\n")
    assert main(["fit", str(log), "--out", str(tmp_path / "o"), "--patterns", str(folder)]) == 1
    err = capsys.readouterr().err
    assert "bad.yaml:3:" in err and "curve" in err and "Traceback" not in err


def _has_arrow() -> bool:
    try:
        import pyarrow.parquet  # noqa: F401
    except ImportError:
        return False
    return True


def test_a_jsonl_log_names_its_broken_line(tmp_path, monkeypatch, capsys):
    # After a valid record: a line that is not UTF-8, and a torn last line (its open
    # string starts at column 16).
    monkeypatch.chdir(tmp_path)
    sim = Path(__file__).parent / "data" / "progress" / "improving.jsonl"
    good = sim.read_text().splitlines()[0] + "\n"  # a valid physio sim record
    Path("latin.jsonl").write_bytes(good.encode() + b'{"exercise": "\xe9l\xe9vation"}\n')
    Path("torn.jsonl").write_text(good + '{"episode": 0, "se')
    for name, message in [
        ("latin.jsonl", "latin.jsonl:2:1: -: not UTF-8 text"),
        ("torn.jsonl", "torn.jsonl:2:16: -: not valid JSON (a truncated last line)"),
    ]:
        assert main(["fit", name, "--out", "out"]) == 1
        err = capsys.readouterr().err
        assert message in err and "Traceback" not in err, err

"""The shipped labelled answers and the interpreter's agreement with them."""

from __future__ import annotations

from pathlib import Path

import pytest

from physio_dsl.errors import InvalidDocument
from physio_dsl.perception import OfflineInterpreter
from physio_dsl.perception.pe_eval import evaluate_pe, load_answers


def test_shipped_set_is_big_varied_and_split() -> None:
    answers = load_answers()
    assert len(answers) >= 150
    assert len({a.id for a in answers}) == len(answers)
    assert len({a.text.lower() for a in answers}) == len(answers)
    off = [a for a in answers if a.label is None]
    assert 15 <= len(off) <= 25
    assert {a.split for a in answers} == {"dev", "held_out"}
    held = [a for a in answers if a.split == "held_out"]
    assert len(held) >= 40
    labels = {a.label for a in answers if a.label is not None}
    assert {0, 0.5, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10} <= labels


def test_offline_interpreter_meets_the_targets() -> None:
    report = evaluate_pe(OfflineInterpreter())
    overall = report.summary()
    assert overall["within_one"] >= 0.85
    assert overall["exact"] >= 0.45
    assert overall["off_topic_recall"] >= 0.9
    # The held-out part was never tuned on; it must still meet the targets.
    held = report.summary("held_out")
    assert held["within_one"] >= 0.85 and held["exact"] >= 0.45


def test_summary_counts_are_consistent() -> None:
    report = evaluate_pe(OfflineInterpreter())
    data = report.to_json()
    assert data["all"]["n"] == data["dev"]["n"] + data["held_out"]["n"]
    for miss in data["disagreements"]:
        assert (
            miss["score"] is None or miss["label"] is None or abs(miss["score"] - miss["label"]) > 1
        )


def test_bad_label_is_reported_with_its_line(tmp_path: Path) -> None:
    path = tmp_path / "answers.csv"
    path.write_text("id,split,label,text\na,dev,3,fine\nb,dev,lots,hard\n")
    with pytest.raises(InvalidDocument) as info:
        load_answers(path)
    assert info.value.problems[0].format() == f"{path}:3:1: label: 'lots' is not a number"


def test_missing_column(tmp_path: Path) -> None:
    path = tmp_path / "answers.csv"
    path.write_text("id,label,text\na,3,fine\n")
    with pytest.raises(InvalidDocument, match="missing column"):
        load_answers(path)

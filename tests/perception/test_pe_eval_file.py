"""``physio pe-eval --answers FILE``: any labelled file, broken down per category."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from physio_dsl.cli import main
from physio_dsl.perception import OfflineInterpreter
from physio_dsl.perception.pe_eval import (
    DEFAULT_ANSWERS,
    evaluate_pe,
    infer_category,
    load_answers,
)

# Written as a held-out set; tuned on since, so development data (docs/perception.md).
_PE_HELDOUT = DEFAULT_ANSWERS.with_name("pe_heldout.csv")

_FILE = """id,split,label,category,text
a,mine,5,anchors,Strong.
b,mine,2,anchors,Weak.
c,mine,7,idioms,I'm whacked out.
d,mine,,off_topic,Where did I put my glasses?
e,mine,9,idioms,the quick brown fox
"""


def _run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(list(args))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_pe_eval_on_a_file_prints_each_category(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "answers.csv"
    path.write_text(_FILE)
    code, out, err = _run(capsys, "pe-eval", "--answers", str(path), "--json")
    assert code == 0
    data = json.loads(out)
    assert set(data["by_category"]) == {"anchors", "idioms", "off_topic"}
    assert data["by_category"]["anchors"]["exact"] == 1.0
    assert data["by_category"]["idioms"]["within_one"] == 0.5  # the fox is not exertion
    assert data["by_category"]["off_topic"]["off_topic_recall"] == 1.0
    assert data["all"]["n"] == 5 and data["mine"]["n"] == 5
    assert [m["id"] for m in data["disagreements"]] == ["e"]
    assert data["disagreements"][0]["category"] == "idioms"
    # The text table has a row per category, with off-topic recall as a count.
    assert "category" in err and "anchors" in err and "1/1" in err


def test_a_file_without_a_category_column_is_broken_down_by_inferred_category(
    tmp_path: Path,
) -> None:
    path = tmp_path / "answers.csv"
    path.write_text(
        "id,split,label,text\n"
        "a,dev,6,About a 6.\n"
        "b,dev,6,Six out of ten.\n"
        "c,dev,4,Harder than last week.\n"
        "d,dev,5,My knee is sore.\n"
        "e,dev,2,It wasn't hard.\n"
        "f,dev,5,Tough.\n"
        "g,dev,,What time is it?\n"
    )
    answers = load_answers(path)
    assert [a.category for a in answers] == [
        "numbers",
        "words_out_of_ten",
        "comparisons",
        "pain_body",
        "negation_hedges",
        "words",
        "off_topic",
    ]
    report = evaluate_pe(OfflineInterpreter(), answers)
    assert report.categories() == [a.category for a in answers]
    assert report.summary(category="off_topic")["off_topic_recall"] == 1.0


def test_infer_category_without_a_label_is_off_topic() -> None:
    assert infer_category("Hard.", None) == "off_topic"


def test_the_new_held_out_set_covers_every_band_and_category() -> None:
    # Only its shape is checked here: its scores are measured once, not tested against.
    answers = load_answers(_PE_HELDOUT)
    assert len(answers) >= 100
    assert len({a.id for a in answers}) == len(answers)
    assert {a.split for a in answers} == {"held_out"}
    labels = {a.label for a in answers if a.label is not None}
    assert {0, 0.5, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10} <= labels
    categories = {a.category for a in answers}
    assert {
        "numbers",
        "words_out_of_ten",
        "anchors",
        "idioms",
        "pain_body",
        "comparisons",
        "negation_hedges",
        "colloquial",
        "off_topic",
    } <= categories
    assert sum(a.label is None for a in answers) >= 10
    shipped = {a.text.lower() for a in load_answers()}
    assert not shipped & {a.text.lower() for a in answers}


def test_a_broken_answers_file_is_one_message_and_exit_1(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "answers.csv"
    path.write_text("id,split,label\n1,x,3\n")
    code, out, err = _run(capsys, "pe-eval", "--answers", str(path))
    assert code == 1 and out == ""
    assert f"{path}:1:1: text: missing column(s): text" in err
    assert "Traceback" not in err
    code, _, err = _run(capsys, "pe-eval", "--answers", str(tmp_path / "nope.csv"))
    assert code == 1 and "cannot read the file" in err and "Traceback" not in err


def test_reps_eval_on_a_folder_without_labels_is_a_message(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, err = _run(capsys, "reps-eval", str(tmp_path))
    assert code == 1 and "labels.csv: not found" in err and "Traceback" not in err

"""Pain read apart from exertion (issue 26): none / mentioned / strong with the body part,
pain never deciding the score, and ``pe-eval`` on a file with pain labels."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from physio_dsl.cli import main
from physio_dsl.errors import InvalidDocument
from physio_dsl.perception import OfflineInterpreter
from physio_dsl.perception.lexicon import load_lexicon
from physio_dsl.perception.offline import without_pain_words
from physio_dsl.perception.pe_eval import evaluate_pe, load_answers

RULES = OfflineInterpreter()


@pytest.mark.parametrize(
    ("text", "pain", "part"),
    [
        ("a twinge in the shoulder", "mentioned", "shoulder"),
        ("my knee hurts a bit", "mentioned", "knee"),
        ("my lower back is a bit sore", "mentioned", "lower back"),
        ("my calves are burning", "mentioned", "calves"),  # a sensation of a body part
        ("my shoulder is barking", "mentioned", "shoulder"),  # a part complained of
        ("my knee is killing me", "strong", "knee"),  # strong by itself
        ("sharp pain in my elbow", "strong", "elbow"),
        ("my shoulder really hurts", "strong", "shoulder"),  # raised to 7
        ("the pain in my back is terrible", "strong", "back"),  # called severe
        ("no pain at all", "none", None),
        ("didn't hurt", "none", None),
        ("my elbow clicked but didn't hurt", "none", None),  # denied: a sensation only
        ("my heart is pounding", "none", None),  # effort, not pain
        ("the traffic was a pain", "none", None),  # about something else
        ("it burns, a real burner", "none", None),  # no body part: effort
        ("that was hard", "none", None),
    ],
)
def test_the_pain_an_answer_reports(text: str, pain: str, part: str | None) -> None:
    reading = RULES.interpret(text)
    assert (reading.pain, reading.body_part) == (pain, part)


@pytest.mark.parametrize(
    ("with_pain", "without"),
    [
        ("it was easy but my knee hurt a bit", "it was easy"),  # 2, not the pain's 5
        ("it was fine but a twinge in the shoulder", "it was fine"),  # 3
        ("a five but my knee really hurts", "a five"),
        ("hard work and my back aches", "hard work"),  # 5 + 1 at most
        ("very hard and my wrist is agony", "very hard"),
        ("hard work and my knee hurt quite a lot", "hard work"),  # how much it hurt
        ("that was hard and the pain is really bad", "that was hard"),  # bad: the pain
    ],
)
def test_pain_words_alone_move_the_score_a_point_at_most(with_pain: str, without: str) -> None:
    a, b = RULES.interpret(with_pain).score, RULES.interpret(without).score
    assert a is not None and b is not None and abs(a - b) <= 1
    assert without_pain_words(with_pain) == without


@pytest.mark.parametrize(
    ("text", "pain"),
    [
        ("my knee is killing me", "strong"),
        ("very painful", "strong"),
        ("that was painful.", "mentioned"),
        ("my elbow is in agony.", "strong"),
        ("there's a shooting pain down my arm.", "strong"),
        ("my hip is giving me gyp.", "mentioned"),
        ("just a little niggle in my back.", "mentioned"),
        ("my thighs are burning like mad.", "mentioned"),
        ("i'm sore as hell.", "mentioned"),
        ("a bit sore.", "mentioned"),
        ("it hurt less than last week.", "mentioned"),
        ("i can't say it didn't hurt.", "mentioned"),
        ("my shoulder is barking.", "mentioned"),  # a body part complained of
        ("my knees.", "mentioned"),
        ("the pain in my knee is really bad.", "strong"),  # bad said of the pain
        ("it hurt quite a lot towards the end.", "strong"),
    ],
)
def test_an_answer_that_is_only_pain_is_read_whole(text: str, pain: str) -> None:
    # Nothing but pain is left to read the exertion from: the pain words are the effort
    # said (tests/perception/test_exertion.py has their scores), and the pain is reported.
    reading = RULES.interpret(text)
    assert reading.score is not None and reading.pain == pain


@pytest.mark.parametrize(
    ("with_pain", "score"),
    [
        ("hard work and my back aches", 5),  # no +1 for pain as a second kind of strain
        ("very hard and my wrist is agony", 7),
        ("light although my hip is killing me", 2),
        ("my shoulder really hurts but the effort was only somewhat hard", 4),
        ("mother rate but my shoulder twinges", 3),  # what is left is a short answer
        ("a six and it hurts", 6),
    ],
)
def test_exertion_is_read_without_the_pain_words(with_pain: str, score: float) -> None:
    assert RULES.interpret(with_pain).score == score


def test_pain_with_milder_words_does_not_raise_them() -> None:
    # "easy" is 2 and "fine" 3 (the CR10 light and moderate); the pain is read apart.
    assert RULES.interpret("it was easy but my knee hurt a bit").score == 2
    assert RULES.interpret("fine, a twinge in the shoulder").score == 3
    assert without_pain_words("that was hard") is None  # no pain: nothing to take out


_PAIN_FILE = """id,split,label,pain,body_part,text
a,p,3,mentioned,shoulder,it was fine but a twinge in the shoulder
b,p,3,none,,it was fine
c,p,7,strong,knee,my knee is killing me
d,p,2,none,,no pain at all it was easy
e,p,5,mentioned,knees,hard work and my knees ache
f,p,4,strong,hip,it was a bit hard and my hip ached
"""


def test_pe_eval_measures_pain_recall_and_the_pain_words_alone(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "pain.csv"
    path.write_text(_PAIN_FILE)
    report = evaluate_pe(RULES, load_answers(path)).to_json()
    pain = report["pain"]
    # Four answers with pain, all read as pain (f's "ached" is read mentioned, not strong).
    assert pain["with_pain"] == 4 and pain["recall"] == 1.0
    assert pain["by_class"]["strong"] == {"n": 2, "recall": 0.5}
    assert pain["by_class"]["none"] == {"n": 2, "recall": 1.0} and pain["false_alarms"] == 0
    assert pain["body_part"] == {"n": 4, "agree": 1.0}  # "knees" is "knee"
    # a, e and f have words left without their pain (c does not: it is all pain).
    alone = pain["pain_words_alone"]
    assert alone["pairs"] == 3 and alone["within_one"] == 1.0 and alone["skipped_off_topic"] == 1
    assert [m["id"] for m in report["pain_disagreements"]] == ["f"]
    assert main(["pe-eval", "--answers", str(path), "-i", "rules"]) == 0
    err = capsys.readouterr().err
    assert "pain: recall 100.0% of 4 with pain" in err and "pain words alone: 100.0% of 3" in err


def test_a_bad_pain_label_names_its_line(tmp_path: Path) -> None:
    path = tmp_path / "pain.csv"
    path.write_text("id,split,label,pain,body_part,text\na,p,3,some,,it hurt\n")
    with pytest.raises(InvalidDocument) as info:
        load_answers(path)
    problem = info.value.problems[0]
    assert (problem.line, problem.loc) == (2, "pain") and "'some' is not a pain level" in (
        problem.message
    )


def test_a_strong_pain_word_must_be_a_pain_cue(tmp_path: Path) -> None:
    from physio_dsl.perception._data import data_file

    text = data_file("lexicon.yaml").read_text(encoding="utf-8")
    bad = text.replace("strong_pain: [\n", "strong_pain: [\n  very hard,\n", 1)
    path = tmp_path / "lexicon.yaml"
    path.write_text(bad)
    with pytest.raises(InvalidDocument) as info:
        load_lexicon(path)
    assert "'very hard'" in str(info.value) and "is not a pain cue" in str(info.value)


def test_pe_json_carries_the_pain(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["pe", "-i", "rules", "--json", "sharp pain in my elbow"]) == 0
    (row,) = json.loads(capsys.readouterr().out)
    assert row["pain"] == "strong" and row["body_part"] == "elbow"


_ROOT = Path(__file__).resolve().parents[2] / "perception"


@pytest.mark.parametrize("name", ["pain_dev.csv", "pain_answers.csv"])
def test_pain_words_alone_move_no_development_answer_more_than_a_point(name: str) -> None:
    # Every answer labelled with pain carries, written by hand, the same answer without its
    # pain (the "without" column); the two readings may differ by a point at most.
    answers = [a for a in load_answers(_ROOT / name) if a.without is not None]
    assert len(answers) >= 28
    pairs = evaluate_pe(RULES, answers).pain_pairs
    assert len(pairs) == len(answers)
    moved = {
        p.answer.id: (p.score, p.without_score)
        for p in pairs
        if p.change is not None and p.change > 1.0
    }
    assert moved == {}
    # Written pairs with words left are read on both sides, not skipped as off-topic.
    both = [p for p in pairs if p.without and p.answer.label is not None]
    assert sum(p.change is not None for p in both) >= len(both) - 2

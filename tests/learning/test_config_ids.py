"""A policy config's train: cohort by id, as a plan's evaluate: cohort (issue 15 item 10)."""

from __future__ import annotations

import json

from physio_dsl.cli import main
from physio_dsl.compile.training import build_problem

CONFIG = """\
kind: policy
name: mine_q
state:
  features: [{kind: set}, {kind: tolerance}]
algorithm: {kind: q_learning, steps: 20000}
train:
  patients: [average_performer, low_performer]
  patterns: [linear, PATTERN]
"""


def test_ids_in_train_resolve_to_the_shipped_profiles(tmp_path):
    path = tmp_path / "mine.yaml"
    path.write_text(CONFIG.replace("PATTERN", "good_day"))
    assert main(["validate", str(path)]) == 0
    problem = build_problem(path)
    assert problem.model.patient_ids == ("low_performer", "average_performer")
    assert problem.model.pattern_ids == ("linear", "good_day")
    assert [p.name for p in problem.patient_refs] == [
        "average_performer.yaml",
        "low_performer.yaml",
    ]


def test_a_mistyped_id_is_a_positioned_error_with_a_suggestion(tmp_path, capsys):
    path = tmp_path / "mine.yaml"
    path.write_text(CONFIG.replace("PATTERN", "good_dya"))
    assert main(["validate", "--json", str(path)]) == 1
    problems = json.loads(capsys.readouterr().out)["problems"]
    assert [(p["line"], p["col"], p["loc"]) for p in problems] == [
        (8, 22, "train.patterns, item 2")
    ]
    assert problems[0]["message"].startswith("unknown pattern 'good_dya'; did you mean 'good_day'?")

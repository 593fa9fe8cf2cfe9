"""One vocabulary across the CLI, the TUI and report.md (issue 15, item 6).

Sessions are counted "per patient and daily pattern"; the difference is "instructed −
baseline reps"; the way a run was computed ("kernel path", "stepped path") is not shown; a
Borg CR10 score is put into words by the one table in :mod:`physio_dsl.schema.borg`.
"""

from __future__ import annotations

from pathlib import Path

import pytest
import typer.main
import yaml

import physio_dsl.cli.console as console_module
from physio_dsl.cli import app, main
from physio_dsl.report.markdown import report_markdown
from physio_dsl.schema.borg import BORG_ANCHORS, BORG_CR10, borg_words
from physio_dsl.session import wording as media

ROOT = Path(__file__).resolve().parents[1]
PLAN = ROOT / "plans" / "paper_uniform_10.yaml"
PER = "Sessions per patient and daily pattern"


def test_borg_words_from_the_one_table():
    assert borg_words(1.8) == "light"  # the TUI said "very light"; the profiles' band, "light"
    for score, words in BORG_ANCHORS:
        assert borg_words(score) == words
    assert [borg_words(x) for x in (0.2, 0.6, 1.4, 2.5, 3.6, 4.5, 6.0, 8.6)] == [
        "nothing at all",
        "very, very light",
        "very light",
        "light",
        "somewhat hard",
        "somewhat hard",
        "hard",
        "maximal",
    ]
    assert [w for _, w in BORG_CR10] == [w for _, w in BORG_ANCHORS]
    # The walkthrough and the TUI read the same table.
    assert media.borg_label is borg_words and media.BORG_CR10 is BORG_CR10


def test_the_cr10_scale_ends_are_written_once():
    # Every check of a score against the scale reads schema/borg.py; a module that writes
    # "0 <= x <= 10" (or a score typed Field(ge=0.0, le=10.0)) again fails here.
    import re

    import physio_dsl

    spelled = re.compile(r"\b0(\.0)? <= [\w.]+ <= 10(\.0)?\b|Field\(ge=0(\.0)?, le=10(\.0)?\b")
    root = Path(physio_dsl.__file__).parent
    found = [
        f"{path.relative_to(root)}:{n}"
        for path in root.rglob("*.py")
        if "twins" not in path.parts and "bench" not in path.parts  # independent on purpose
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1)
        if spelled.search(line)
    ]
    assert found == []
    from physio_dsl.schema.borg import BORG_MAX, BORG_MIN, on_borg_scale

    assert (BORG_MIN, BORG_MAX) == (BORG_CR10[0][0] - 0.25, BORG_CR10[-1][0]) == (0.0, 10.0)
    assert [on_borg_scale(x) for x in (0.0, 10.0, -0.01, 10.01, float("nan"))] == [
        True,
        True,
        False,
        False,
        False,
    ]


@pytest.mark.parametrize("path", sorted((ROOT / "patients").glob("*.yaml")), ids=lambda p: p.stem)
def test_shipped_profiles_answer_every_band_of_the_table_in_effort_words(path):
    """Issue 25, item 11: one Borg table for labels and simulated answers (a PE of 7.0 was
    "very hard" while the patient said "That was hard"), and effort answers without pain."""
    bands = yaml.safe_load(path.read_text())["answers"]
    assert [band["label"] for band in bands] == [words for _, words in BORG_CR10]
    answers = [a.lower() for band in bands for a in band["answers"]]
    assert not [a for a in answers if "pain" in a or "hurt" in a or "ache" in a]


def test_a_simulated_answer_is_from_the_band_the_robot_names():
    from physio_dsl.loader import load_document

    patient = load_document(ROOT / "patients" / "low_performer.yaml").model
    by_label = {band.label: band.answers for band in patient.answers}
    for score in [k / 20 for k in range(201)]:  # 0, 0.05, ..., 10
        assert patient.answers_for(score) == by_label[borg_words(score)], score
    assert "That was very hard" in patient.answers_for(7.0)[0]  # 7 is "very hard"
    assert patient.answers_for(6.0) == ["That was hard, my arm is tired.", "That was hard work."]


def test_an_answer_band_is_named_by_the_tables_words_only(tmp_path, capsys):
    text = (ROOT / "patients" / "low_performer.yaml").read_text()
    (tmp_path / "p.yaml").write_text(text.replace("label: very hard", "label: Very Hard"))
    assert main(["validate", str(tmp_path / "p.yaml")]) == 1
    err = capsys.readouterr().err
    assert "answers, item 8, label: label must be Borg CR10 words, got 'Very Hard'; did you " in err
    assert "mean 'very hard'?" in err
    # A profile written before (bands with up_to) still loads: up_to is ignored, with a
    # warning that says so.
    old = text.replace("  - label: light\n", "  - up_to: 2.5\n    label: light\n")
    (tmp_path / "p.yaml").write_text(old)
    assert main(["validate", str(tmp_path / "p.yaml")]) == 0
    err = capsys.readouterr().err
    line = old.splitlines().index("  - up_to: 2.5") + 1
    assert err.startswith(
        f"{tmp_path / 'p.yaml'}:{line}:5: warning: answers, item 4, up_to: up_to is no longer "
        "used (answer bands 4): each band is the Borg CR10 band its label names"
    )


def _help(command: str, option: str) -> str:
    click_app = typer.main.get_command(app)
    params = click_app.commands[command].params  # type: ignore[attr-defined]
    return next(p.help for p in params if option in getattr(p, "opts", ()))


def test_episodes_help_is_worded_alike():
    assert _help("sim", "--episodes") == PER + "."
    assert _help("eval", "--episodes").startswith(PER + " (default")
    assert _help("run", "--episodes").startswith(PER + " (default")


def test_eval_output_in_clinicians_words(jit, capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "200")
    monkeypatch.setattr(console_module, "_console", None)
    assert main(["eval", str(PLAN), "--policy", "heuristic", "--episodes", "2"]) == 0
    err = capsys.readouterr().err
    assert "2 sessions per patient and daily pattern, seed 0" in err
    assert "daily pattern" in err and "instructed − baseline reps" in err
    assert "over 3 patients × 6 daily patterns (" in err
    for old in ("instr - base", "kernel path", "stepped path", "cells", "per cell"):
        assert old not in err


def test_report_settings_say_per_patient_and_daily_pattern():
    from tests.test_report_text import BELOW

    text = report_markdown(BELOW)
    assert "- **Sessions simulated** per patient and daily pattern: " in text
    assert (
        "| tolerance | daily pattern | mean episode reward | instructed − baseline reps |" in text
    )
    assert "(tolerance × pattern)" not in text and "cell:" not in text


def test_what_names_a_yaml_file_is_written_once():
    # loader/yaml_source.py's YAML_SUFFIXES; a module that spells (".yaml", ".yml") again,
    # as six did, fails here.
    import re

    import physio_dsl

    spelled = re.compile(r"""\(\s*["']\.yaml["'],\s*["']\.yml["']\s*\)""")
    root = Path(physio_dsl.__file__).parent
    found = [
        f"{path.relative_to(root)}:{n}"
        for path in root.rglob("*.py")
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1)
        if spelled.search(line)
    ]
    assert found == ["loader/yaml_source.py:29"]

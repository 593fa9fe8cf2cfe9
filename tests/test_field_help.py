"""Field help (each field's docstring, editor help through the JSON Schema) comes from the
sources: recorded in ``field_help.json`` for a fast start, parsed when a source changed."""

from __future__ import annotations

from pathlib import Path

import pytest

from physio_dsl.schema import PatientProfile, PolicyConfig, field_help
from physio_dsl.schema.field_help import HELP_FILE, help_file_text, module_docstrings
from physio_dsl.schema.plan import ExercisePlan

SCHEMA = Path(field_help.__file__).parent


def test_the_help_file_matches_the_schema_sources() -> None:
    assert HELP_FILE.read_text(encoding="utf-8") == help_file_text(), (
        "physio_dsl/schema/field_help.json is stale: rewrite it with "
        'python -c "from physio_dsl.schema.field_help import write_help_file; write_help_file()"'
    )


def test_fields_are_described_by_the_string_under_them() -> None:
    # Copied by hand from the sources.
    assert PatientProfile.model_fields["tolerance"].description == (
        "Exertion tolerance group: ``low``, ``average`` or ``high`` (paper Table I)."
    )
    assert ExercisePlan.model_fields["phases"].description == (
        "The two phases, in order: [assistive, active] or [active, resistive]."
    )
    # A description the field's type gives (Slug's) is kept: the string under it is not used.
    assert ExercisePlan.model_fields["name"].description == (
        "Lower-case identifier: letters, digits and underscores, from a letter."
    )
    assert PolicyConfig.model_fields["reward"].description == (
        "Reward: inline, or a reward file relative to this config; default the paper's Eq. 2."
    )


def test_a_source_edited_since_the_file_was_written_is_parsed(tmp_path: Path) -> None:
    edited = tmp_path / "plan.py"
    edited.write_text(
        "class Plan:\n    name: str\n    '''Edited help,\n       on two lines.'''\n    n: int\n",
        encoding="utf-8",
    )
    assert module_docstrings("physio_dsl.schema.plan", str(edited)) == {
        "Plan": {"name": "Edited help,\non two lines."}
    }


def test_an_unchanged_source_is_read_from_the_file(monkeypatch: pytest.MonkeyPatch) -> None:
    source = SCHEMA / "robot.py"
    recorded = field_help._recorded_help()["physio_dsl.schema.robot"]
    marked = {"source": recorded["source"], "classes": {"RobotSpec": {"name": "from the file"}}}
    monkeypatch.setattr(field_help, "_recorded", {"physio_dsl.schema.robot": marked})
    assert module_docstrings("physio_dsl.schema.robot", str(source)) == marked["classes"]
    # A stale digest: the source decides.
    stale = {"source": "0" * 32, "classes": marked["classes"]}
    monkeypatch.setattr(field_help, "_recorded", {"physio_dsl.schema.robot": stale})
    parsed = module_docstrings("physio_dsl.schema.robot", str(source))
    assert parsed["RobotSpec"]["name"] == "Identifier of the robot, e.g. ``ari``."


def test_an_unreadable_source_has_no_help(tmp_path: Path) -> None:
    assert module_docstrings("physio_dsl.schema.plan", str(tmp_path / "missing.py")) == {}
    broken = tmp_path / "broken.py"
    broken.write_text("class (:\n", encoding="utf-8")
    assert module_docstrings("physio_dsl.schema.plan", str(broken)) == {}

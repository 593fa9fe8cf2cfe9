"""The exercise catalogue: shipped YAML, schema, validation and its import discipline."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from physio_dsl.errors import InvalidDocument
from physio_dsl.loader import validate_paths
from physio_dsl.perception import default_catalogue, load_catalogue
from physio_dsl.schema.export import json_schemas, render_schema

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = ROOT / "perception" / "exercises.yaml"


def test_shipped_catalogue_is_the_built_in_default() -> None:
    assert load_catalogue(SHIPPED) == default_catalogue()
    # Every exercise of the SPAR study, under the ids its labels use.
    assert set(default_catalogue().exercises) == {
        "abduction",
        "flexion",
        "rotation",
        "internal_rotation",
        "pendulum",
        "trap_row",
        "bent_over_row",
    }


def test_shipped_catalogue_points_editors_at_its_schema() -> None:
    first = SHIPPED.read_text(encoding="utf-8").splitlines()[0]
    assert first == "# yaml-language-server: $schema=../schemas/exercise_catalogue.schema.json"


def test_perception_folder_validates() -> None:
    report = validate_paths([ROOT / "perception"])
    assert report.ok, [p.format() for p in report.problems]
    assert any(f.endswith("exercises.yaml") for f in report.files)


def test_exported_schema_is_up_to_date() -> None:
    on_disk = (ROOT / "schemas" / "exercise_catalogue.schema.json").read_text(encoding="utf-8")
    body = json_schemas()["exercise_catalogue"]
    assert on_disk == render_schema(body)
    sensing = body["$defs"]["ExerciseSensing"]["properties"]
    assert sensing["axis"]["enum"] == ["auto", "x", "y", "z"]
    assert "principal component" in sensing["axis"]["description"]


def _invalid(tmp_path: Path, text: str) -> list[str]:
    path = tmp_path / "cat.yaml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(InvalidDocument) as info:
        load_catalogue(path)
    return [p.format() for p in info.value.problems]


def test_bad_values_are_reported_with_file_line_and_field(tmp_path: Path) -> None:
    problems = _invalid(
        tmp_path,
        "kind: exercise_catalogue\nid: mine\nexercises:\n  abduction:\n    sensor: elbow\n"
        "    peaks:\n      min_prominence: -3\n",
    )
    assert any(
        p.startswith(f"{tmp_path / 'cat.yaml'}:5:13: exercises.abduction.sensor:") for p in problems
    ), problems
    assert any(":7:23: exercises.abduction.peaks.min_prominence:" in p for p in problems)


def test_unknown_key_suggests_the_right_one(tmp_path: Path) -> None:
    problems = _invalid(
        tmp_path,
        "kind: exercise_catalogue\nid: mine\nexercises:\n  flexion:\n    sensor: wrist\n"
        "    axes: auto\n",
    )
    assert any("unknown field 'axes'; did you mean 'axis'?" in p for p in problems), problems


def test_rep_durations_must_be_ordered(tmp_path: Path) -> None:
    problems = _invalid(
        tmp_path,
        "kind: exercise_catalogue\nid: mine\nexercises:\n  flexion:\n    sensor: wrist\n"
        "    peaks:\n      min_rep_duration_s: 5\n      max_rep_duration_s: 2\n",
    )
    assert any(
        "max_rep_duration_s (2.0) must be above min_rep_duration_s (5.0)" in p for p in problems
    ), problems


def test_schema_import_loads_no_numeric_libraries() -> None:
    code = (
        "import sys, json; import physio_dsl.schema, physio_dsl.loader; "
        "print(json.dumps([m for m in ('numpy', 'scipy', 'numba', 'torch') if m in sys.modules]))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert json.loads(out.stdout) == []


def test_exertion_interpreter_needs_no_scipy() -> None:
    code = (
        "import sys; from physio_dsl.perception import interpret_exertion; "
        "r = interpret_exertion('That felt fine.'); print(r.score, 'scipy' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["3.0", "False"]

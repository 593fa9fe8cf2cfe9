"""Patients and patterns named by the user: one rule for physio sim and the walkthrough."""

from __future__ import annotations

from pathlib import Path

import pytest

from physio_dsl.errors import InvalidDocument, PhysioError
from physio_dsl.loader import find_patient, find_pattern, load_plan
from physio_dsl.loader.lookup import pick_patients, pick_patterns
from physio_dsl.session import cohort

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def bundle():
    return load_plan(ROOT / "plans" / "early_mobility.yaml")  # low and average patients only


def test_ids_tolerances_and_files_name_the_same_patient(bundle):
    low = find_patient(bundle, "low_performer")
    assert find_patient(bundle, "low") is low
    from_file = find_patient(bundle, str(ROOT / "patients" / "high_performer.yaml"))
    assert from_file.id == "high_performer"  # a file need not be in the cohort
    assert pick_patients(bundle, "low") == [low] == [cohort.find_patient(bundle, "low")]
    assert cohort.find_patient(bundle, None) is bundle.patients[0]
    assert pick_patients(bundle, None) == list(bundle.patients)


def test_patterns_by_id_or_file(bundle):
    linear = find_pattern(bundle, "linear")
    assert pick_patterns(bundle, "linear") == [linear] == [cohort.find_pattern(bundle, "linear")]
    good = find_pattern(bundle, str(ROOT / "patients" / "patterns" / "good_day.yaml"))
    assert good.id == "good_day"


@pytest.mark.parametrize(
    ("kind", "key", "message"),
    [
        ("patient", "high_performer", "no patient 'high_performer' in the plan's cohort"),
        ("patient", "nobody.yaml", "patient file not found: 'nobody.yaml'"),
        ("patient", "some/where", "patient file not found"),
        ("pattern", "rainy_day", "no pattern 'rainy_day' in the plan's cohort"),
        ("pattern", "rainy_day.yml", "pattern file not found"),
    ],
)
def test_unknown_names_are_clear_errors_everywhere(bundle, kind, key, message):
    for find in (
        {"patient": find_patient, "pattern": find_pattern}[kind],
        {"patient": cohort.find_patient, "pattern": cohort.find_pattern}[kind],
        {"patient": pick_patients, "pattern": pick_patterns}[kind],
    ):
        with pytest.raises(PhysioError, match=message):
            find(bundle, key)


def test_a_file_of_the_wrong_kind_or_shape_is_refused(bundle, tmp_path):
    with pytest.raises(InvalidDocument):
        find_pattern(bundle, str(ROOT / "patients" / "low_performer.yaml"))
    short = tmp_path / "short.yaml"
    short.write_text(
        "kind: pattern\nid: short\ncurve: {kind: per_set, values: [1.0, 1.0]}\n",
        encoding="utf-8",
    )
    for find in (find_pattern, cohort.find_pattern):
        with pytest.raises(PhysioError, match="per-set values but the plan has 18 sets"):
            find(bundle, str(short))

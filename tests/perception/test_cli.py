"""The perception commands end to end: physio reps, reps-eval, pe and pe-eval."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

from physio_dsl.cli import main
from physio_dsl.perception.synthetic import SyntheticSet, synthesize, write_logged_folder


def _run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(list(args))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_reps_json_on_a_logged_data_folder(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    truth = synthesize(SyntheticSet("abduction", 5, seed=21, partial_reps=1))
    folder = write_logged_folder(truth, tmp_path / "Logged Data")
    code, out, err = _run(capsys, "reps", str(folder), "--exercise", "abduction", "--json")
    assert code == 0
    data = json.loads(out)
    assert data["reps"] == 5 and len(data["rep_times_s"]) == 5
    assert data["sensor"] == "upper_arm" and data["axis"] == "auto"
    assert data["duration_s"] == pytest.approx(truth.series["upper_arm"][0][-1], abs=0.01)
    assert "abduction: 5 rep(s)" in err


def test_reps_with_a_catalogue_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    truth = synthesize(SyntheticSet("flexion", 3, seed=22))
    folder = write_logged_folder(truth, tmp_path / "set")
    cat = tmp_path / "cat.yaml"
    cat.write_text(
        "kind: exercise_catalogue\nid: mine\nexercises:\n  lift:\n    sensor: upper_arm\n"
    )
    code, out, _ = _run(
        capsys, "reps", str(folder), "-e", "lift", "--catalogue", str(cat), "--json"
    )
    assert code == 0 and json.loads(out)["reps"] == 3
    code, _, err = _run(capsys, "reps", str(folder), "-e", "flexion", "--catalogue", str(cat))
    assert code == 1 and "unknown exercise 'flexion' in catalogue 'mine' (known: lift)" in err


def test_reps_on_the_stationary_recording(
    stationary_csv: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, _ = _run(capsys, "reps", str(stationary_csv), "--exercise", "rotation", "--json")
    assert code == 0 and json.loads(out)["reps"] == 0


def test_reps_eval_json(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = _run(capsys, "reps-eval", "--count", "6", "--seed", "3", "--json")
    assert code == 0
    data = json.loads(out)
    assert data["n"] == 6 and data["seed"] == 3
    assert data["accuracy"] == pytest.approx(data["exact"] / 6)
    assert "synthetic sets" in err


def test_reps_eval_min_accuracy_fails_loudly(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = _run(
        capsys,
        "reps-eval",
        "--count",
        "3",
        "--min-accuracy",
        "1.0",
        "--catalogue",
        str(_strict_catalogue()),
    )
    assert code == 1 and "below --min-accuracy" in err


def _strict_catalogue() -> Path:
    # Impossible thresholds: no peak is ever a repetition, so the evaluation must fail.
    path = Path(__file__).parent / "data" / "impossible_catalogue.yaml"
    return path


def test_pe_json_per_text(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = _run(capsys, "pe", "That felt fine.", "What time is it?", "--json")
    assert code == 0
    from physio_dsl.perception.embed import available

    source = "embed" if available() else "rules"
    assert json.loads(out) == [
        {
            "text": "That felt fine.",
            "score": 3.0,
            "evidence": ["'fine' (neutral) = 3"],
            "source": source,
            "pain": "none",
            "body_part": None,
        },
        {
            "text": "What time is it?",
            "score": None,
            "evidence": [],
            "source": source,
            "pain": "none",
            "body_part": None,
        },
    ]
    assert "off-topic" in err


def test_pe_eval_json(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = _run(capsys, "pe-eval", "--json")
    assert code == 0
    data = json.loads(out)
    assert set(data) >= {"all", "dev", "held_out", "disagreements"}
    assert data["all"]["within_one"] >= 0.85
    assert "held_out" in err


def test_reps_without_scipy_names_the_extra(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    truth = synthesize(SyntheticSet("abduction", 2, seed=5))
    folder = write_logged_folder(truth, tmp_path / "set")
    monkeypatch.setitem(sys.modules, "scipy.signal", None)  # import scipy.signal fails
    code, _, err = _run(capsys, "reps", str(folder), "--exercise", "abduction")
    assert code == 1
    assert "pip install 'physio-dsl[perception]'" in err and "Traceback" not in err

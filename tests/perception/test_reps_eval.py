"""``reps-eval DIR``: scoring a folder of labelled recordings, on SPAR dev and synthetic sets.

The SPAR recordings are real Apple Watch wrist recordings (50 Hz, 20 repetitions a set,
cropped so they start and end in motion); only ``dev/`` is read here, never ``holdout/``.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from physio_dsl.cli.commands import app
from physio_dsl.errors import PhysioError
from physio_dsl.perception.reps_eval import evaluate_labelled, load_labels
from physio_dsl.perception.synthetic import SyntheticSet, synthesize, write_logged_folder

# CI clones the repo next to the shared folder: <clone>/../shared/data/spar/dev.
SPAR_DEV = Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "spar" / "dev"


@pytest.fixture
def spar_dev() -> Path:
    """The SPAR development recordings; skips when the shared folder is absent."""
    if not (SPAR_DEV / "labels.csv").is_file():
        pytest.skip(f"SPAR dev recordings not found at {SPAR_DEV}")
    return SPAR_DEV


def test_spar_dev_figures(spar_dev: Path) -> None:
    report = evaluate_labelled(spar_dev)
    summary = report.to_json()
    # All 19 sets are counted now that the catalogue holds every SPAR exercise; the 15 of
    # the paper's three exercises keep their figures (14 exact, all within one).
    assert summary["n"] == 19
    assert not [s for s in summary["sets"] if "skipped" in s]
    by = summary["by_exercise"]
    assert by["abduction"]["exact"] == 5 and by["flexion"]["exact"] == 5
    assert by["rotation"]["exact"] >= 4 and by["rotation"]["within_1"] == 5
    three = [by[e] for e in ("abduction", "flexion", "rotation")]
    assert sum(b["exact"] for b in three) >= 14 and sum(b["within_1"] for b in three) == 15
    # All 19: 16 exact and 18 within one (S03_PEN_L, a circle, counts 18).
    assert summary["exact"] >= 16 and summary["within_1"] >= 18


def test_spar_dev_timing_is_plausible(spar_dev: Path) -> None:
    from physio_dsl.perception import count_reps, load_recording

    result = count_reps(load_recording(spar_dev / "S03_ER_R.csv"), "rotation")
    assert result.reps == 20
    # Subject 3 moved fast: about 1.1 s a repetition.
    assert result.seconds_per_rep == pytest.approx(1.12, abs=0.1)
    for rep in result.timing:
        assert rep.start_s <= rep.peak_s <= rep.end_s
    peaks = [r.peak_s for r in result.timing]
    assert peaks == sorted(peaks)


def test_reps_eval_dir_on_spar_dev(spar_dev: Path) -> None:
    result = CliRunner().invoke(app, ["reps-eval", str(spar_dev), "--json"])
    assert result.exit_code == 0, result.output
    start = result.stdout.index("{")
    data = json.loads(result.stdout[start:])
    assert data["n"] == 19 and data["within_1"] >= 18


def _labelled_folder(tmp_path: Path) -> Path:
    rows = ["file,exercise,true_reps,comment"]
    for i, (exercise, reps) in enumerate([("abduction", 3), ("flexion", 5), ("rotation", 4)]):
        amp = 50.0 if exercise == "rotation" else 100.0
        spec = SyntheticSet(exercise, reps, seed=30 + i, amplitude_deg=amp)
        write_logged_folder(synthesize(spec), tmp_path / f"set{i}")
        rows.append(f"set{i},{exercise},{reps},x")
    rows.append("set0,abduction,4,a wrong label on purpose")
    rows.append("missing.csv,squat,3,not in the catalogue")
    (tmp_path / "labels.csv").write_text("\n".join(rows) + "\n", encoding="utf-8")
    return tmp_path


def test_labelled_folder_is_scored_per_exercise(tmp_path: Path) -> None:
    summary = evaluate_labelled(_labelled_folder(tmp_path)).to_json()
    assert summary["n"] == 4 and summary["exact"] == 3 and summary["within_1"] == 4
    assert summary["mean_abs_error"] == 0.25
    assert summary["by_exercise"]["abduction"] == {
        "n": 2,
        "exact": 1,
        "within_1": 2,
        "exact_rate": 0.5,
        "within_1_rate": 1.0,
        "mean_abs_error": 0.5,
        "mean_error": -0.5,
    }
    assert summary["sets"][-1]["skipped"] == "exercise not in the catalogue"


def test_reps_eval_dir_prints_the_table_and_min_accuracy(tmp_path: Path) -> None:
    folder = _labelled_folder(tmp_path)
    result = CliRunner().invoke(app, ["reps-eval", str(folder)])
    assert result.exit_code == 0, result.output
    assert "abduction" in result.output and "1/2" in result.output
    assert "miss: set0 (abduction) counted 3, true 4" in result.output
    assert "skipped: missing.csv (squat)" in result.output
    failed = CliRunner().invoke(app, ["reps-eval", str(folder), "--min-accuracy", "0.9"])
    assert failed.exit_code == 1


def test_labels_need_the_three_columns(tmp_path: Path) -> None:
    (tmp_path / "labels.csv").write_text("file,reps\na.csv,3\n", encoding="utf-8")
    with pytest.raises(PhysioError, match="missing column"):
        load_labels(tmp_path)
    with pytest.raises(PhysioError, match="not found"):
        load_labels(tmp_path / "nowhere")
    (tmp_path / "labels.csv").write_text("file,exercise,true_reps\na,abduction,x\n", "utf-8")
    with pytest.raises(PhysioError, match="not a whole number"):
        load_labels(tmp_path)


def test_spar_dev_counts_hold_at_200_hz_in_a_rotated_frame(spar_dev: Path) -> None:
    import numpy as np

    from physio_dsl.perception import count_reps, load_recording
    from physio_dsl.perception.imu import ImuSeries
    from physio_dsl.perception.recording import Recording

    rng = np.random.default_rng(0)
    for file, exercise, _ in load_labels(spar_dev):
        if exercise not in ("abduction", "flexion", "rotation"):
            continue
        series = load_recording(spar_dev / file).series[0]
        q, r = np.linalg.qr(rng.normal(size=(3, 3)))
        turn = q * np.sign(np.diag(r))  # a random rotation or reflection of the frame
        t = np.arange(0.0, series.time_s[-1], 1 / 200)
        gyro = np.stack([np.interp(t, series.time_s, series.gyro[:, j]) for j in range(3)], 1)
        accel = np.stack([np.interp(t, series.time_s, series.accel[:, j]) for j in range(3)], 1)
        fast = Recording(file, (ImuSeries(file, file, t, gyro @ turn.T, accel @ turn.T),))
        at_50 = count_reps(load_recording(spar_dev / file), exercise).reps
        assert count_reps(fast, exercise).reps == at_50, file

"""Counting every kind of movement and measuring its range of motion, against the truth the
synthetic generator keeps (angles it drew, not what the counter computes), the real
stationary x-IMU3 recording and the SPAR dev recordings (skipped when absent)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from physio_dsl.errors import InvalidDocument
from physio_dsl.perception import count_reps, default_catalogue, load_catalogue, load_recording
from physio_dsl.perception.imu import ImuSeries
from physio_dsl.perception.orientation import estimate_orientation
from physio_dsl.perception.recording import Recording
from physio_dsl.perception.reps_eval import evaluate_labelled
from physio_dsl.perception.rom import range_about_axis
from physio_dsl.perception.synthetic import EXERCISE_KINDS, SyntheticSet, synthesize

SPAR7_DEV = Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "spar7" / "dev"
_AMPLITUDE = {
    "abduction": 120.0,
    "flexion": 130.0,
    "rotation": 55.0,
    "internal_rotation": 55.0,
    "pendulum": 35.0,
    "trap_row": 70.0,
    "bent_over_row": 70.0,
}


def _recording(spec: SyntheticSet) -> tuple[Recording, list[float]]:
    truth = synthesize(spec)
    place = default_catalogue().exercises[spec.exercise].sensor
    t, gyro, accel = truth.series[place]
    return Recording("s", (ImuSeries("s", place, t, gyro, accel),)), truth.rep_range_deg


@pytest.mark.parametrize("exercise", sorted(EXERCISE_KINDS))
@pytest.mark.parametrize(
    "settings",
    [
        {"rep_s": 3.0},  # rest before and after, holds and pauses
        {"rep_s": 1.5, "hold_s": 0.0, "pause_s": 0.1, "edge_rest": False},  # cropped in motion
        {"rep_s": 2.5, "fatigue": 0.3, "rate_hz": 50.0},  # a shrinking range at 50 Hz
    ],
)
def test_every_kind_of_movement_is_counted_and_measured(
    exercise: str, settings: dict[str, float]
) -> None:
    for seed in (1, 2):
        spec = SyntheticSet(exercise, 7, seed=seed, amplitude_deg=_AMPLITUDE[exercise], **settings)
        recording, truth = _recording(spec)
        result = count_reps(recording, exercise)
        assert result.reps == 7, (exercise, settings, seed)
        # A turn the recording's edge cut short is measured on what was seen; the others
        # are within 5 degrees of the range the generator drew.
        whole = [(m.range_deg, r) for m, r in zip(result.motion, truth, strict=True) if not m.cut]
        assert len(whole) >= 6
        np.testing.assert_allclose([m for m, _ in whole], [r for _, r in whole], atol=5.0)


def test_range_trend_shows_the_shrinking_range_the_set_was_drawn_with() -> None:
    spec = SyntheticSet("abduction", 12, seed=4, amplitude_deg=140.0, fatigue=0.3, rep_s=2.5)
    recording, truth = _recording(spec)
    rom = count_reps(recording, "abduction").rom
    assert rom is not None and rom.reps == 12
    # The truth's own least-squares slope and thirds, computed here from the drawn ranges.
    slope = float(np.polyfit(np.arange(12), truth, 1)[0])
    assert slope < -2.0
    assert rom.slope_deg_per_rep == pytest.approx(slope, abs=0.5)
    change = float(np.mean(truth[-4:]) - np.mean(truth[:4]))
    assert rom.change_deg == pytest.approx(change, abs=4.0)
    assert rom.change_fraction is not None and rom.change_fraction < -0.15
    assert rom.range_mean_deg == pytest.approx(float(np.mean(truth)), abs=3.0)


def test_peak_speed_and_duration_follow_the_drawn_movement() -> None:
    spec = SyntheticSet("flexion", 5, seed=3, amplitude_deg=100.0, rep_s=2.0, hold_s=0.0)
    truth = synthesize(spec)
    t, gyro, accel = truth.series["upper_arm"]
    result = count_reps(Recording("s", (ImuSeries("s", "upper_arm", t, gyro, accel),)), "flexion")
    speeds = [m.peak_speed_dps for m in result.motion]
    # The 2 Hz low-pass trims the peak a little; the truth is the drawn angle's derivative.
    np.testing.assert_allclose(speeds, truth.rep_peak_speed_dps, rtol=0.12)
    for motion, (start, end) in zip(result.motion, truth.rep_spans_s, strict=True):
        assert motion.duration_s >= 0.8 * (end - start)


def test_stationary_real_recording_has_no_range_of_motion(stationary_csv: Path) -> None:
    recording = load_recording(stationary_csv)
    for exercise in default_catalogue().exercises:
        result = count_reps(recording, exercise)
        assert result.reps == 0 and result.motion == [] and result.rom is None
        assert result.recording_range_deg < 1.0, (exercise, result.recording_range_deg)
    series = recording.series[0]
    rate = series.sample_rate_hz
    gyro = series.gyro - np.median(series.gyro, axis=0)
    quaternion = estimate_orientation(gyro, series.accel, rate).quaternion
    window = int(2 * rate)  # any two seconds, about any axis, as if it were a repetition
    for axis in np.eye(3):
        for start in range(0, quaternion.shape[0] - window, window // 2):
            assert range_about_axis(quaternion, axis, start, start + window) < 1.0


def test_json_reports_motion_and_the_set_range() -> None:
    spec = SyntheticSet("rotation", 4, seed=2, amplitude_deg=60.0)
    recording, _ = _recording(spec)
    data = count_reps(recording, "rotation").to_json()
    assert len(data["motion"]) == 4
    assert set(data["motion"][0]) == {"range_deg", "peak_speed_dps", "duration_s", "cut"}
    assert set(data["rom"]) >= {"range_mean_deg", "range_sd_deg", "slope_deg_per_rep"}
    assert data["polarity"] in {"edges", "rest_level"}


def test_unknown_counting_method_is_a_positioned_error(tmp_path: Path) -> None:
    path = tmp_path / "cat.yaml"
    path.write_text(
        "kind: exercise_catalogue\nid: mine\nexercises:\n  swing:\n    sensor: wrist\n"
        "    counting: spirals\n",
        encoding="utf-8",
    )
    with pytest.raises(InvalidDocument) as info:
        load_catalogue(path)
    problems = [p.format() for p in info.value.problems]
    assert any(":6:15: exercises.swing.counting:" in p for p in problems), problems


# --- The SPAR recordings of all seven exercises (dev only, never holdout) ---


@pytest.fixture
def spar7_dev() -> Path:
    """The seven-exercise SPAR development recordings; skips when absent."""
    if not (SPAR7_DEV / "labels.csv").is_file():
        pytest.skip(f"SPAR dev recordings not found at {SPAR7_DEV}")
    return SPAR7_DEV


def test_spar7_dev_floors(spar7_dev: Path) -> None:
    summary = evaluate_labelled(spar7_dev).to_json()
    assert summary["n"] == 70 and not [s for s in summary["sets"] if "skipped" in s]
    by = summary["by_exercise"]
    # Floors measured on dev (docs/exercises.md); each exercise has 10 sets of 20.
    floors = {
        "abduction": (9, 10),
        "flexion": (10, 10),
        "rotation": (8, 10),
        "internal_rotation": (8, 10),
        "pendulum": (3, 9),
        "trap_row": (8, 10),
        "bent_over_row": (9, 10),
    }
    for exercise, (exact, within_1) in floors.items():
        assert by[exercise]["exact"] >= exact, exercise
        assert by[exercise]["within_1"] >= within_1, exercise
    # 55 of 70 exact (48 before repetitions cut by an edge were measured on their whole
    # side), 69 within one.
    assert summary["exact"] >= 55
    assert summary["within_1"] >= 69


def test_spar7_dev_ranges_are_consistent_across_repetitions(spar7_dev: Path) -> None:
    # No truth for the angles: a set of 20 alike repetitions must give alike ranges, and a
    # lift must move through more than the rows and circles do.
    means = {}
    for exercise, file in (("abduction", "S01_ABD_L.csv"), ("pendulum", "S01_PEN_L.csv")):
        rom = count_reps(load_recording(spar7_dev / file), exercise).rom
        assert rom is not None and rom.reps >= 18
        assert rom.range_sd_deg < 0.25 * rom.range_mean_deg
        means[exercise] = rom.range_mean_deg
    assert means["abduction"] > 2 * means["pendulum"]

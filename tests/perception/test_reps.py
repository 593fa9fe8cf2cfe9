"""Repetition counting against synthetic sets whose true counts and times are known."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from physio_dsl.errors import PhysioError
from physio_dsl.perception import count_reps, default_catalogue, load_recording
from physio_dsl.perception.imu import ImuSeries
from physio_dsl.perception.recording import Recording
from physio_dsl.perception.reps import _counting_signal, count_series, typical_rep
from physio_dsl.perception.reps_eval import evaluate_reps
from physio_dsl.perception.synthetic import SyntheticSet, synthesize, write_logged_folder
from physio_dsl.schema.perception import ExerciseSensing


def _series(spec: SyntheticSet, placement: str) -> Recording:
    t, gyro, accel = synthesize(spec).series[placement]
    return Recording("synthetic", (ImuSeries("synthetic", placement, t, gyro, accel),))


def _count(spec: SyntheticSet, placement: str | None = None) -> int:
    cat = default_catalogue()
    place = placement or cat.exercises[spec.exercise].sensor
    return count_reps(_series(spec, place), spec.exercise, cat).reps


@pytest.mark.parametrize("exercise", ["abduction", "flexion", "rotation"])
@pytest.mark.parametrize("reps", [1, 4, 10])
def test_counts_clean_sets_exactly(exercise: str, reps: int) -> None:
    amplitude = 50.0 if exercise == "rotation" else 100.0
    spec = SyntheticSet(exercise, reps, seed=reps, amplitude_deg=amplitude)
    assert _count(spec) == reps


def test_rep_times_match_the_true_peaks(tmp_path: Path) -> None:
    spec = SyntheticSet("flexion", 6, seed=11, rep_s=3.0, hold_s=1.0, pause_s=1.5)
    truth = synthesize(spec)
    folder = write_logged_folder(truth, tmp_path / "set")
    result = count_reps(load_recording(folder), "flexion")
    assert result.reps == 6
    np.testing.assert_allclose(result.rep_times_s, truth.rep_times_s, atol=0.4)
    assert result.sensor == "upper_arm" and result.device.startswith("Upper Arm ")


def test_count_does_not_depend_on_how_the_sensor_was_strapped_on() -> None:
    # The seed changes the random strap orientation (and the noise); the motion stays.
    counts = {_count(SyntheticSet("abduction", 7, seed=s, noise_dps=2.0)) for s in range(8)}
    assert counts == {7}


def test_partial_reps_are_not_counted_but_reported() -> None:
    spec = SyntheticSet("abduction", 5, seed=4, partial_reps=2, amplitude_deg=140.0)
    truth = synthesize(spec)
    result = count_reps(_series(spec, "upper_arm"), "abduction")
    assert result.reps == 5
    partial = [r.time_s for r in result.rejected if r.reason == "partial"]
    # A partial rep smaller than min_prominence is not even a candidate; any reported one
    # must be one of the true partial reps.
    assert partial
    for time in partial:
        assert min(abs(time - p) for p in truth.partial_times_s) < 0.5


def _without_drift_handling(exercise: str) -> ExerciseSensing:
    spec = default_catalogue().exercises[exercise]
    off = spec.drift.model_copy(update={"remove_bias": False, "highpass_hz": 0.0})
    return spec.model_copy(update={"drift": off})


def test_drift_handling_keeps_the_rest_level_flat() -> None:
    spec = SyntheticSet("flexion", 8, seed=5, bias_dps=3.0, drift_dps=0.3, pause_s=2.0)
    assert _count(spec) == 8
    t, gyro, accel = synthesize(spec).series["upper_arm"]
    series = ImuSeries("s", "d", t, gyro, accel)
    rate = series.sample_rate_hz
    edge = int(rate)
    for sensing, flat in (
        (default_catalogue().exercises["flexion"], True),
        (_without_drift_handling("flexion"), False),
    ):
        _, y, _, _ = _counting_signal(series, sensing)
        # The arm rests at the start and at the end: the angle should be back where it was.
        gap = abs(float(np.median(y[-edge:]) - np.median(y[:edge])))
        assert (gap < 10.0) is flat, gap


def test_drift_handling_can_change_the_count() -> None:
    spec = SyntheticSet(
        "rotation",
        8,
        seed=10,
        amplitude_deg=35.0,
        bias_dps=4.0,
        drift_dps=0.4,
        pause_s=2.0,
        rep_s=4.0,
    )
    t, gyro, accel = synthesize(spec).series["wrist"]
    series = ImuSeries("s", "d", t, gyro, accel)
    assert count_series(series, default_catalogue().exercises["rotation"]).reps == 8
    assert count_series(series, _without_drift_handling("rotation")).reps != 8


def test_noise_tremor_and_dropped_samples() -> None:
    spec = SyntheticSet(
        "rotation",
        9,
        seed=6,
        amplitude_deg=45.0,
        noise_dps=4.0,
        tremor_dps=6.0,
        dropped=0.02,
        rate_hz=50.0,
    )
    assert _count(spec) == 9


def test_zero_reps_when_only_fidgeting() -> None:
    spec = SyntheticSet("abduction", 0, seed=7, noise_dps=3.0, tremor_dps=5.0, drift_dps=0.2)
    assert _count(spec) == 0


def test_stationary_real_recording_gives_zero(stationary_csv: Path) -> None:
    recording = load_recording(stationary_csv)
    for exercise in ("abduction", "flexion", "rotation"):
        result = count_reps(recording, exercise)
        assert result.reps == 0 and result.rep_times_s == []
        assert result.duration_s == pytest.approx(7.3, abs=0.1)


def test_fixed_sensor_axis_counts_only_along_that_axis() -> None:
    spec = SyntheticSet("abduction", 5, seed=8, wobble=0.0, noise_dps=0.5)
    t, gyro, accel = synthesize(spec).series["upper_arm"]
    # Put the whole motion on the sensor's z axis.
    axis = gyro.mean(axis=0) * 0 + np.linalg.svd(gyro - gyro.mean(0))[2][0]
    along = gyro @ axis
    on_z = np.zeros_like(gyro)
    on_z[:, 2] = along
    base = default_catalogue().exercises["abduction"]
    series = ImuSeries("s", "d", t, on_z, accel)
    assert count_series(series, base.model_copy(update={"axis": "z"})).reps == 5
    assert count_series(series, base.model_copy(update={"axis": "x"})).reps == 0


def test_accelerometer_signal_counts_lifts_but_not_external_rotation() -> None:
    base = default_catalogue().exercises["abduction"]
    tilt = base.model_copy(
        update={
            "signal": "accelerometer",
            "peaks": base.peaks.model_copy(update={"min_prominence": 0.2}),
        }
    )
    lift = SyntheticSet("abduction", 6, seed=9, amplitude_deg=110.0)
    t, gyro, accel = synthesize(lift).series["upper_arm"]
    assert count_series(ImuSeries("s", "d", t, gyro, accel), tilt).reps == 6
    # Turning about the vertical does not change the tilt against gravity.
    turn = SyntheticSet("rotation", 6, seed=9, amplitude_deg=60.0)
    t, gyro, accel = synthesize(turn).series["wrist"]
    assert count_series(ImuSeries("s", "d", t, gyro, accel), tilt).reps == 0


def test_typical_rep_ignores_partial_candidates() -> None:
    assert typical_rep(np.array([100.0, 30.0, 25.0])) == 100.0
    assert typical_rep(np.array([110.0, 100.0, 90.0, 70.0, 20.0])) == 95.0


def test_too_low_sample_rate_is_a_clear_error() -> None:
    spec = replace(SyntheticSet("abduction", 3, seed=1), rate_hz=50.0)
    t, gyro, accel = synthesize(spec).series["upper_arm"]
    slow = ImuSeries("slow.csv", "d", t[::10], gyro[::10], accel[::10])
    with pytest.raises(PhysioError, match="slow.csv: sample rate 5.0 Hz is too low"):
        count_series(slow, default_catalogue().exercises["abduction"])


def test_unknown_exercise_names_the_known_ones() -> None:
    spec = SyntheticSet("abduction", 1, seed=1)
    with pytest.raises(PhysioError, match=r"unknown exercise 'squat'.*abduction, flexion"):
        count_reps(_series(spec, "upper_arm"), "squat")


def test_evaluation_reaches_the_target_and_is_deterministic() -> None:
    first = evaluate_reps(n=30, seed=123)
    again = evaluate_reps(n=30, seed=123)
    assert [t.counted for t in first.trials] == [t.counted for t in again.trials]
    assert first.accuracy >= 0.9
    summary = first.to_json()
    assert summary["n"] == 30 and set(summary["by_exercise"]) == {
        "abduction",
        "flexion",
        "rotation",
    }
    assert summary["median_timing_error_s"] < 0.3
    # Different seeds draw different sets.
    other = evaluate_reps(n=30, seed=124)
    assert [t.spec for t in other.trials] != [t.spec for t in first.trials]

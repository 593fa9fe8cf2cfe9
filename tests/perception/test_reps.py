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
        bias_dps=8.0,
        drift_dps=1.0,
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
    # Turning about the vertical does not change the tilt against gravity. (A slow turn: a
    # fast one shakes the accelerometer with the forearm's own acceleration.)
    turn = SyntheticSet("rotation", 6, seed=9, amplitude_deg=60.0, rep_s=6.0)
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
        "internal_rotation",
        "pendulum",
        "trap_row",
        "bent_over_row",
    }
    assert summary["median_timing_error_s"] < 0.3
    # Different seeds draw different sets.
    other = evaluate_reps(n=30, seed=124)
    assert [t.spec for t in other.trials] != [t.spec for t in first.trials]


# --- Real-data behaviour on synthetic sets: fast movers, 50 Hz, cropped sets, any frame ---


def _transformed(spec: SyntheticSet, matrix: np.ndarray) -> Recording:
    """The exercise's IMU with its samples seen through ``matrix`` (a rotation or mirror)."""
    place = default_catalogue().exercises[spec.exercise].sensor
    t, gyro, accel = synthesize(spec).series[place]
    return Recording("s", (ImuSeries("s", place, t, gyro @ matrix.T, accel @ matrix.T),))


def _random_rotation(rng: np.random.Generator) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def _fast(exercise: str, seed: int, rate: float = 50.0, edge_rest: bool = False) -> SyntheticSet:
    # About 1 s a repetition, no hold, hardly a pause: 120 degrees each way peaks near
    # 600 deg/s, as the fastest SPAR subjects.
    return SyntheticSet(
        exercise,
        15,
        seed=seed,
        rate_hz=rate,
        amplitude_deg=50.0 if exercise == "rotation" else 120.0,
        rep_s=1.0,
        hold_s=0.0,
        pause_s=0.1,
        edge_rest=edge_rest,
        bias_dps=2.0,
        noise_dps=2.0,
    )


@pytest.mark.parametrize("exercise", ["abduction", "flexion", "rotation"])
@pytest.mark.parametrize("rate", [50.0, 100.0, 400.0])
def test_fast_reps_cropped_in_motion_are_counted_exactly(exercise: str, rate: float) -> None:
    spec = _fast(exercise, seed=int(rate), rate=rate)
    t, gyro, _ = synthesize(spec).series[default_catalogue().exercises[exercise].sensor]
    assert float(np.abs(gyro[: int(rate)]).max()) > 100.0  # no still lead-in to lean on
    assert _count(spec) == 15


@pytest.mark.parametrize("exercise", ["abduction", "flexion", "rotation"])
def test_rotated_frames_give_the_same_count(exercise: str) -> None:
    rng = np.random.default_rng(42)
    for seed in range(4):
        spec = _fast(exercise, seed, edge_rest=seed % 2 == 0)
        recording = _transformed(spec, _random_rotation(rng))
        assert count_reps(recording, exercise).reps == 15


@pytest.mark.parametrize("exercise", ["abduction", "flexion", "rotation"])
def test_mirrored_arm_gives_the_same_count(exercise: str) -> None:
    # The other arm moves as a mirror image: one axis changes sign (and the frame may be
    # rotated too).
    rng = np.random.default_rng(7)
    for seed in range(4):
        mirror = np.diag([1.0, 1.0, 1.0])
        mirror[seed % 3, seed % 3] = -1.0
        spec = SyntheticSet(exercise, 6, seed=seed, rate_hz=50.0, rep_s=2.0)
        left = count_reps(_transformed(spec, mirror @ _random_rotation(rng)), exercise)
        right = count_reps(_transformed(spec, np.eye(3)), exercise)
        assert left.reps == right.reps == 6


def test_per_rep_timing_matches_the_synthetic_truth() -> None:
    for spec in (
        SyntheticSet("abduction", 6, seed=3, rep_s=2.5, hold_s=0.4, pause_s=1.0),
        _fast("rotation", seed=5),
    ):
        truth = synthesize(spec)
        result = count_reps(
            _series(spec, default_catalogue().exercises[spec.exercise].sensor), spec.exercise
        )
        assert result.reps == spec.reps
        starts = [r.start_s for r in result.timing]
        peaks = [r.peak_s for r in result.timing]
        ends = [r.end_s for r in result.timing]
        np.testing.assert_allclose(peaks, truth.rep_times_s, atol=0.15)
        # The movement starts and ends at the low point; the 5% crossing is a little inside.
        tolerance = 0.25 * spec.rep_s
        np.testing.assert_allclose(starts, [a for a, _ in truth.rep_spans_s], atol=tolerance)
        np.testing.assert_allclose(ends, [b for _, b in truth.rep_spans_s], atol=tolerance)
        assert all(a < p < b for a, p, b in zip(starts, peaks, ends, strict=True))
        spacing = float(np.mean(np.diff(truth.rep_times_s)))
        assert result.seconds_per_rep == pytest.approx(spacing, abs=0.05)
        assert result.reps_per_minute == pytest.approx(60.0 / spacing, rel=0.03)


def test_json_has_repetitions_and_pace() -> None:
    spec = SyntheticSet("flexion", 4, seed=2, rep_s=2.0, pause_s=1.0)
    data = count_reps(_series(spec, "upper_arm"), "flexion").to_json()
    assert len(data["repetitions"]) == 4
    assert set(data["repetitions"][0]) == {"start_s", "peak_s", "end_s"}
    assert data["pace"]["reps_per_minute"] > 10 and data["pace"]["mean_s_per_rep"] > 1.0
    empty = count_reps(
        _series(SyntheticSet("flexion", 0, seed=2), "upper_arm"), "flexion"
    ).to_json()
    assert empty["repetitions"] == [] and empty["pace"]["reps_per_minute"] is None


def test_rest_at_the_edges_is_not_a_cut_repetition() -> None:
    # Upside down, a still rest looks like a raised arm; it must never add a repetition.
    for seed in range(6):
        spec = SyntheticSet("abduction", 5, seed=seed, rep_s=1.5, hold_s=0.0, pause_s=0.2)
        assert _count(spec) == 5


# --- Repetitions cut by the recording's edge, and circles that are not round ---


def _cut_rise_angle(reps: int, rate: float = 100.0) -> np.ndarray:
    """``reps`` repetitions of a 60° turn, each a slow rise (0.7 of the 2 s period, a raised
    cosine), a quick fall (0.2) and a short low hold (0.1), sampled at ``rate``; the
    recording starts 60% of the way up the first rise and ends 0.1 period after the last
    hold. So every peak and every descent is whole, but the first rise is only 35% there
    (21°), and the first top is 0.28 period (0.56 s) from the start."""
    period, rise, fall, amp = 2.0, 0.7, 0.2, 60.0
    start, end = 0.6 * rise, reps + 0.1
    p = np.mod(start + np.arange(0.0, (end - start) * period, 1.0 / rate) / period, 1.0)
    up = amp * 0.5 * (1.0 - np.cos(np.pi * p / rise))
    down = amp * 0.5 * (1.0 + np.cos(np.pi * (p - rise) / fall))
    return np.where(p < rise, up, np.where(p < rise + fall, down, 0.0))


def test_a_first_repetition_whose_rise_was_cut_off_counts() -> None:
    # Its recorded rise (21°) is below half the typical repetition (60°), but its descent
    # is whole: a repetition the recording started late into, not a partial one.
    from physio_dsl.perception.reps import _find

    rate = 100.0
    z = _cut_rise_angle(8, rate)
    found = _find(z, default_catalogue().exercises["rotation"], rate, period=2.0)
    tops = found.index[found.keep] / rate
    np.testing.assert_allclose(tops, 0.56 + 2.0 * np.arange(8), atol=0.02)
    np.testing.assert_allclose(found.prominence[found.keep], 60.0, atol=0.1)
    # Seen backwards, the same set ends while the limb still rises: the last one counts.
    back = _find(z[::-1].copy(), default_catalogue().exercises["rotation"], rate, period=2.0)
    assert int(back.keep.sum()) == 8


def test_an_off_round_circle_counts_every_turn() -> None:
    # A circle whose radius dips to a fifth of its size once a turn, for a tenth of the
    # turn: the phase keeps turning through the dip, so each turn is whole.
    rate, period, turns = 100.0, 1.5, 12
    t = np.arange(0.0, turns * period, 1.0 / rate)
    phase = 2.0 * np.pi * t / period
    dip = np.exp(-0.5 * ((np.mod(phase, 2.0 * np.pi) - np.pi) / (0.1 * np.pi)) ** 2)
    radius = 20.0 * (1.0 - 0.8 * dip)
    path = np.stack([radius * np.cos(phase), radius * np.sin(phase)], axis=1)
    gyro = np.zeros((t.shape[0], 3))
    gyro[:, :2] = np.gradient(path, t, axis=0)
    accel = np.tile([0.0, 0.0, 1.0], (t.shape[0], 1))
    series = ImuSeries("circle", "d", t, gyro, accel)
    assert count_series(series, default_catalogue().exercises["pendulum"]).reps == turns

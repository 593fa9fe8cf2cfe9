"""Logged-data folders: one folder per device, matched to the upper-arm and wrist sensors."""

from __future__ import annotations

from pathlib import Path

import pytest

from physio_dsl.errors import PhysioError
from physio_dsl.perception import RecordingError, count_reps, default_catalogue, load_recording
from physio_dsl.perception.recording import placement_of
from physio_dsl.perception.synthetic import SyntheticSet, synthesize, write_inertial_csv


def _device(root: Path, name: str, spec: SyntheticSet, placement: str) -> None:
    t, gyro, accel = synthesize(spec).series[placement]
    (root / name).mkdir(parents=True)
    write_inertial_csv(root / name / "Inertial.csv", t, gyro, accel, start_us=19_150_794)
    (root / name / "Battery.csv").write_text("Timestamp (us),Percentage (%)\n1,99\n")


def test_each_exercise_reads_its_own_sensor(tmp_path: Path) -> None:
    # Different counts on the two devices show which one each exercise reads.
    _device(tmp_path, "Upper Arm 673B204B (USB)", SyntheticSet("abduction", 4, seed=1), "upper_arm")
    _device(
        tmp_path,
        "Wrist 65A1B2C3 (USB)",
        SyntheticSet("rotation", 7, seed=2, amplitude_deg=60),
        "wrist",
    )
    recording = load_recording(tmp_path)
    assert recording.devices == ["Upper Arm 673B204B (USB)", "Wrist 65A1B2C3 (USB)"]
    assert count_reps(recording, "abduction").reps == 4
    result = count_reps(recording, "rotation")
    assert result.reps == 7 and result.device == "Wrist 65A1B2C3 (USB)"


def test_serial_numbers_are_mapped_by_the_catalogue(tmp_path: Path) -> None:
    _device(tmp_path, "x-IMU3 673B204B (UDP)", SyntheticSet("flexion", 3, seed=3), "upper_arm")
    _device(
        tmp_path,
        "x-IMU3 65A1B2C3 (UDP)",
        SyntheticSet("rotation", 5, seed=4, amplitude_deg=60),
        "wrist",
    )
    recording = load_recording(tmp_path)
    with pytest.raises(PhysioError, match="no device is marked as the upper arm sensor"):
        count_reps(recording, "flexion")
    cat = default_catalogue().model_copy(
        update={"devices": {"673B204B": "upper_arm", "65a1b2c3": "wrist"}}
    )
    assert count_reps(recording, "flexion", cat).reps == 3
    assert count_reps(recording, "rotation", cat).reps == 5


def test_a_device_folder_or_a_single_file_is_the_needed_sensor(tmp_path: Path) -> None:
    _device(tmp_path, "x-IMU3 673B204B (UDP)", SyntheticSet("flexion", 6, seed=5), "upper_arm")
    folder = tmp_path / "x-IMU3 673B204B (UDP)"
    assert count_reps(load_recording(folder), "flexion").reps == 6
    assert count_reps(load_recording(folder / "Inertial.csv"), "flexion").reps == 6


def test_a_single_file_named_for_the_other_sensor_is_refused(tmp_path: Path) -> None:
    _device(tmp_path, "Wrist 65A1B2C3 (USB)", SyntheticSet("flexion", 2, seed=6), "wrist")
    with pytest.raises(PhysioError, match="no device is marked as the upper arm sensor"):
        count_reps(load_recording(tmp_path), "abduction")


def test_two_devices_at_one_placement_is_ambiguous(tmp_path: Path) -> None:
    spec = SyntheticSet("flexion", 2, seed=7)
    _device(tmp_path, "Wrist A (USB)", spec, "wrist")
    _device(tmp_path, "Wrist B (USB)", spec, "wrist")
    with pytest.raises(PhysioError, match="more than one device looks like the wrist"):
        count_reps(load_recording(tmp_path), "rotation")


def test_folder_without_inertial_files(tmp_path: Path) -> None:
    (tmp_path / "notes.txt").write_text("nothing here")
    with pytest.raises(RecordingError) as info:
        load_recording(tmp_path)
    assert "no Inertial.csv here" in info.value.problems[0].format()


def test_missing_path(tmp_path: Path) -> None:
    with pytest.raises(RecordingError) as info:
        load_recording(tmp_path / "nope")
    assert (
        info.value.problems[0].format() == f"{tmp_path / 'nope'}:1:1: -: file or folder not found"
    )


def test_malformed_device_file_is_named_in_the_error(tmp_path: Path) -> None:
    _device(tmp_path, "Upper Arm 1 (USB)", SyntheticSet("flexion", 2, seed=8), "upper_arm")
    bad = tmp_path / "Wrist 2 (USB)"
    bad.mkdir()
    (bad / "Inertial.csv").write_text("")
    with pytest.raises(RecordingError) as info:
        load_recording(tmp_path)
    assert info.value.problems[0].file == str(bad / "Inertial.csv")


@pytest.mark.parametrize(
    ("name", "placement"),
    [
        ("Upper Arm 673B204B (USB)", "upper_arm"),
        ("upper_arm", "upper_arm"),
        ("Wrist 65A1B2C3 (UDP)", "wrist"),
        ("x-IMU3 673B204B (UDP)", None),
        ("Wrister", None),
    ],
)
def test_placement_from_device_names(name: str, placement: str | None) -> None:
    assert placement_of(name) == placement

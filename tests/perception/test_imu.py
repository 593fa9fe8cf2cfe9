"""Reading x-IMU3 Inertial.csv files: the real layout, and every malformed case's message."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from physio_dsl.cli import main
from physio_dsl.perception import RecordingError, read_inertial_csv, write_inertial_csv
from physio_dsl.perception.imu import INERTIAL_HEADER

ROWS = [
    "1000,0.1,0.2,0.3,0.01,0.02,0.99",
    "21000,0.4,0.5,0.6,0.02,0.03,0.98",
    "41000,0.7,0.8,0.9,0.03,0.04,0.97",
]


def _write(tmp_path: Path, text: str, name: str = "Inertial.csv") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def _error(path: Path) -> str:
    with pytest.raises(RecordingError) as info:
        read_inertial_csv(path)
    assert len(info.value.problems) == 1
    return info.value.problems[0].format()


def test_reads_the_real_stationary_recording(stationary_csv: Path) -> None:
    series = read_inertial_csv(stationary_csv)
    n_lines = len(stationary_csv.read_text().splitlines())
    assert series.n_samples == n_lines - 1
    assert series.sample_rate_hz == pytest.approx(50.0, rel=0.01)
    assert series.duration_s == pytest.approx(7.3, abs=0.1)
    # At rest the accelerometer reads about 1 g in total and the gyroscope about nothing.
    assert np.linalg.norm(series.accel, axis=1).mean() == pytest.approx(1.0, abs=0.01)
    assert np.abs(series.gyro).mean() < 0.5


def test_round_trip_keeps_values_and_relative_times(tmp_path: Path) -> None:
    rng = np.random.default_rng(3)
    t = np.arange(50) / 100.0
    gyro = rng.normal(size=(50, 3)) * 30
    accel = rng.normal(size=(50, 3))
    path = tmp_path / "Inertial.csv"
    write_inertial_csv(path, t, gyro, accel, start_us=123_456_789)
    assert path.read_text().splitlines()[0] == INERTIAL_HEADER
    series = read_inertial_csv(path)
    np.testing.assert_allclose(series.time_s, t, atol=1e-6)
    np.testing.assert_allclose(series.gyro, gyro, atol=1e-6)
    np.testing.assert_allclose(series.accel, accel, atol=1e-6)


def test_columns_are_found_by_name_in_any_order(tmp_path: Path) -> None:
    names = INERTIAL_HEADER.split(",")
    order = [0, 4, 5, 6, 1, 2, 3]
    lines = [",".join(names[i] for i in order)]
    for row in ROWS:
        values = row.split(",")
        lines.append(",".join(values[i] for i in order))
    series = read_inertial_csv(_write(tmp_path, "\n".join(lines) + "\n"))
    assert series.gyro[1].tolist() == [0.4, 0.5, 0.6]
    assert series.accel[2].tolist() == [0.03, 0.04, 0.97]


def test_missing_column_is_named(tmp_path: Path) -> None:
    header = INERTIAL_HEADER.replace(",Gyroscope Y (deg/s)", "")
    rows = [",".join(r.split(",")[:2] + r.split(",")[3:]) for r in ROWS]
    path = _write(tmp_path, "\n".join([header, *rows]) + "\n")
    message = _error(path)
    assert message.startswith(f"{path}:1:")
    assert "Gyroscope Y (deg/s)" in message and "missing column" in message


def test_text_in_a_number_names_line_and_column(tmp_path: Path) -> None:
    rows = list(ROWS)
    rows[1] = "21000,0.4,abc,0.6,0.02,0.03,0.98"
    path = _write(tmp_path, "\n".join([INERTIAL_HEADER, *rows]) + "\n")
    # Line 3 of the file; "abc" starts at character 11.
    assert _error(path) == f"{path}:3:11: Gyroscope Y (deg/s): 'abc' is not a number"


def test_empty_value_is_reported(tmp_path: Path) -> None:
    rows = list(ROWS)
    rows[2] = "41000,0.7,0.8,0.9,0.03,,0.97"
    path = _write(tmp_path, "\n".join([INERTIAL_HEADER, *rows]) + "\n")
    assert _error(path).startswith(f"{path}:4:24: Accelerometer Y (g): empty value")


def test_not_a_finite_number(tmp_path: Path) -> None:
    rows = list(ROWS)
    rows[0] = "1000,nan,0.2,0.3,0.01,0.02,0.99"
    path = _write(tmp_path, "\n".join([INERTIAL_HEADER, *rows]) + "\n")
    assert _error(path) == f"{path}:2:6: Gyroscope X (deg/s): 'nan' is not a finite number"


def test_empty_file(tmp_path: Path) -> None:
    path = _write(tmp_path, "")
    assert _error(path).startswith(f"{path}:1:1: -: the file is empty")


def test_header_only(tmp_path: Path) -> None:
    path = _write(tmp_path, INERTIAL_HEADER + "\n")
    assert _error(path) == f"{path}:2:1: -: no samples: the file has a header but no data rows"


def test_non_monotonic_timestamps_name_both_lines(tmp_path: Path) -> None:
    rows = [*ROWS, "31000,0.1,0.1,0.1,0.0,0.0,1.0"]
    path = _write(tmp_path, "\n".join([INERTIAL_HEADER, *rows]) + "\n")
    message = _error(path)
    assert message.startswith(f"{path}:5:1: Timestamp (us): timestamp 31000 is not after")
    assert "41000 on line 4" in message


def test_repeated_timestamp_is_not_monotonic(tmp_path: Path) -> None:
    rows = [ROWS[0], ROWS[0].replace("0.1,", "0.5,", 1)]
    path = _write(tmp_path, "\n".join([INERTIAL_HEADER, *rows]) + "\n")
    assert ":3:1: Timestamp (us): timestamp 1000 is not after" in _error(path)


def test_short_row(tmp_path: Path) -> None:
    rows = [ROWS[0], "21000,0.4,0.5"]
    path = _write(tmp_path, "\n".join([INERTIAL_HEADER, *rows]) + "\n")
    assert _error(path).startswith(f"{path}:3:14: ")
    assert "expected 7 comma-separated values, found 3" in _error(path)


def test_data_without_header(tmp_path: Path) -> None:
    path = _write(tmp_path, "\n".join(ROWS) + "\n")
    message = _error(path)
    assert message.startswith(f"{path}:1:1: Timestamp (us): missing columns")
    assert "the first line must be the header" in message


def test_binary_file(tmp_path: Path) -> None:
    path = tmp_path / "Inertial.csv"
    path.write_bytes(b"\x00\x01\x02")
    assert "not a text file" in _error(path)


@pytest.mark.parametrize(
    "text",
    [
        "",
        INERTIAL_HEADER + "\n",
        INERTIAL_HEADER + "\n1000,0.1,x,0.3,0.01,0.02,0.99\n",
        INERTIAL_HEADER + "\n" + ROWS[1] + "\n" + ROWS[0] + "\n",
        "Timestamp (us),Gyroscope X (deg/s)\n1,2\n",
    ],
)
def test_cli_reports_malformed_files_without_traceback(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str
) -> None:
    path = _write(tmp_path, text)
    code = main(["reps", str(path), "--exercise", "abduction"])
    err = capsys.readouterr().err
    assert code == 1
    assert "Traceback" not in err
    assert err.startswith(f"{path}:")  # FILE:LINE:COL: COLUMN: MESSAGE

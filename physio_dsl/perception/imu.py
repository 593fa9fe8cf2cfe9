"""Read and write x-IMU3 ``Inertial.csv`` files: timestamps, gyroscope and accelerometer.

The x-IMU3 software logs one ``Inertial.csv`` per device with exactly this header::

    Timestamp (us),Gyroscope X (deg/s),Gyroscope Y (deg/s),Gyroscope Z (deg/s),
    Accelerometer X (g),Accelerometer Y (g),Accelerometer Z (g)

Every problem in a file is reported as ``FILE:LINE:COL: COLUMN: MESSAGE`` (1-based line and
character column), never as a traceback.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidDocument, Problem

__all__ = [
    "INERTIAL_COLUMNS",
    "INERTIAL_HEADER",
    "MAX_FILE_BYTES",
    "ImuSeries",
    "RecordingError",
    "read_inertial_csv",
    "write_inertial_csv",
]

INERTIAL_COLUMNS: tuple[str, ...] = (
    "Timestamp (us)",
    "Gyroscope X (deg/s)",
    "Gyroscope Y (deg/s)",
    "Gyroscope Z (deg/s)",
    "Accelerometer X (g)",
    "Accelerometer Y (g)",
    "Accelerometer Z (g)",
)
INERTIAL_HEADER = ",".join(INERTIAL_COLUMNS)

# Ten minutes at the x-IMU3's fastest inertial rate is about 40 MB; refuse far bigger files
# rather than exhausting the robot's memory.
MAX_FILE_BYTES = 512 << 20


class RecordingError(InvalidDocument):
    """A recording that cannot be read; each problem names the file, line and column."""


def _problem(file: str, line: int, col: int, column: str, message: str) -> RecordingError:
    return RecordingError([Problem(file, line, col, column, message)])


@dataclass(frozen=True, eq=False)
class ImuSeries:
    """One device's inertial samples, as logged (timestamps need not be evenly spaced)."""

    source: str
    """The file the samples came from, as shown to the user."""
    device: str
    """The device's name: its logged-data folder name, or the file name."""
    time_s: NDArray[np.float64]
    """Sample times in seconds from the first sample, strictly increasing."""
    gyro: NDArray[np.float64]
    """Angular velocity, shape ``(n, 3)``, degrees per second, sensor axes x, y, z."""
    accel: NDArray[np.float64]
    """Acceleration, shape ``(n, 3)``, in g, sensor axes x, y, z."""

    @property
    def n_samples(self) -> int:
        """Number of samples."""
        return int(self.time_s.shape[0])

    @property
    def duration_s(self) -> float:
        """Time from the first to the last sample, in seconds."""
        return float(self.time_s[-1] - self.time_s[0]) if self.n_samples else 0.0

    @property
    def sample_rate_hz(self) -> float:
        """Median sample rate in Hz (robust to the odd dropped packet)."""
        if self.n_samples < 2:
            return 0.0
        return float(1.0 / np.median(np.diff(self.time_s)))


def _column_offsets(line: str) -> list[int]:
    """1-based character column where each comma-separated field starts."""
    offsets = [1]
    for i, ch in enumerate(line):
        if ch == ",":
            offsets.append(i + 2)
    return offsets


def _read_text(path: Path, shown: str) -> str:
    try:
        if path.is_dir():
            raise _problem(shown, 1, 1, "-", "this is a folder, not an Inertial.csv file")
        size = path.stat().st_size
        if size > MAX_FILE_BYTES:
            raise _problem(shown, 1, 1, "-", f"the file is larger than {MAX_FILE_BYTES >> 20} MiB")
        raw = path.read_bytes()
    except FileNotFoundError:
        raise _problem(shown, 1, 1, "-", "file not found") from None
    except OSError as exc:
        raise _problem(shown, 1, 1, "-", f"cannot read the file: {exc.strerror or exc}") from None
    if b"\x00" in raw:
        raise _problem(shown, 1, 1, "-", "this is not a text file (it contains binary data)")
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise _problem(
            shown, line, 1, "-", f"the file is not UTF-8 text (bad byte at offset {exc.start})"
        ) from None


def _header_indexes(header: str, shown: str) -> list[int]:
    """Index of each required column in the header, or a problem naming what is missing."""
    names = [name.strip() for name in header.split(",")]
    offsets = _column_offsets(header)
    seen: dict[str, int] = {}
    for i, name in enumerate(names):
        if name in seen:
            raise _problem(
                shown, 1, offsets[i], name, f"column '{name}' appears twice in the header"
            )
        seen[name] = i
    missing = [name for name in INERTIAL_COLUMNS if name not in seen]
    if missing:
        looks_numeric = all(_is_number(n) for n in names if n)
        hint = (
            "the first line must be the header"
            if looks_numeric
            else f"the header has {', '.join(repr(n) for n in names)}"
        )
        listed = ", ".join(f"'{m}'" for m in missing)
        raise _problem(
            shown,
            1,
            len(header) + 1 if not looks_numeric else 1,
            missing[0],
            f"missing column{'s' if len(missing) > 1 else ''} {listed} ({hint}; an x-IMU3 "
            f"Inertial.csv starts with: {INERTIAL_HEADER})",
        )
    return [seen[name] for name in INERTIAL_COLUMNS]


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def read_inertial_csv(
    path: Path | str, *, display: str | None = None, device: str = ""
) -> ImuSeries:
    """Read one x-IMU3 ``Inertial.csv`` file.

    Args:
        path: The file.
        display: How to name the file in error messages (default: the path as given).
        device: The device's name (default: the parent folder's name).

    Returns:
        The samples, with times in seconds from the first sample.

    Raises:
        RecordingError: for an empty file, a missing column, a value that is not a finite
            number, a short row or a timestamp that does not increase; the problem names the
            file, the line, the character column and the CSV column.
    """
    path = Path(path)
    shown = display or str(path)
    text = _read_text(path, shown)
    lines = text.splitlines()
    if not lines or not lines[0].strip():
        raise _problem(
            shown, 1, 1, "-", f"the file is empty (expected the header {INERTIAL_HEADER})"
        )
    indexes = _header_indexes(lines[0], shown)
    n_fields = len(lines[0].split(","))
    values: list[list[float]] = []
    line_numbers: list[int] = []
    for number, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue  # a trailing blank line is harmless
        fields = line.split(",")
        offsets = _column_offsets(line)
        if len(fields) < n_fields:
            raise _problem(
                shown,
                number,
                len(line) + 1,
                INERTIAL_COLUMNS[min(len(fields), len(INERTIAL_COLUMNS) - 1)],
                f"expected {n_fields} comma-separated values, found {len(fields)}",
            )
        row: list[float] = []
        for name, index in zip(INERTIAL_COLUMNS, indexes, strict=True):
            raw = fields[index].strip()
            try:
                value = float(raw)
            except ValueError:
                message = (
                    f"{raw!r} is not a number" if raw else "empty value where a number is expected"
                )
                raise _problem(shown, number, offsets[index], name, message) from None
            if not math.isfinite(value):
                raise _problem(
                    shown, number, offsets[index], name, f"{raw!r} is not a finite number"
                )
            row.append(value)
        if values and row[0] <= values[-1][0]:
            raise _problem(
                shown,
                number,
                offsets[indexes[0]],
                INERTIAL_COLUMNS[0],
                f"timestamp {fields[indexes[0]].strip()} is not after the previous one "
                f"({_format_us(values[-1][0])} on line {line_numbers[-1]}): timestamps must "
                "increase",
            )
        values.append(row)
        line_numbers.append(number)
    if not values:
        raise _problem(shown, 2, 1, "-", "no samples: the file has a header but no data rows")
    if len(values) < 2:
        raise _problem(shown, 2, 1, "-", "only one sample: at least two are needed")
    data = np.asarray(values, dtype=np.float64)
    stamps = data[:, 0]
    return ImuSeries(
        source=shown,
        device=device or path.parent.name or path.stem,
        time_s=(stamps - stamps[0]) * 1e-6,
        gyro=np.ascontiguousarray(data[:, 1:4]),
        accel=np.ascontiguousarray(data[:, 4:7]),
    )


def _format_us(value: float) -> str:
    return str(int(value)) if float(value).is_integer() else repr(value)


def write_inertial_csv(
    path: Path | str,
    time_s: NDArray[np.float64],
    gyro: NDArray[np.float64],
    accel: NDArray[np.float64],
    *,
    start_us: int = 0,
) -> None:
    """Write samples as an x-IMU3 ``Inertial.csv`` (integer microseconds, six decimals).

    Args:
        path: The file to write (its folder must exist).
        time_s: Sample times in seconds, increasing.
        gyro: Angular velocity, shape ``(n, 3)``, degrees per second.
        accel: Acceleration, shape ``(n, 3)``, g.
        start_us: Timestamp of ``time_s == 0`` (the device clock rarely starts at zero).
    """
    stamps = start_us + np.round(np.asarray(time_s) * 1e6).astype(np.int64)
    rows = [INERTIAL_HEADER]
    for stamp, g, a in zip(stamps, gyro, accel, strict=True):
        rows.append(f"{stamp},{g[0]:.6f},{g[1]:.6f},{g[2]:.6f},{a[0]:.6f},{a[1]:.6f},{a[2]:.6f}")
    Path(path).write_text("\n".join(rows) + "\n", encoding="utf-8")

"""A recording: the ``Inertial.csv`` of one or more x-IMU3 devices, and which is which.

The x-IMU3 software logs a folder per device, named ``<device name> <serial> (<link>)``,
e.g. ``x-IMU3 673B204B (UDP)/Inertial.csv``. A device is matched to a sensor placement
(``upper_arm`` or ``wrist``) by the catalogue's ``devices`` table, or by its name when the
device was named after its placement (``Upper Arm 673B204B (USB)``).
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from ..errors import PhysioError
from .imu import ImuSeries, _problem, read_inertial_csv

__all__ = ["INERTIAL_FILE", "Recording", "load_recording", "placement_of"]

INERTIAL_FILE = "Inertial.csv"
_PLACEMENT_WORDS: dict[str, tuple[str, ...]] = {
    "upper_arm": ("upper_arm", "upperarm", "upper"),
    "wrist": ("wrist", "forearm"),
}


@dataclass(frozen=True)
class Recording:
    """The inertial data of every device in one exercise set."""

    path: str
    """The file or folder the recording was read from, as shown to the user."""
    series: tuple[ImuSeries, ...]
    """One entry per device, in folder-name order."""

    @property
    def devices(self) -> list[str]:
        """The devices' names."""
        return [s.device for s in self.series]

    def for_sensor(self, sensor: str, devices: Mapping[str, str] | None = None) -> ImuSeries:
        """The series of the device worn at ``sensor`` (``upper_arm`` or ``wrist``).

        Args:
            sensor: The placement wanted.
            devices: Part of a device name (e.g. its serial) -> placement.

        Raises:
            PhysioError: when no device, or more than one, is at that placement.
        """
        if len(self.series) == 1:
            only = self.series[0]
            found = placement_of(only.device, devices)
            if found is None or found == sensor:
                # A single file is taken to be the sensor the exercise needs.
                return only
        matches = [s for s in self.series if placement_of(s.device, devices) == sensor]
        if len(matches) == 1:
            return matches[0]
        names = ", ".join(f"'{d}'" for d in self.devices)
        if not matches:
            raise PhysioError(
                f"{self.path}: no device is marked as the {sensor.replace('_', ' ')} sensor "
                f"(devices: {names}); name the device after its placement or map its serial "
                f"in the catalogue's 'devices:' table, e.g. devices: {{673B204B: {sensor}}}"
            )
        raise PhysioError(
            f"{self.path}: more than one device looks like the {sensor.replace('_', ' ')} "
            f"sensor ({', '.join(repr(s.device) for s in matches)}); list them in the "
            "catalogue's 'devices:' table"
        )


def _words(name: str) -> str:
    return "_" + re.sub(r"[^a-z0-9]+", "_", name.lower()).strip("_") + "_"


def placement_of(device: str, devices: Mapping[str, str] | None = None) -> str | None:
    """The placement a device name stands for, or ``None`` when it does not say.

    Args:
        device: The device's name, e.g. ``Wrist 65A1B2C3 (USB)``.
        devices: Part of a device name (e.g. its serial) -> placement; checked first.
    """
    lowered = device.lower()
    for key, placement in (devices or {}).items():
        if key.lower() in lowered:
            return placement
    words = _words(device)
    found = {
        placement
        for placement, keys in _PLACEMENT_WORDS.items()
        if any(f"_{key}_" in words for key in keys)
    }
    return found.pop() if len(found) == 1 else None


def load_recording(path: Path | str) -> Recording:
    """Read a recording: one ``Inertial.csv`` file, or an x-IMU3 logged-data folder.

    A folder may hold ``Inertial.csv`` itself (one device) or one sub-folder per device,
    each with its ``Inertial.csv`` (other files the x-IMU3 software writes are ignored).

    Raises:
        RecordingError: when a file is missing or malformed (naming file, line and column).
    """
    path = Path(path)
    shown = str(path)
    if not path.exists():
        raise _problem(shown, 1, 1, "-", "file or folder not found")
    if path.is_file():
        device = path.parent.name if path.name == INERTIAL_FILE else path.stem
        return Recording(shown, (read_inertial_csv(path, display=shown, device=device),))
    direct = path / INERTIAL_FILE
    if direct.is_file():
        return Recording(shown, (read_inertial_csv(direct, device=path.resolve().name),))
    try:
        folders = sorted(p for p in path.iterdir() if (p / INERTIAL_FILE).is_file())
    except OSError as exc:
        raise _problem(shown, 1, 1, "-", f"cannot list the folder: {exc.strerror or exc}") from None
    if not folders:
        raise _problem(
            shown,
            1,
            1,
            "-",
            f"no {INERTIAL_FILE} here: expected an x-IMU3 logged-data folder (one folder per "
            f"device, each with {INERTIAL_FILE}) or an {INERTIAL_FILE} file",
        )
    return Recording(
        shown, tuple(read_inertial_csv(f / INERTIAL_FILE, device=f.name) for f in folders)
    )

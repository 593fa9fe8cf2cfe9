"""Shared fixtures: the real x-IMU3 recording in the shared data folder, synthetic sets."""

from __future__ import annotations

from pathlib import Path

import pytest

# CI clones the repo next to the shared folder: <clone>/../shared/data/ximu3.
SHARED_XIMU3 = Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "ximu3"
STATIONARY = SHARED_XIMU3 / "Inertial_stationary.csv"


@pytest.fixture
def stationary_csv() -> Path:
    """The real 50 Hz stationary x-IMU3 recording (0 reps); skips when it is absent."""
    if not STATIONARY.is_file():
        pytest.skip(f"shared x-IMU3 recording not found at {STATIONARY}")
    return STATIONARY

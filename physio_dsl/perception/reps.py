"""Count an exercise set's repetitions as peaks along the exercise's dominant axis.

The steps (each set in the exercise catalogue): pick the exercise's IMU; resample to an even
grid; remove the gyroscope bias; low-pass; project onto the dominant axis (the first
principal component unless the catalogue names a sensor axis); integrate to an angle and
high-pass away the drift that is left; orient so repetitions rise from the resting level;
find peaks (scipy.signal) with a minimum prominence, spacing and width; drop partial
repetitions, whose prominence is well below the median repetition's.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import PhysioError
from ..schema.perception import ExerciseCatalogue, ExerciseSensing
from .catalogue import default_catalogue, exercise_sensing
from .imu import ImuSeries
from .recording import Recording
from .signal import (
    dominant_axis,
    highpass,
    integrate,
    lowpass,
    orient_upwards,
    resample_uniform,
    scipy_signal,
)

__all__ = ["RepCount", "RejectedPeak", "count_reps", "count_series", "typical_rep"]

_AXES = {"x": 0, "y": 1, "z": 2}
# Below this rate a 0.5 s movement has too few samples to be told from noise.
MIN_RATE_HZ = 10.0


@dataclass(frozen=True)
class RejectedPeak:
    """A peak that passed the thresholds but was not counted, and why."""

    time_s: float
    """When the peak happened, in seconds from the start of the recording."""
    prominence: float
    """Its prominence, in the signal's unit."""
    reason: str
    """Why it was not counted (``partial``)."""


@dataclass(frozen=True)
class RepCount:
    """The repetitions counted in one recording of one exercise set."""

    exercise: str
    """Exercise id from the catalogue."""
    reps: int
    """Number of full repetitions."""
    rep_times_s: list[float]
    """When each repetition happened (the middle of its peak), seconds from the start."""
    sensor: str
    """Placement of the IMU used (``upper_arm`` or ``wrist``)."""
    device: str
    """Name of the device (logged-data folder) that was read."""
    signal: str
    """``gyroscope`` (rotation angle) or ``accelerometer`` (tilt)."""
    axis: str
    """``auto`` (principal component) or the sensor axis ``x``, ``y`` or ``z``."""
    axis_vector: tuple[float, float, float]
    """The counting axis in sensor coordinates (unit vector)."""
    duration_s: float
    """Length of the recording, in seconds."""
    sample_rate_hz: float
    """Median sample rate of the device, in Hz."""
    prominences: list[float] = field(default_factory=list)
    """Prominence of each counted repetition (degrees or g): its range of motion."""
    rejected: list[RejectedPeak] = field(default_factory=list)
    """Peaks left out as partial repetitions."""

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict (times and prominences rounded for reading)."""
        return {
            "exercise": self.exercise,
            "reps": self.reps,
            "rep_times_s": [round(t, 3) for t in self.rep_times_s],
            "sensor": self.sensor,
            "device": self.device,
            "signal": self.signal,
            "axis": self.axis,
            "axis_vector": [round(v, 4) for v in self.axis_vector],
            "duration_s": round(self.duration_s, 3),
            "sample_rate_hz": round(self.sample_rate_hz, 3),
            "prominences": [round(p, 3) for p in self.prominences],
            "partial_reps": [
                {"time_s": round(r.time_s, 3), "prominence": round(r.prominence, 3)}
                for r in self.rejected
                if r.reason == "partial"
            ],
        }


def _counting_signal(
    series: ImuSeries, spec: ExerciseSensing
) -> tuple[NDArray[np.float64], NDArray[np.float64], float, NDArray[np.float64]]:
    """The 1-D signal whose peaks are repetitions: (grid times, signal, rate, axis)."""
    rate = series.sample_rate_hz
    raw = series.gyro if spec.signal == "gyroscope" else series.accel
    grid, x = resample_uniform(series.time_s, raw, rate)
    if spec.signal == "gyroscope" and spec.drift.remove_bias:
        x = x - np.median(x, axis=0)
    x = lowpass(x, rate, spec.filter.lowpass_hz, spec.filter.order)
    if spec.axis == "auto":
        axis = dominant_axis(x)
    else:
        axis = np.zeros(3)
        axis[_AXES[spec.axis]] = 1.0
    y = x @ axis
    if spec.signal == "gyroscope":
        y = integrate(y, rate)
        y = highpass(y, rate, spec.drift.highpass_hz)
    y, sign = orient_upwards(y, rate)
    return grid, y, rate, sign * axis


def typical_rep(prominences: NDArray[np.float64]) -> float:
    """The median prominence of the full-sized candidates (those at least half the largest).

    Taking the median of every candidate would let a set with as many partial repetitions
    as full ones call a partial one typical, and then count the partial ones.
    """
    big = prominences[prominences >= 0.5 * float(prominences.max())]
    return float(np.median(big))


def count_series(series: ImuSeries, spec: ExerciseSensing, exercise: str = "") -> RepCount:
    """Count repetitions in one device's samples with one exercise's settings."""
    rate = series.sample_rate_hz
    if rate < MIN_RATE_HZ:
        raise PhysioError(
            f"{series.source}: sample rate {rate:.1f} Hz is too low to count repetitions "
            f"(at least {MIN_RATE_HZ:.0f} Hz needed)"
        )
    grid, y, rate, axis = _counting_signal(series, spec)
    peaks_spec = spec.peaks
    found, props = scipy_signal().find_peaks(
        y,
        prominence=peaks_spec.min_prominence,
        distance=max(1, int(round(peaks_spec.min_distance_s * rate))),
        width=(peaks_spec.min_rep_duration_s * rate, peaks_spec.max_rep_duration_s * rate),
        rel_height=0.5,
    )
    prominences = np.asarray(props.get("prominences", np.zeros(0)), dtype=np.float64)
    keep = np.ones(found.shape[0], dtype=bool)
    if found.size and peaks_spec.partial_fraction > 0:
        keep = prominences >= peaks_spec.partial_fraction * typical_rep(prominences)
    # A repetition's time is the middle of its width at half prominence: the raw maximum
    # wanders along the plateau while the arm is held up.
    if found.size:
        middle = 0.5 * (props["left_ips"] + props["right_ips"])
        times = np.interp(middle, np.arange(grid.shape[0]), grid) - grid[0]
    else:
        times = np.zeros(0)
    rejected = [
        RejectedPeak(float(t), float(p), "partial")
        for t, p, k in zip(times, prominences, keep, strict=True)
        if not k
    ]
    return RepCount(
        exercise=exercise,
        reps=int(keep.sum()),
        rep_times_s=[float(t) for t in times[keep]],
        sensor=spec.sensor,
        device=series.device,
        signal=spec.signal,
        axis=spec.axis,
        axis_vector=(float(axis[0]), float(axis[1]), float(axis[2])),
        duration_s=series.duration_s,
        sample_rate_hz=rate,
        prominences=[float(p) for p in prominences[keep]],
        rejected=rejected,
    )


def count_reps(
    recording: Recording, exercise: str, catalogue: ExerciseCatalogue | None = None
) -> RepCount:
    """Count the repetitions of ``exercise`` in ``recording``.

    Args:
        recording: From :func:`load_recording`.
        exercise: An exercise id of the catalogue, e.g. ``abduction``.
        catalogue: How to sense each exercise (default: the built-in catalogue, the same as
            the shipped ``perception/exercises.yaml``).

    Raises:
        PhysioError: for an unknown exercise, a missing sensor or too low a sample rate.
    """
    cat = catalogue or default_catalogue()
    spec = exercise_sensing(cat, exercise)
    series = recording.for_sensor(spec.sensor, cat.devices)
    return count_series(series, spec, exercise)

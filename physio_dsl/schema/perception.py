"""Exercise catalogue: how each exercise's repetitions are sensed from the two x-IMU3 IMUs.

The paper counts repetitions as peaks along each exercise's dominant axis. The catalogue says,
per exercise, which IMU to read, which signal and axis to use, how to filter it and which
peaks count as repetitions. Units are those of the chosen signal: degrees of rotation for
``gyroscope`` (the integrated angular velocity), g for ``accelerometer`` (gravity tilt).
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from .common import Slug, StrictModel

__all__ = [
    "SensorId",
    "AxisId",
    "SignalId",
    "RestId",
    "CountingId",
    "FilterSpec",
    "PeakSpec",
    "DriftSpec",
    "ExerciseSensing",
    "ExerciseCatalogue",
]

SensorId = Literal["upper_arm", "wrist"]
AxisId = Literal["auto", "x", "y", "z"]
SignalId = Literal["gyroscope", "accelerometer"]
RestId = Literal["edges", "limb_down"]
CountingId = Literal["peaks", "revolutions"]


class FilterSpec(StrictModel):
    """Low-pass filter applied to the signal before peaks are looked for."""

    lowpass_hz: float = Field(default=2.0, gt=0.0, le=50.0)
    """Cut-off frequency (Hz) of a zero-phase Butterworth low-pass filter; arm exercises
    move below about 1.5 Hz, tremor and strap rattle above. Lowered automatically to just
    under half the sample rate for slow recordings."""
    order: int = Field(default=4, ge=1, le=8)
    """Order of the Butterworth filter (the response is applied forwards and backwards)."""


class PeakSpec(StrictModel):
    """Which peaks of the filtered signal count as repetitions."""

    min_prominence: float = Field(default=20.0, gt=0.0, le=1000.0)
    """Smallest peak prominence that can be a repetition, in the signal's unit (degrees for
    ``gyroscope``, g for ``accelerometer``); keeps tremor and fidgeting out."""
    partial_fraction: float = Field(default=0.5, ge=0.0, le=1.0)
    """A peak whose prominence is below this fraction of the median candidate's is a partial
    repetition and is not counted (0 disables the check)."""
    min_distance_s: float = Field(default=0.8, ge=0.0, le=60.0)
    """Shortest time between two repetitions' peaks, in seconds."""
    min_rep_duration_s: float = Field(default=0.5, ge=0.0, le=60.0)
    """Shortest repetition: the peak's width at half prominence, in seconds; rejects knocks
    and jolts of the sensor."""
    max_rep_duration_s: float = Field(default=20.0, gt=0.0, le=600.0)
    """Longest repetition (width at half prominence, seconds); slower humps are drift or a
    change of posture, not a repetition."""

    @model_validator(mode="after")
    def _durations_ordered(self) -> PeakSpec:
        if self.max_rep_duration_s <= self.min_rep_duration_s:
            raise ValueError(
                f"max_rep_duration_s ({self.max_rep_duration_s}) must be above "
                f"min_rep_duration_s ({self.min_rep_duration_s})"
            )
        return self


class DriftSpec(StrictModel):
    """How slow sensor drift is removed before counting."""

    remove_bias: bool = True
    """Subtract the median angular velocity of each gyroscope axis before integrating: a
    constant gyroscope bias would otherwise turn into a steadily growing angle."""
    highpass_hz: float = Field(default=0.03, ge=0.0, le=5.0)
    """Cut-off (Hz) of a zero-phase high-pass filter that removes what drift is left; keep it
    well under the slowest repetition rate (0 disables it)."""


class ExerciseSensing(StrictModel):
    """How one exercise's repetitions are sensed."""

    title: str = Field(default="", max_length=200)
    """Human-readable name of the exercise."""
    sensor: SensorId
    """Which IMU to read: ``upper_arm`` or ``wrist``."""
    signal: SignalId = "gyroscope"
    """``gyroscope``: the rotation angle (integrated angular velocity), which works for every
    exercise; ``accelerometer``: the tilt against gravity, which does not see rotations about
    the vertical (external rotation with the elbow at the side)."""
    axis: AxisId = "auto"
    """Axis the repetitions are counted along: ``auto`` (the first principal component of
    the signal, so the count does not depend on how the sensor was strapped on) or the
    sensor's own ``x``, ``y`` or ``z``."""
    counting: CountingId = "peaks"
    """How a repetition shows in the signal: ``peaks`` (a peak of the angle about the
    dominant axis: lifts, rotations, rows) or ``revolutions`` (the limb circles, as in the
    pendulum: one turn of the angle in the plane of the gyroscope's two main axes is one
    repetition, whichever point of the circle the set starts at)."""
    rest: RestId = "edges"
    """Which end of the movement is the rest, so that the counter knows which way is up
    (``peaks`` only): ``edges`` (the rest is where the recording starts and ends; a set
    cropped in motion is counted both ways up and the smaller plausible count wins) or
    ``limb_down`` (the repetition lifts the limb against gravity, as abduction and flexion
    do: the rest is the lowest limb elevation, from the orientation and the limb's
    direction found from the centripetal acceleration)."""
    filter: FilterSpec = Field(default_factory=FilterSpec)
    """Low-pass filter settings."""
    peaks: PeakSpec = Field(default_factory=PeakSpec)
    """Peak thresholds that decide what counts as a repetition."""
    drift: DriftSpec = Field(default_factory=DriftSpec)
    """Drift handling (used for the gyroscope signal)."""


class ExerciseCatalogue(StrictModel):
    """The exercises the robot can count repetitions of, and how (from two x-IMU3 IMUs)."""

    kind: Literal["exercise_catalogue"]
    """Document type; always ``exercise_catalogue``."""
    id: Slug
    """Identifier of this catalogue, e.g. ``upper_limb``."""
    title: str = Field(default="", max_length=200)
    """Human-readable name."""
    description: str = Field(default="", max_length=2000)
    """What this catalogue is for, in plain words."""
    devices: dict[str, SensorId] = Field(default_factory=dict, max_length=16)
    """Which logged-data device folder is which sensor: a part of the folder name (such as
    the serial number ``673B204B``) mapped to ``upper_arm`` or ``wrist``. Not needed when the
    device names contain ``upper arm`` or ``wrist``."""
    exercises: dict[Slug, ExerciseSensing] = Field(min_length=1, max_length=64)
    """Exercises by id (``abduction``, ``flexion``, ``rotation``, ...)."""

    @model_validator(mode="after")
    def _devices_named(self) -> ExerciseCatalogue:
        for key in self.devices:
            if not key.strip():
                raise ValueError("a device key must not be empty")
        return self

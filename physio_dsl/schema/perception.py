"""Exercise catalogue: the exercises a plan can name, and how each is sensed.

Each entry is one exercise: what the robot calls it and how its arm demonstrates it, the
on-screen animation, the range of motion a full repetition covers, which of the two x-IMU3
IMUs counts its repetitions and how. The paper counts repetitions as peaks along each
exercise's dominant axis; the entry says which IMU to read, which signal and axis to use,
how to filter it and which peaks count as repetitions. Units are those of the chosen
signal: degrees of rotation for ``gyroscope`` (the integrated angular velocity), g for
``accelerometer`` (gravity tilt).
"""

# string.Formatter's own parser: importing string compiles Template's pattern (2 M
# instructions of validate's start) for a module that uses none of it.
from _string import formatter_parser
from typing import Literal, Self

from pydantic import Field, field_validator, model_validator

from .common import LibraryDocument, Slug, StrictModel

__all__ = [
    "ANIMATIONS",
    "DEMONSTRATION_FIELDS",
    "AnimationId",
    "RomRange",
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
# The stick-figure animations the robot's screen can show (drawn in walkthrough/media.py;
# tests/tui/test_side.py checks that every one is drawn).
ANIMATIONS: tuple[str, ...] = (
    "abduction",
    "flexion",
    "rotation",
    "internal_rotation",
    "pendulum",
    "row",
)
AnimationId = Literal["abduction", "flexion", "rotation", "internal_rotation", "pendulum", "row"]
# The words a demonstration may leave to the plan's side ("right arm", "both elbows", ...).
DEMONSTRATION_FIELDS: tuple[str, ...] = ("arm", "elbow", "lift", "lower")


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
    def _durations_ordered(self) -> Self:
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


class RomRange(StrictModel):
    """The range of motion a full repetition covers, in degrees (low to high)."""

    low: float = Field(ge=0.0, le=360.0)
    """The least a full repetition turns the limb, in degrees."""
    high: float = Field(gt=0.0, le=360.0)
    """The most a full repetition turns the limb, in degrees."""

    @model_validator(mode="after")
    def _ordered(self) -> Self:
        if self.high <= self.low:
            raise ValueError(f"high ({self.high}) must be above low ({self.low})")
        return self


class ExerciseSensing(StrictModel):
    """One exercise: what the robot says and shows for it and how its repetitions are sensed.

    A plan can name an exercise only when its entry has a ``demonstration`` and an
    ``animation``; a catalogue used only for counting (``physio reps``) needs neither.
    """

    title: str = Field(default="", max_length=200)
    """Human-readable name of the exercise (``physio show``, the reports)."""
    name: str = Field(default="", max_length=80)
    """What the robot calls the exercise when it instructs a set, e.g. ``arm abduction``
    ("Do 8 reps of active abduction with your right arm": a leading ``arm`` is dropped
    there, as the arm is named); omitted: the title in lower case."""
    demonstration: str = Field(default="", max_length=300)
    """How the robot's arm demonstrates one repetition, in words; ``{arm}`` (``right arm``,
    ``left arm`` or ``both arms``), ``{elbow}``, ``{lift}`` and ``{lower}`` (``lifts`` or
    ``lift`` for both arms) follow the plan's side."""
    animation: AnimationId | None = None
    """The stick-figure animation the robot's screen and the walkthrough show, and the
    animation id of the live instruction (``<animation>-<mode>-<side>``): ``abduction``,
    ``flexion``, ``rotation`` (external), ``internal_rotation``, ``pendulum`` or ``row``."""
    rom: RomRange | None = None
    """The range of motion a full repetition is expected to cover (degrees), as measured
    on the sensor's orientation (for the pendulum: the circle's diameter); omitted: not
    declared."""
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

    @field_validator("demonstration")
    @classmethod
    def _known_placeholders(cls, text: str) -> str:
        try:
            named = {f for _, f, _, _ in formatter_parser(text) if f is not None}
        except ValueError as exc:  # an unmatched brace
            raise ValueError(f"{exc}; write a literal brace as {{{{ or }}}}") from None
        unknown = sorted(named - set(DEMONSTRATION_FIELDS))
        if unknown:
            allowed = ", ".join(f"{{{f}}}" for f in DEMONSTRATION_FIELDS)
            raise ValueError(
                f"unknown placeholder(s) {', '.join(f'{{{u}}}' for u in unknown)} "
                f"(allowed: {allowed})"
            )
        return text

    def movement(self, side: str) -> str:
        """The ``demonstration`` in words for the affected ``side`` (right, left or both)."""
        both = side == "both"
        return self.demonstration.format(
            arm="both arms" if both else f"{side} arm",
            elbow="both elbows" if both else f"{side} elbow",
            lift="lift" if both else "lifts",
            lower="lower" if both else "lowers",
        )

    def spoken_name(self, exercise_id: str) -> str:
        """What the robot calls the exercise: ``name``, else the title (or the id) in
        lower case."""
        return self.name or (self.title or exercise_id.replace("_", " ")).lower()


class ExerciseCatalogue(LibraryDocument):
    """Exercises by id: what the robot says and shows for each, and how it counts them.

    Plans name exercises by id from the catalogues they can see (see docs/exercises.md):
    a clinician adds one by declaring it in a catalogue of their own repository.
    """

    kind: Literal["exercise_catalogue"]
    """Document type; always ``exercise_catalogue``."""
    devices: dict[str, SensorId] = Field(default_factory=lambda: {}, max_length=16)
    """Which logged-data device folder is which sensor: a part of the folder name (such as
    the serial number ``673B204B``) mapped to ``upper_arm`` or ``wrist``. Not needed when the
    device names contain ``upper arm`` or ``wrist``."""
    exercises: dict[Slug, ExerciseSensing] = Field(min_length=1, max_length=64)
    """Exercises by id (``abduction``, ``flexion``, ``rotation``, ...); a plan's ``blocks``
    name them."""

    @model_validator(mode="after")
    def _devices_named(self) -> Self:
        for key in self.devices:
            if not key.strip():
                raise ValueError("a device key must not be empty")
        return self

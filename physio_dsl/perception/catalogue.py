"""The exercise catalogue: the built-in default and loading one from YAML.

The shipped ``perception/exercises.yaml`` spells out the built-in default in full, so a
clinician can copy and tune it; a test keeps the two identical.
"""

from __future__ import annotations

from pathlib import Path

from ..schema.perception import (
    AnimationId,
    CountingId,
    DriftSpec,
    ExerciseCatalogue,
    ExerciseSensing,
    FilterSpec,
    PeakSpec,
    RestId,
    RomRange,
    SensorId,
)

__all__ = ["default_catalogue", "load_catalogue", "exercise_sensing"]


def _gyroscope(
    title: str,
    words: tuple[str, str, AnimationId],
    rom: tuple[float, float],
    sensor: SensorId,
    rest: RestId,
    peaks: PeakSpec,
    counting: CountingId = "peaks",
) -> ExerciseSensing:
    """An exercise counted on the gyroscope angle about the automatically found axis;
    ``words``: (its spoken name, its demonstration, its animation)."""
    name, demonstration, animation = words
    return ExerciseSensing(
        title=title,
        name=name,
        demonstration=demonstration,
        animation=animation,
        rom=RomRange(low=rom[0], high=rom[1]),
        sensor=sensor,
        signal="gyroscope",
        axis="auto",
        counting=counting,
        rest=rest,
        filter=FilterSpec(lowpass_hz=2.0, order=4),
        peaks=peaks,
        drift=DriftSpec(remove_bias=True, highpass_hz=0.03),
    )


def default_catalogue() -> ExerciseCatalogue:
    """The built-in catalogue of the SPAR study's seven shoulder exercises (same as
    exercises.yaml)."""
    # Abduction and flexion lift the straight arm through 60-170 degrees; the rotations turn
    # the forearm through a smaller arc (30-90 degrees); the pendulum's circles and the
    # rows' pulls turn the sensor least (15-60 degrees), so their floors are lower.
    lift = PeakSpec(
        min_prominence=20.0,
        partial_fraction=0.5,
        min_distance_s=0.8,
        min_rep_duration_s=0.5,
        max_rep_duration_s=20.0,
    )
    turn = lift.model_copy(update={"min_prominence": 12.0})
    small = lift.model_copy(update={"min_prominence": 8.0})
    return ExerciseCatalogue(
        kind="exercise_catalogue",
        id="upper_limb",
        title="Shoulder exercises (the SPAR study's seven)",
        description=(
            "Repetitions are counted as peaks of the rotation angle about each exercise's "
            "dominant axis, from the x-IMU3 on the upper arm (abduction, flexion, pendulum) "
            "or the wrist (rotations, rows); the range of motion of each repetition is "
            "measured on the sensor's orientation."
        ),
        exercises={
            "abduction": _gyroscope(
                "Shoulder abduction",
                (
                    "arm abduction",
                    "{arm} {lift} sideways 0° → 90° → 150°, elbow straight, then {lower}",
                    "abduction",
                ),
                (60.0, 150.0),
                "upper_arm",
                "limb_down",
                lift,
            ),
            "flexion": _gyroscope(
                "Shoulder flexion",
                (
                    "arm flexion",
                    "{arm} {lift} forward 0° → 90° → 160°, elbow straight, then {lower}",
                    "flexion",
                ),
                (60.0, 160.0),
                "upper_arm",
                "limb_down",
                lift,
            ),
            "rotation": _gyroscope(
                "Shoulder external rotation",
                (
                    "arm rotation",
                    "{elbow} bent 90° at the side, forearm turns out 0° → 45° → 80° and back",
                    "rotation",
                ),
                (30.0, 80.0),
                "wrist",
                "edges",
                turn,
            ),
            "internal_rotation": _gyroscope(
                "Shoulder internal rotation",
                (
                    "arm internal rotation",
                    "{elbow} bent 90° at the side, forearm turns in across the body "
                    "0° → 45° → 80° and back",
                    "internal_rotation",
                ),
                (30.0, 80.0),
                "wrist",
                "edges",
                turn,
            ),
            "pendulum": _gyroscope(
                "Pendulum (Codman) circles",
                (
                    "pendulum circles",
                    "leaning forward, the {arm} hangs loose and swings in small circles",
                    "pendulum",
                ),
                (20.0, 50.0),
                "upper_arm",
                "edges",
                small,
                "revolutions",
            ),
            "trap_row": _gyroscope(
                "Lower trapezius row",
                (
                    "lower trapezius row",
                    "{elbow} draws back and down along the side, shoulder blade down and "
                    "back, then reaches forward again",
                    "row",
                ),
                (40.0, 90.0),
                "wrist",
                "edges",
                small,
            ),
            "bent_over_row": _gyroscope(
                "Bent-over row",
                (
                    "bent-over row",
                    "bent forward, {elbow} pulls up towards the ribs, then the arm lowers "
                    "straight again",
                    "row",
                ),
                (40.0, 90.0),
                "wrist",
                "edges",
                small,
            ),
        },
    )


def load_catalogue(path: Path | str | None = None) -> ExerciseCatalogue:
    """Load an exercise catalogue YAML file, or the built-in default when ``path`` is None.

    Raises:
        InvalidDocument: with positioned problems when the file is not a valid catalogue.
    """
    if path is None:
        return default_catalogue()
    from ..loader import load_document

    model: ExerciseCatalogue = load_document(path, expected="exercise_catalogue").model
    return model


def exercise_sensing(catalogue: ExerciseCatalogue, exercise: str) -> ExerciseSensing:
    """The catalogue's entry for ``exercise``.

    Raises:
        PhysioError: naming the known exercises when ``exercise`` is not one of them.
    """
    from ..errors import PhysioError

    try:
        return catalogue.exercises[exercise]
    except KeyError:
        known = ", ".join(catalogue.exercises)
        raise PhysioError(
            f"unknown exercise '{exercise}' in catalogue '{catalogue.id}' (known: {known})"
        ) from None

"""Exercise perception: repetitions from two x-IMU3 IMUs, exertion from spoken answers.

Public API::

    recording = load_recording("Logged Data/")          # Inertial.csv file or folder
    count = count_reps(recording, "abduction")          # RepCount: .reps, .rep_times_s
    reading = interpret_exertion("That felt fine.")     # ExertionReading: .score == 3.0

Repetition counting needs scipy (the ``perception`` extra); it is imported on first use, so
reading recordings and interpreting exertion work without it.
"""

from __future__ import annotations

from ..schema.perception import ExerciseCatalogue, ExerciseSensing
from .catalogue import default_catalogue, load_catalogue
from .exertion import ExertionInterpreter, ExertionReading, interpret_exertion, make_interpreter
from .imu import ImuSeries, RecordingError, read_inertial_csv, write_inertial_csv
from .offline import OfflineInterpreter
from .recording import Recording, load_recording
from .reps import RepCount, count_reps
from .signal import CounterUnavailable

__all__ = [
    "CounterUnavailable",
    "ExerciseCatalogue",
    "ExerciseSensing",
    "ExertionInterpreter",
    "ExertionReading",
    "ImuSeries",
    "OfflineInterpreter",
    "RecordingError",
    "Recording",
    "RepCount",
    "count_reps",
    "default_catalogue",
    "interpret_exertion",
    "load_catalogue",
    "load_recording",
    "make_interpreter",
    "read_inertial_csv",
    "write_inertial_csv",
]

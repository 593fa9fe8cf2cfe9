"""Measure the repetition counter on sets with known counts: synthetic or labelled real ones.

Synthetic: every set goes through the whole pipeline, written as an x-IMU3 logged-data folder,
read back, counted with the catalogue's settings and compared with the true count and times.

Labelled: a folder with a ``labels.csv`` (columns ``file``, ``exercise``, ``true_reps``; others
are ignored) next to the recordings it names; each is counted and scored (exact, within one,
absolute error), per exercise.
"""

from __future__ import annotations

import csv
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import PhysioError
from ..schema.perception import ExerciseCatalogue
from .catalogue import default_catalogue
from .recording import load_recording
from .reps import count_reps
from .synthetic import EXERCISE_AXES, SyntheticSet, random_set, synthesize, write_logged_folder

__all__ = [
    "LABELS_FILE",
    "LabelledSet",
    "LabelledEvaluation",
    "RepsTrial",
    "RepsEvaluation",
    "evaluate_labelled",
    "evaluate_reps",
    "load_labels",
]

LABELS_FILE = "labels.csv"
_LABEL_COLUMNS = ("file", "exercise", "true_reps")


@dataclass(frozen=True)
class RepsTrial:
    """One synthetic set: its settings, the true count and what the counter said."""

    spec: SyntheticSet
    counted: int
    timing_errors_s: list[float]
    """For each true repetition matched to a counted one, the time difference (s)."""
    range_errors_deg: list[float] = field(default_factory=list)
    """Measured minus true range of motion of each repetition (sets counted exactly; a
    repetition cut by the recording's edge is left out), degrees."""

    @property
    def exact(self) -> bool:
        """True when the count is exactly right."""
        return self.counted == self.spec.reps


@dataclass
class RepsEvaluation:
    """Exact-count accuracy and timing over a batch of synthetic sets."""

    seed: int
    trials: list[RepsTrial] = field(default_factory=list)

    @property
    def accuracy(self) -> float:
        """Fraction of sets counted exactly."""
        return sum(t.exact for t in self.trials) / len(self.trials) if self.trials else 0.0

    def by_exercise(self) -> dict[str, dict[str, float]]:
        """Number of sets and exact-count accuracy per exercise."""
        out: dict[str, dict[str, float]] = {}
        for ex in EXERCISE_AXES:
            trials = [t for t in self.trials if t.spec.exercise == ex]
            if trials:
                out[ex] = {"n": len(trials), "accuracy": sum(t.exact for t in trials) / len(trials)}
        return out

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready summary, with every miscounted set's settings."""
        errors = [e for t in self.trials for e in t.timing_errors_s]
        ranges = np.abs([e for t in self.trials for e in t.range_errors_deg])
        diffs = [t.counted - t.spec.reps for t in self.trials]
        return {
            "n": len(self.trials),
            "seed": self.seed,
            "exact": sum(t.exact for t in self.trials),
            "accuracy": round(self.accuracy, 4),
            "mean_abs_count_error": round(float(np.mean(np.abs(diffs))), 4) if diffs else 0.0,
            "median_timing_error_s": round(float(np.median(errors)), 4) if errors else None,
            "range_error_deg": {
                "reps": int(ranges.size),
                "mean_abs": round(float(ranges.mean()), 2) if ranges.size else None,
                "worst": round(float(ranges.max()), 2) if ranges.size else None,
            },
            "by_exercise": {
                k: {"n": int(v["n"]), "accuracy": round(v["accuracy"], 4)}
                for k, v in self.by_exercise().items()
            },
            "misses": [
                {"truth": t.spec.reps, "counted": t.counted, "spec": vars(t.spec)}
                for t in self.trials
                if not t.exact
            ],
        }


def _timing_errors(truth: list[float], counted: list[float]) -> list[float]:
    """|t_counted - t_true| for each true repetition's nearest counted one (within 1 s)."""
    if not counted:
        return []
    found = np.asarray(counted)
    out = []
    for t in truth:
        gap = float(np.min(np.abs(found - t)))
        if gap <= 1.0:
            out.append(gap)
    return out


def evaluate_reps(
    n: int = 200,
    seed: int = 0,
    catalogue: ExerciseCatalogue | None = None,
    exercises: list[str] | None = None,
) -> RepsEvaluation:
    """Count ``n`` synthetic sets (exercises in turn) and compare with the truth.

    Args:
        n: Number of sets.
        seed: Seed of the set settings; the same seed gives the same sets and results.
        catalogue: Counting settings (default: the built-in catalogue).
        exercises: Exercise ids to cycle through (default: abduction, flexion, rotation).
    """
    rng = np.random.default_rng(seed)
    cycle = exercises or list(EXERCISE_AXES)
    report = RepsEvaluation(seed=seed)
    with tempfile.TemporaryDirectory(prefix="physio-reps-") as tmp:
        for i in range(n):
            spec = random_set(rng, cycle[i % len(cycle)])
            recording = synthesize(spec)
            folder = write_logged_folder(recording, Path(tmp) / f"set_{i:04d}")
            result = count_reps(load_recording(folder), spec.exercise, catalogue)
            range_errors = []
            if result.reps == spec.reps:
                range_errors = [
                    m.range_deg - truth
                    for m, truth in zip(result.motion, recording.rep_range_deg, strict=True)
                    if not m.cut
                ]
            report.trials.append(
                RepsTrial(
                    spec,
                    result.reps,
                    _timing_errors(recording.rep_times_s, result.rep_times_s),
                    range_errors,
                )
            )
    return report


@dataclass(frozen=True)
class LabelledSet:
    """One labelled recording and what the counter said (``counted`` None: not counted)."""

    file: str
    exercise: str
    truth: int
    counted: int | None = None
    skipped: str = ""
    """Why the set was not counted (an exercise the catalogue does not have, a bad file)."""

    @property
    def error(self) -> int:
        """Counted minus true repetitions (0 for a skipped set)."""
        return 0 if self.counted is None else self.counted - self.truth


def _score(sets: list[LabelledSet]) -> dict[str, Any]:
    n = len(sets)
    errors = [abs(s.error) for s in sets]
    return {
        "n": n,
        "exact": sum(e == 0 for e in errors),
        "within_1": sum(e <= 1 for e in errors),
        "exact_rate": round(sum(e == 0 for e in errors) / n, 4) if n else 0.0,
        "within_1_rate": round(sum(e <= 1 for e in errors) / n, 4) if n else 0.0,
        "mean_abs_error": round(float(np.mean(errors)), 4) if n else 0.0,
        "mean_error": round(float(np.mean([s.error for s in sets])), 4) if n else 0.0,
    }


@dataclass
class LabelledEvaluation:
    """Counts of every labelled recording in a folder, scored overall and per exercise."""

    folder: str
    sets: list[LabelledSet] = field(default_factory=list)

    @property
    def counted(self) -> list[LabelledSet]:
        """The sets that were counted (not skipped)."""
        return [s for s in self.sets if s.counted is not None]

    @property
    def exact_rate(self) -> float:
        """Fraction of the counted sets counted exactly."""
        sets = self.counted
        return sum(s.error == 0 for s in sets) / len(sets) if sets else 0.0

    def by_exercise(self) -> dict[str, dict[str, Any]]:
        """Exact, within one and mean absolute error per exercise (counted sets only)."""
        names = list(dict.fromkeys(s.exercise for s in self.counted))
        return {ex: _score([s for s in self.counted if s.exercise == ex]) for ex in names}

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready summary with every set's count."""
        return {
            "folder": self.folder,
            **_score(self.counted),
            "by_exercise": self.by_exercise(),
            "sets": [
                {
                    "file": s.file,
                    "exercise": s.exercise,
                    "true_reps": s.truth,
                    "counted": s.counted,
                    **({"skipped": s.skipped} if s.skipped else {}),
                }
                for s in self.sets
            ],
        }


def load_labels(folder: Path | str) -> list[tuple[str, str, int]]:
    """The ``(file, exercise, true_reps)`` rows of ``folder/labels.csv``.

    Raises:
        PhysioError: when the file is missing, lacks a column or has a bad count.
    """
    path = Path(folder) / LABELS_FILE
    if not path.is_file():
        raise PhysioError(f"{path}: not found (a labelled folder needs {LABELS_FILE})")
    with path.open(newline="", encoding="utf-8-sig") as handle:
        reader = csv.DictReader(handle)
        missing = [c for c in _LABEL_COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            raise PhysioError(f"{path}:1: missing column(s) {', '.join(missing)}")
        rows = []
        for line, row in enumerate(reader, start=2):
            try:
                truth = int(str(row["true_reps"]).strip())
            except ValueError:
                raise PhysioError(
                    f"{path}:{line}: true_reps {row['true_reps']!r} is not a whole number"
                ) from None
            rows.append((str(row["file"]).strip(), str(row["exercise"]).strip(), truth))
    return rows


def evaluate_labelled(
    folder: Path | str, catalogue: ExerciseCatalogue | None = None
) -> LabelledEvaluation:
    """Count every recording listed in ``folder/labels.csv`` and score it against its label.

    Sets of an exercise the catalogue does not have are listed as skipped, not scored.
    """
    cat = catalogue or default_catalogue()
    report = LabelledEvaluation(folder=str(folder))
    for file, exercise, truth in load_labels(folder):
        if exercise not in cat.exercises:
            report.sets.append(
                LabelledSet(file, exercise, truth, skipped="exercise not in the catalogue")
            )
            continue
        try:
            result = count_reps(load_recording(Path(folder) / file), exercise, cat)
        except PhysioError as exc:
            report.sets.append(LabelledSet(file, exercise, truth, skipped=str(exc)))
            continue
        report.sets.append(LabelledSet(file, exercise, truth, result.reps))
    return report

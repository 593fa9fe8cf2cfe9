"""Measure the repetition counter on synthetic sets with known counts.

Every set goes through the whole pipeline: written as an x-IMU3 logged-data folder, read
back, counted with the catalogue's settings and compared with the true count and times.
"""

from __future__ import annotations

import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..schema.perception import ExerciseCatalogue
from .recording import load_recording
from .reps import count_reps
from .synthetic import EXERCISE_AXES, SyntheticSet, random_set, synthesize, write_logged_folder

__all__ = ["RepsTrial", "RepsEvaluation", "evaluate_reps"]


@dataclass(frozen=True)
class RepsTrial:
    """One synthetic set: its settings, the true count and what the counter said."""

    spec: SyntheticSet
    counted: int
    timing_errors_s: list[float]
    """For each true repetition matched to a counted one, the time difference (s)."""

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
        diffs = [t.counted - t.spec.reps for t in self.trials]
        return {
            "n": len(self.trials),
            "seed": self.seed,
            "exact": sum(t.exact for t in self.trials),
            "accuracy": round(self.accuracy, 4),
            "mean_abs_count_error": round(float(np.mean(np.abs(diffs))), 4) if diffs else 0.0,
            "median_timing_error_s": round(float(np.median(errors)), 4) if errors else None,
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
            report.trials.append(
                RepsTrial(
                    spec, result.reps, _timing_errors(recording.rep_times_s, result.rep_times_s)
                )
            )
    return report

"""Logged sessions read for off-policy evaluation: one row per session, one column per set.

Reads ``physio sim`` JSON Lines (one object per set, sessions numbered by ``episode``) and
the live ``session.jsonl`` of ``physio serve`` (one session per file, no simulated
fields). What a log lacks stays marked as missing (NaN, -1), and :class:`LoggedSessions`
says which estimators it can support: a log without the behaviour policy's probability
of each action (a rule that did not explore, a live session) supports no importance
weights; a log without rewards (a live session: the reward needs the hidden baseline)
supports no estimate of a reward at all.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import PhysioError
from ..loader.jsonl import jsonl_objects
from ..loader.session_logs import LIVE_LOG

__all__ = ["LoggedSessions", "read_logged_sessions", "log_files", "sessions_from_simulation"]

# What every logged set needs, and where the record's set number is.
_NEEDED = ("set", "action_index", "instructed_reps", "observed_reps", "state")

# Each [sessions, sets] array of :class:`LoggedSessions`, its logged column, and its
# value where the column is not logged (an int: an integer array).
_COLUMNS: tuple[tuple[str, str, float], ...] = (
    ("action", "action_index", -1),
    ("instructed", "instructed_reps", 0),
    ("observed", "observed_reps", 0),
    ("reported", "reported_pe", np.nan),
    ("state", "state", 0),
    ("reward", "reward", np.nan),
    ("propensity", "propensity", np.nan),
    ("baseline", "baseline_reps", -1),
    ("goal", "goal_reps", -1),
    ("rom", "rom", np.nan),
    ("action_value", "action", np.nan),
)


@dataclass(frozen=True)
class LoggedSessions:
    """Complete logged sessions as [sessions, sets] arrays (missing values: NaN or -1)."""

    patient: tuple[str, ...]  # the cohort profile id (a live log: its tolerance group)
    tolerance: tuple[str, ...]
    pattern: tuple[str | None, ...]  # None: not known (a live session)
    policy: tuple[str, ...]
    episode: np.ndarray  # int64[N] the session's episode number (-1: a live session)
    action: np.ndarray  # int64[N, S] logged action index (-1: typed in by a person)
    instructed: np.ndarray  # int64[N, S]
    observed: np.ndarray  # int64[N, S] reps the robot counted
    reported: np.ndarray  # float64[N, S] PE heard (NaN: none)
    state: np.ndarray  # int64[N, S] the behaviour policy's state code
    reward: np.ndarray  # float64[N, S] (NaN: not logged)
    propensity: np.ndarray  # float64[N, S] (NaN: not logged)
    baseline: np.ndarray  # int64[N, S] hidden baseline reps (-1: not logged)
    dropped: int  # sessions left out because some of their sets were missing
    goal: np.ndarray | None = None  # int64[N, S] the plan's goal reps (-1: not logged)
    rom: np.ndarray | None = None  # float64[N, S] range of motion in degrees (NaN: none)
    action_value: np.ndarray | None = None  # float64[N, S] the adjustment (NaN: none)
    line: np.ndarray | None = None  # int64[N, S] each set's line in its file (0: not read)
    source: tuple[str, ...] = ()  # each session's file ("": not read from one)
    files: tuple[str, ...] = ()  # every file read
    reward_note: str = ""  # how the rewards came to be, or why there are none

    @property
    def n_sessions(self) -> int:
        """Number of complete sessions."""
        return int(self.action.shape[0])

    @property
    def has_reward(self) -> bool:
        """True when every set's reward is logged (simulated sessions)."""
        return bool(self.n_sessions) and not bool(np.isnan(self.reward).any())

    @property
    def has_propensity(self) -> bool:
        """True when every set records the behaviour policy's probability of its action."""
        return bool(self.n_sessions) and not bool(np.isnan(self.propensity).any())

    @property
    def has_baseline(self) -> bool:
        """True when the hidden baseline reps are logged (simulated sessions)."""
        return bool(self.n_sessions) and bool((self.baseline >= 0).all())

    def returns(self) -> np.ndarray:
        """Each session's total reward."""
        return np.asarray(self.reward.sum(axis=1), dtype=np.float64)

    def where(self, i: int, t: int) -> str:
        """``file:line`` of session ``i``'s set ``t`` (0-based), or the session's number."""
        if self.source and self.line is not None and self.line[i, t] > 0:
            return f"{self.source[i]}:{int(self.line[i, t])}"
        return f"session {i + 1}, set {t + 1}"

    def subset(self, rows: np.ndarray) -> LoggedSessions:
        """The sessions ``rows`` (indices), every column alike."""
        changes: dict[str, Any] = {}
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if isinstance(value, np.ndarray):
                changes[f.name] = value[rows]
            elif isinstance(value, tuple) and f.name != "files" and len(value) == self.n_sessions:
                changes[f.name] = tuple(value[int(i)] for i in rows)
        return dataclasses.replace(self, **changes)


def log_files(paths: list[Path]) -> list[Path]:
    """The JSONL files named, with a folder read as its ``session.jsonl`` or its ``*.jsonl``."""
    files: list[Path] = []
    for path in paths:
        if path.is_dir():
            live = path / LIVE_LOG
            found = [live] if live.is_file() else sorted(path.rglob("*.jsonl"))
            if not found:
                raise PhysioError(f"{path}: no {LIVE_LOG} or *.jsonl log in this folder")
            files.extend(found)
        elif path.is_file():
            files.append(path)
        else:
            raise PhysioError(f"{path}: no such log file or folder")
    return files


def _rows(path: Path) -> list[dict[str, Any]]:
    rows: list[dict[str, Any]] = []
    for number, row in jsonl_objects(path, str(path)):
        missing = [c for c in _NEEDED if row.get(c) is None]
        if missing:
            raise PhysioError(
                f"{path}:{number}: a logged set needs {', '.join(missing)} "
                "(a physio sim or physio serve log)"
            )
        row["_where"] = f"{path}:{number}"
        rows.append(row)
    return rows


def _number(row: dict[str, Any], column: str, default: float) -> float:
    value = row.get(column)
    if value is None:
        return default
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise PhysioError(f"{row['_where']}: {column} must be a number, got {value!r}")
    return float(value)


def read_logged_sessions(
    paths: list[Path], n_sets: int, goals: Sequence[int] | None = None, plan: str = "the plan"
) -> LoggedSessions:
    """The complete sessions of ``n_sets`` sets in the logs ``paths`` (files or folders);
    with the plan's ``goals`` per set, a set logged with another goal is refused as a log
    of another plan."""
    sessions: dict[tuple[str, int], dict[int, dict[str, Any]]] = {}
    files = log_files(paths)
    for path in files:
        for row in _rows(path):
            number_in_log = int(_number(row, "episode", -1))
            key = (str(path), number_in_log)
            sets = sessions.setdefault(key, {})
            number = int(_number(row, "set", 0))
            if not 1 <= number <= n_sets:
                raise PhysioError(
                    f"{row['_where']}: set {number} is outside the plan's 1..{n_sets} "
                    f"(a log of another plan? give the plan it was played on first)"
                )
            goal = row.get("goal_reps")
            if goals is not None and goal is not None and goal != goals[number - 1]:
                raise PhysioError(
                    f"{row['_where']}: set {number}'s goal is {goal!r} reps in this log but "
                    f"{goals[number - 1]} in {plan}: a log of another plan? (give the plan "
                    "it was played on first)"
                )
            sets[number] = row
    complete = [(key, sets) for key, sets in sessions.items() if len(sets) == n_sets]
    n = len(complete)
    shape = (n, n_sets)
    out: dict[str, Any] = {
        field: np.full(shape, default, dtype=np.int64 if isinstance(default, int) else float)
        for field, _, default in _COLUMNS
    }
    out["line"] = np.zeros(shape, dtype=np.int64)
    patient: list[str] = []
    tolerance: list[str] = []
    pattern: list[str | None] = []
    policy: list[str] = []
    episode = np.zeros(n, dtype=np.int64)
    source: list[str] = []
    for i, ((name, ep), sets) in enumerate(complete):
        source.append(name)
        first = sets[1]
        tolerance.append(str(first.get("tolerance") or ""))
        patient.append(str(first.get("patient") or first.get("tolerance") or ""))
        pattern.append(first.get("pattern"))
        policy.append(str(first.get("policy") or ""))
        episode[i] = ep
        for s in range(n_sets):
            row = sets[s + 1]
            for field, column, default in _COLUMNS:
                out[field][i, s] = _number(row, column, default)
            out["line"][i, s] = int(row["_where"].rsplit(":", 1)[1])
    return LoggedSessions(
        patient=tuple(patient),
        tolerance=tuple(tolerance),
        pattern=tuple(pattern),
        policy=tuple(policy),
        episode=episode,
        dropped=len(sessions) - n,
        source=tuple(source),
        files=tuple(str(f) for f in files),
        **out,
    )


def sessions_from_simulation(result: Any) -> LoggedSessions:
    """The sessions of a :class:`physio_dsl.sim.records.SimulationResult`, as if read back
    from its ``physio sim`` log (no JSON in between; the propensity is NaN unless the
    model explores, as the records show it only then)."""
    model = result.model
    log = result.log
    n = int(result.patient_idx.shape[0])
    propensity = np.asarray(log.propensity, dtype=np.float64).copy()
    if model.explore <= 0.0:
        propensity[:] = np.nan
    return LoggedSessions(
        patient=tuple(model.patient_ids[int(p)] for p in result.patient_idx),
        tolerance=tuple(model.tolerances[int(p)] for p in result.patient_idx),
        pattern=tuple(model.pattern_ids[int(k)] for k in result.pattern_idx),
        policy=(result.policy,) * n,
        episode=np.arange(n, dtype=np.int64),
        action=np.asarray(log.action, dtype=np.int64).copy(),
        instructed=np.asarray(log.instructed, dtype=np.int64).copy(),
        observed=np.asarray(log.observed, dtype=np.int64).copy(),
        reported=np.asarray(log.reported, dtype=np.float64).copy(),
        state=np.asarray(log.state, dtype=np.int64).copy(),
        reward=np.asarray(log.reward, dtype=np.float64).copy(),
        propensity=propensity,
        baseline=np.asarray(log.baseline, dtype=np.int64).copy(),
        dropped=0,
        action_value=np.asarray(model.actions, dtype=np.float64)[np.asarray(log.action)],
    )

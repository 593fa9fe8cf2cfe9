"""The per-set record: one row per simulated (or walked-through) set.

This module is the one definition of the record format shared by ``physio sim`` (JSON
Lines), the walkthrough's session log (the same JSONL plus a few columns of its own) and
the ``physio run`` logs (JSONL, CSV and Parquet, described by the data dictionary):
column names, their order, types, units and meanings; the robot's action string; the
builders of records from per-set arrays; and the JSONL text.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from ..compile import CompiledModel
from ..errors import PhysioError
from ..kernels.safety import GUARD_COLUMNS
from ..schema import EXERCISES, MODES, TOLERANCES
from ..schema.safety import SHIELD_RULES

__all__ = [
    "Column",
    "COLUMNS",
    "TAIL_COLUMNS",
    "WALKTHROUGH_COLUMNS",
    "SimulationResult",
    "record_arrays",
    "action_string",
    "columns_for",
    "record",
    "records_to_jsonl",
    "set_records",
    "set_table",
    "shield_names",
    "table_records",
]

ColumnType = Literal["integer", "number", "boolean", "string"]


@dataclass(frozen=True)
class Column:
    """One column of the per-set records."""

    name: str  # JSONL and Parquet name
    type: ColumnType
    unit: str  # "-" when the value has no unit
    description: str
    header: str = ""  # what the CSV header adds in brackets (the unit in words)
    nullable: bool = False  # JSON null (CSV empty, Parquet null) when there is no value

    @property
    def csv_name(self) -> str:
        """The spreadsheet header: the name with its unit."""
        return f"{self.name} ({self.header})" if self.header else self.name


# Every record starts with these, in this order; then one reward_<term> column per reward
# term (see columns_for), then TAIL_COLUMNS.
COLUMNS: tuple[Column, ...] = (
    Column("episode", "integer", "-", "Simulated session number within the policy (0-based)."),
    Column("set", "integer", "-", "Set number in the session (1-based)."),
    Column("phase", "integer", "-", "Phase of the session (1 or 2)."),
    Column("block", "integer", "-", "Exercise block in the session (1-based)."),
    Column("set_in_block", "integer", "-", "Set within the block (1-based)."),
    Column("exercise", "string", "-", "abduction, flexion or rotation (external rotation)."),
    Column("mode", "string", "-", "assistive, active or resistive."),
    Column("patient", "string", "-", "Patient profile id."),
    Column("tolerance", "string", "-", "Exertion tolerance group: low, average or high."),
    Column("pattern", "string", "-", "Daily performance pattern id."),
    Column("policy", "string", "-", "Policy that chose the instructions."),
    Column(
        "goal_reps", "integer", "reps", "Goal repetitions of the set in the plan.", header="reps"
    ),
    Column(
        "action",
        "number",
        "fraction",
        "Chosen adjustment of the goal, e.g. 0.1 = +10%.",
        header="fraction of goal",
    ),
    Column(
        "action_index",
        "integer",
        "-",
        "Index of the chosen adjustment in the policy's action grid (-1 when a person typed "
        "the reps in, in a walkthrough).",
    ),
    Column(
        "requested_reps",
        "integer",
        "reps",
        "Repetitions the policy (or a person) asked for, before the plan's safety limits.",
        header="reps",
    ),
    Column(
        "instructed_reps",
        "integer",
        "reps",
        "Repetitions the robot instructed, within the plan's safety limits (0: the set was "
        "skipped by a safety rule).",
        header="reps",
    ),
    Column(
        "shield",
        "string",
        "-",
        "The safety rule that changed the instruction (max_reps, min_reps, max_increase, "
        "max_decrease, ease_off_after, stop_if_pe_at_least, max_sets_at_high_pe, or "
        "confirmed_override when a person confirmed an instruction outside the limits); "
        "empty when the limits changed nothing.",
        nullable=True,
    ),
    Column(
        "baseline_reps",
        "integer",
        "reps",
        "Repetitions the patient could do in this set (hidden from the robot).",
        header="reps",
    ),
    Column(
        "achieved_reps",
        "integer",
        "reps",
        "Repetitions achieved (paper Eq. 1).",
        header="reps",
    ),
    Column(
        "pe_score",
        "number",
        "Borg CR10",
        "Perceived exertion of the set.",
        header="Borg CR10, 0-10",
    ),
    Column(
        "pe_asked",
        "boolean",
        "-",
        "Whether the robot asked for exertion after it.",
        header="true/false",
    ),
    Column(
        "observed_reps",
        "integer",
        "reps",
        "Repetitions the robot's IMU counter reported (achieved reps through the plan's "
        "declared perception error; equal to achieved_reps with perfect perception).",
        header="reps",
    ),
    Column(
        "reported_pe",
        "number",
        "Borg CR10",
        "Exertion score the robot heard (pe_score through the declared interpreter error); "
        "empty when it did not ask or did not understand the answer.",
        header="Borg CR10, 0-10",
        nullable=True,
    ),
    Column(
        "reward",
        "number",
        "reward",
        "Per-set reward (paper Eq. 2 by default).",
        header="per set, -1..1",
    ),
)

TAIL_COLUMNS: tuple[Column, ...] = (
    Column(
        "state",
        "integer",
        "-",
        "State code the policy observed before the set.",
        header="code",
    ),
    Column(
        "robot_action",
        "string",
        "-",
        "The robot's action string, e.g. instruct-active-abduction-set-2-reps-6.",
    ),
)

# What a walkthrough's session log adds after the columns of columns_for.
WALKTHROUGH_COLUMNS: tuple[Column, ...] = (
    Column("seed", "integer", "-", "Seed of the walkthrough session."),
    Column(
        "source",
        "string",
        "-",
        "Who decided the set: policy, wizard (a person typed the reps) or role-play "
        "(a person played the patient).",
    ),
    Column(
        "question",
        "string",
        "-",
        "What the robot asked about exertion; empty when it did not ask.",
        nullable=True,
    ),
    Column(
        "answer",
        "string",
        "-",
        "The patient's answer; empty when the robot did not ask.",
        nullable=True,
    ),
)


def columns_for(term_names: Sequence[str]) -> list[Column]:
    """Every column of a record, with one ``reward_<term>`` column per reward term."""
    terms = [
        Column(
            f"reward_{t}",
            "number",
            "reward",
            f"Raw value of term '{t}'.",
            header="unweighted term",
        )
        for t in term_names
    ]
    return [*COLUMNS, *terms, *TAIL_COLUMNS]


def action_string(mode: str, exercise: str, set_in_block: int, reps: int) -> str:
    """The Wizard-of-Oz action string, e.g. ``instruct-active-abduction-set-2-reps-6``."""
    return f"instruct-{mode}-{exercise}-set-{set_in_block}-reps-{reps}"


@dataclass
class SimulationResult:
    """Per-set arrays of a batch of simulated sessions ([episodes, sets])."""

    model: CompiledModel
    policy: str
    seed: int
    noise_sd: float | None
    patient_idx: np.ndarray
    pattern_idx: np.ndarray
    action: np.ndarray
    instructed: np.ndarray
    baseline: np.ndarray
    achieved: np.ndarray
    pe: np.ndarray
    asked: np.ndarray
    reward: np.ndarray
    terms: np.ndarray  # [episodes, sets, terms]
    state: np.ndarray
    observed: np.ndarray  # reps the robot counted
    reported: np.ndarray  # PE the robot heard; NaN when not asked or not understood
    requested: np.ndarray  # reps asked for before the safety shield
    shield: np.ndarray  # safety rule code (0: none; SHIELD_RULES[code - 1])
    guard: np.ndarray  # [episodes, sets, GUARD_COLUMNS] the shield's running counts
    returns: np.ndarray

    @property
    def n_episodes(self) -> int:
        """Number of simulated sessions."""
        return int(self.patient_idx.shape[0])

    def records(self) -> Iterator[dict[str, Any]]:
        """One JSON-ready dict per set, in episode then set order."""
        return set_records(self)


def record_arrays(model: CompiledModel, n: int) -> dict[str, np.ndarray]:
    """Zeroed per-set output arrays for ``n`` sessions (the SimulationResult fields)."""
    s = model.session.n_sets
    t = len(model.term_names)
    ints = (
        "action",
        "instructed",
        "baseline",
        "achieved",
        "asked",
        "state",
        "observed",
        "requested",
        "shield",
    )
    out = {name: np.zeros((n, s), dtype=np.int64) for name in ints}
    out.update({name: np.zeros((n, s), dtype=np.float64) for name in ("pe", "reward", "reported")})
    out["terms"] = np.zeros((n, s, t), dtype=np.float64)
    out["guard"] = np.zeros((n, s, GUARD_COLUMNS), dtype=np.int64)
    return out


def set_table(result: SimulationResult) -> dict[str, np.ndarray]:
    """The records as columns (episode-major, one row per set), in column order."""
    m = result.model
    sess = m.session
    n, s = int(result.patient_idx.shape[0]), sess.n_sets
    episode = np.repeat(np.arange(n), s)
    set_idx = np.tile(np.arange(s), n)
    patient = result.patient_idx[episode]
    pattern = result.pattern_idx[episode]
    modes = np.array(MODES, dtype=object)[sess.mode][set_idx]
    exercises = np.array(EXERCISES, dtype=object)[sess.exercise][set_idx]
    set_in_block = (sess.set_in_block + 1)[set_idx]
    action_index = result.action.reshape(-1)
    instructed = result.instructed.reshape(-1)
    table: dict[str, np.ndarray] = {
        "episode": episode,
        "set": set_idx + 1,
        "phase": (sess.phase + 1)[set_idx],
        "block": (sess.block + 1)[set_idx],
        "set_in_block": set_in_block,
        "exercise": exercises,
        "mode": modes,
        "patient": np.array(m.patient_ids, dtype=object)[patient],
        "tolerance": np.array(TOLERANCES, dtype=object)[m.cohort.tolerance[patient]],
        "pattern": np.array(m.pattern_ids, dtype=object)[pattern],
        "policy": np.full(n * s, result.policy, dtype=object),
        "goal_reps": sess.goal[set_idx],
        "action": m.actions[action_index],
        "action_index": action_index,
        "requested_reps": result.requested.reshape(-1),
        "instructed_reps": instructed,
        "shield": shield_names(result.shield.reshape(-1)),
        "baseline_reps": result.baseline.reshape(-1),
        "achieved_reps": result.achieved.reshape(-1),
        "pe_score": result.pe.reshape(-1),
        "pe_asked": result.asked.reshape(-1).astype(bool),
        "observed_reps": result.observed.reshape(-1),
        "reported_pe": result.reported.reshape(-1),
        "reward": result.reward.reshape(-1),
    }
    for t, name in enumerate(m.term_names):
        table[f"reward_{name}"] = result.terms[:, :, t].reshape(-1)
    table["state"] = result.state.reshape(-1)
    table["robot_action"] = np.array(
        [
            action_string(mo, ex, sb, ins)
            for mo, ex, sb, ins in zip(
                modes.tolist(),
                exercises.tolist(),
                set_in_block.tolist(),
                instructed.tolist(),
                strict=True,
            )
        ],
        dtype=object,
    )
    return table


_RULE_NAMES = np.array([None, *SHIELD_RULES], dtype=object)


def shield_names(codes: np.ndarray) -> np.ndarray:
    """Safety rule names of kernel rule codes (None where the shield changed nothing)."""
    return _RULE_NAMES[codes]


def table_records(
    table: Mapping[str, np.ndarray], columns: Sequence[Column]
) -> Iterator[dict[str, Any]]:
    """One JSON-ready dict per row of ``table`` (Python values; NaN and None are null)."""
    values = [table[c.name].tolist() for c in columns]
    names = [c.name for c in columns]
    nullable = [i for i, c in enumerate(columns) if c.nullable]
    for row in zip(*values, strict=True):
        rec = dict(zip(names, row, strict=True))
        for i in nullable:
            v = row[i]
            if v is not None and v != v:  # NaN: no value
                rec[names[i]] = None
        yield rec


def set_records(result: SimulationResult) -> Iterator[dict[str, Any]]:
    """One JSON-ready dict per set, in episode then set order."""
    return table_records(set_table(result), columns_for(result.model.term_names))


def record(
    values: Mapping[str, Any],
    term_names: Sequence[str],
    extra: Sequence[Column] = (),
) -> dict[str, Any]:
    """One record from its values by column name, in column order, as JSON-ready values.

    ``values`` must hold exactly the columns of :func:`columns_for` plus ``extra``.
    """
    columns = [*columns_for(term_names), *extra]
    names = {c.name for c in columns}
    missing = [c.name for c in columns if c.name not in values]
    unknown = [k for k in values if k not in names]
    if missing or unknown:
        raise PhysioError(f"a per-set record needs {missing} and has no column {unknown}")
    return {c.name: _json_value(c, values[c.name]) for c in columns}


_CONVERT: dict[str, Any] = {"integer": int, "number": float, "boolean": bool, "string": str}


def _json_value(column: Column, value: Any) -> Any:
    if value is None or (column.type == "number" and value != value):
        if not column.nullable:
            raise PhysioError(f"per-set record column '{column.name}' needs a value")
        return None
    return _CONVERT[column.type](value)


def records_to_jsonl(records: Iterable[dict[str, Any]]) -> Iterator[str]:
    """JSON Lines text (one compact object per line, fixed key order)."""
    for rec in records:
        yield json.dumps(rec, separators=(",", ":"), allow_nan=False) + "\n"

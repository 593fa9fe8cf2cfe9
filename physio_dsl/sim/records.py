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
from ..kernels.buffers import SetLog, log_fields
from ..kernels.safety import GUARD_COLUMNS
from ..schema import MODES, TOLERANCES
from ..schema.safety import PAIN_LEVELS, SHIELD_RULES

__all__ = [
    "Column",
    "COLUMNS",
    "PAIN_COLUMN",
    "ROM_COLUMN",
    "PROPENSITY_COLUMN",
    "TAIL_COLUMNS",
    "WALKTHROUGH_COLUMNS",
    "SESSION_COLUMNS",
    "LIVE_RECORD",
    "LATER_LIVE_COLUMNS",
    "WHEN_COLUMNS",
    "SimulationResult",
    "record_arrays",
    "logged_values",
    "action_string",
    "columns_for",
    "record",
    "records_to_jsonl",
    "set_records",
    "set_table",
    "shield_names",
    "rule_name",
    "pain_name",
    "pain_names",
    "table_records",
]

ColumnType = Literal["integer", "number", "boolean", "string", "list", "object"]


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
    Column("exercise", "string", "-", "The exercise id, e.g. abduction, flexion or rotation."),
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
        "max_decrease, ease_off_after, stop_if_pe_at_least, max_sets_at_high_pe, "
        "stop_if_pain, or confirmed_override when a person confirmed an instruction outside "
        "the limits); empty when the limits changed nothing.",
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
        "Repetitions the robot counted (live: as counted; simulated: achieved reps through "
        "the plan's declared perception error, equal to achieved_reps with perfect "
        "perception).",
        header="reps",
    ),
    Column(
        "reported_pe",
        "number",
        "Borg CR10",
        "Exertion score the robot heard (simulated: pe_score through the declared "
        "interpreter error); empty when it did not ask or did not understand the answer.",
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


# The pain heard in a set's answer: a column of every live session's log, and of the
# records of a model in which pain is heard (columns_for).
PAIN_COLUMN = Column(
    "pain",
    "string",
    "-",
    "The pain the words reported, read apart from the score: none, mentioned or strong "
    "(simulated: what the patient profile's pain rates drew); empty when no words were read "
    "or the robot did not ask.",
    nullable=True,
)


# The range of motion measured in a set: a column of every live session's log, and of the
# records of a model that measures ROM (columns_for).
ROM_COLUMN = Column(
    "rom",
    "number",
    "degrees",
    "The range of motion measured in the set, in degrees (simulated: the patient profile's "
    "declared ROM decline through its measurement error; live: sent by the robot or counted "
    "from its IMU recording); empty when none was measured or the set was skipped.",
    nullable=True,
)


# The behaviour policy's probability of the action taken: a column of the records of a model
# that explores (columns_for), which off-policy evaluation (physio ope) reads.
PROPENSITY_COLUMN = Column(
    "propensity",
    "number",
    "probability",
    "Probability with which the behaviour policy chose this set's action, exploring within "
    "the safety limits (1.0 for a rule's own action when it did not explore).",
    header="0-1",
)


# What a session of physio serve records beside the columns above: who it was with, who
# changed or counted the set, what was heard and how, and when it happened.
SESSION_COLUMNS: tuple[Column, ...] = (
    Column("patient_id", "string", "-", "The patient's pseudonymous id (no names)."),
    Column(
        "override",
        "integer",
        "reps",
        "The reps the operator set for the set; empty: the policy's.",
        header="reps",
        nullable=True,
    ),
    Column(
        "confirmed",
        "boolean",
        "-",
        "The override was outside the safety limits and confirmed.",
        header="true/false",
    ),
    Column(
        "counted_by",
        "string",
        "-",
        "Who counted the reps: robot or operator (a count was sent), imu (counted from a "
        "recording) or model (played by the patient model: simulated, or skipped by a rule).",
    ),
    Column(
        "imu_file",
        "string",
        "-",
        "The IMU recording counted (a path, or the copy of an uploaded one in the log "
        "folder); empty unless counted_by is imu.",
        nullable=True,
    ),
    Column(
        "reading",
        "string",
        "-",
        "What gave reported_pe: number (a number was said), pe (a score was sent), scale "
        "(tapped on the 0-10 scale), the interpreter that read the words (rules, embed, llm), "
        "or model (simulated); empty when nothing was heard.",
        nullable=True,
    ),
    Column(
        "confidence",
        "number",
        "-",
        "The speech recogniser's confidence in the answer read (0-1); empty when not sent.",
        header="0-1",
        nullable=True,
    ),
    Column(
        "alternatives",
        "list",
        "-",
        "The recogniser's other readings of the answer (n-best), as sent.",
    ),
    Column(
        "attempts",
        "integer",
        "-",
        "How many times the question was asked before it was answered (0: not asked).",
    ),
    PAIN_COLUMN,
    Column(
        "body_part",
        "string",
        "-",
        "The body part named with the pain (shoulder, lower back); empty when none was.",
        nullable=True,
    ),
    ROM_COLUMN,
    Column(
        "rom_source",
        "string",
        "-",
        "Where the rom came from: robot or operator (sent in the observation), imu (measured "
        "in its recording) or model (the patient model's); empty when there is no rom.",
        nullable=True,
    ),
    Column(
        "started_at",
        "string",
        "UTC",
        "When the set was instructed (ISO 8601, UTC).",
        nullable=True,
    ),
    Column(
        "ended_at",
        "string",
        "UTC",
        "When the set was done: its observation or its answer arrived (ISO 8601, UTC).",
        nullable=True,
    ),
    Column(
        "rest",
        "object",
        "-",
        "The rest before the set: {rule, seconds, started_at, ended_at, ended_by: timer, "
        "operator or simulated}; empty when there was none.",
        nullable=True,
    ),
    Column(
        "notes",
        "list",
        "-",
        "What fell back while the set was played (a broken perception backend), in words.",
    ),
)
# The columns of a live (not simulated) set in physio serve's log: only what was instructed,
# counted and heard, never the patient model's hidden baseline, PE or reward.
LIVE_RECORD: tuple[Column, ...] = tuple(
    {c.name: c for c in (*COLUMNS, *TAIL_COLUMNS, *WALKTHROUGH_COLUMNS, *SESSION_COLUMNS)}[name]
    for name in (
        "set",
        "phase",
        "block",
        "set_in_block",
        "exercise",
        "mode",
        "patient_id",
        "tolerance",
        "policy",
        "goal_reps",
        "action",
        "action_index",
        "requested_reps",
        "instructed_reps",
        "shield",
        "source",
        "override",
        "confirmed",
        "observed_reps",
        "counted_by",
        "imu_file",
        "pe_asked",
        "question",
        "reported_pe",
        "answer",
        "reading",
        "confidence",
        "alternatives",
        "attempts",
        "pain",
        "body_part",
        "rom",
        "rom_source",
        "state",
        "robot_action",
        "started_at",
        "ended_at",
        "rest",
        "notes",
    )
)
# Columns whose values say when, not what: a resumed session's replay keeps the logged ones.
WHEN_COLUMNS = ("started_at", "ended_at", "rest")
# Columns added to physio-session/2 after its first logs: an older line lacks them, which
# means nothing heard or measured (null), so a session logged then still resumes.
LATER_LIVE_COLUMNS = ("pain", "body_part", "rom", "rom_source")


def columns_for(
    term_names: Sequence[str], pain: bool = False, rom: bool = False, explore: bool = False
) -> list[Column]:
    """Every column of a record, with one ``reward_<term>`` column per reward term, and
    with ``pain`` (a model in which pain is heard, ``CompiledModel.hears_pain``) the
    pain column after ``reported_pe``, with ``rom`` (``CompiledModel.measures_rom``) the
    rom column after them, with ``explore`` (a model that explores) the propensity
    column after ``state``; without them the columns are those of a model without pain,
    ROM or exploration, exactly."""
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
    base = list(COLUMNS)
    after = [c.name for c in base].index("reported_pe") + 1
    if rom:
        base.insert(after, ROM_COLUMN)
    if pain:
        base.insert(after, PAIN_COLUMN)
    tail = list(TAIL_COLUMNS)
    if explore:
        tail.insert([c.name for c in tail].index("state") + 1, PROPENSITY_COLUMN)
    return [*base, *terms, *tail]


def action_string(mode: str, exercise: str, set_in_block: int, reps: int) -> str:
    """The Wizard-of-Oz action string, e.g. ``instruct-active-abduction-set-2-reps-6``."""
    return f"instruct-{mode}-{exercise}-set-{set_in_block}-reps-{reps}"


@dataclass
class SimulationResult:
    """A batch of simulated sessions: who was simulated, and the per-set :class:`SetLog`
    ([episodes, sets]) the kernels filled. Its fields read as attributes (``result.pe``)."""

    model: CompiledModel
    policy: str
    seed: int
    noise_sd: float | None
    patient_idx: np.ndarray
    pattern_idx: np.ndarray
    log: SetLog
    returns: np.ndarray

    def __getattr__(self, name: str) -> Any:
        # The per-set arrays by their SetLog names (result.instructed, result.reported...).
        if name in _LOG_FIELDS:
            return getattr(self.__dict__["log"], name)
        raise AttributeError(name)

    @property
    def n_episodes(self) -> int:
        """Number of simulated sessions."""
        return int(self.patient_idx.shape[0])

    def records(self) -> Iterator[dict[str, Any]]:
        """One JSON-ready dict per set, in episode then set order."""
        return set_records(self)


_LOG_FIELDS = log_fields()


def record_arrays(model: CompiledModel, n: int) -> SetLog:
    """An empty per-set log for ``n`` sessions ([n, sets], as :class:`SetLog` declares;
    each field at its ``fill``, zero but for the fields only some models write)."""
    s = model.session.n_sets
    widths = {"": (), "terms": (len(model.term_names),), "guard": (GUARD_COLUMNS,)}
    return SetLog(
        *(
            np.full((n, s, *widths[f.width]), f.fill, dtype=getattr(np, f.dtype))
            for f in _LOG_FIELDS.values()
        )
    )


def logged_values(log: SetLog, s: int) -> dict[str, Any]:
    """Set ``s`` of a one-session log as its record columns (what :class:`SetLog`
    declares, one value per set), in Python types: None for no value (no rule, no PE heard)."""
    out: dict[str, Any] = {}
    for name, field in _LOG_FIELDS.items():
        if not field.column or field.width:
            continue
        value = getattr(log, name)[s].item()
        if field.column == "shield":
            value = rule_name(value)
        elif field.column == "pain":
            value = pain_name(value)
        elif field.column == "pe_asked":
            value = bool(value)
        elif isinstance(value, float) and value != value:
            value = None
        out[field.column] = value
    return out


# Record columns read from the log with a conversion (the rest are the log's values).
_FROM_LOG: dict[str, Any] = {
    "pe_asked": lambda v: v.astype(bool),
    "shield": lambda v: shield_names(v),
    "pain": lambda v: pain_names(v),
}


def set_table(result: SimulationResult) -> dict[str, np.ndarray]:
    """The records as columns (episode-major, one row per set): the session's structure,
    the cohort, and every column :class:`SetLog` declares."""
    m = result.model
    sess = m.session
    n, s = int(result.patient_idx.shape[0]), sess.n_sets
    episode = np.repeat(np.arange(n), s)
    set_idx = np.tile(np.arange(s), n)
    patient = result.patient_idx[episode]
    pattern = result.pattern_idx[episode]
    modes = np.array(MODES, dtype=object)[sess.mode][set_idx]
    exercises = np.array(m.exercise_names, dtype=object)[sess.exercise][set_idx]
    set_in_block = (sess.set_in_block + 1)[set_idx]
    log = result.log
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
        "action": m.actions[log.action.reshape(-1)],
    }
    for name, field in _LOG_FIELDS.items():
        values = getattr(log, name)
        if field.width == "terms":
            for t, term in enumerate(m.term_names):
                table[f"{field.column}{term}"] = values[:, :, t].reshape(-1)
        elif field.column:
            flat = values.reshape(-1)
            convert = _FROM_LOG.get(field.column)
            table[field.column] = flat if convert is None else convert(flat)
    table["robot_action"] = np.array(
        [
            action_string(mo, ex, sb, ins)
            for mo, ex, sb, ins in zip(
                modes.tolist(),
                exercises.tolist(),
                set_in_block.tolist(),
                table["instructed_reps"].tolist(),
                strict=True,
            )
        ],
        dtype=object,
    )
    return table


_RULE_NAMES = np.array([None, *SHIELD_RULES], dtype=object)


def rule_name(code: int) -> str | None:
    """The safety rule of a kernel rule code (None where the shield changed nothing)."""
    return _RULE_NAMES[int(code)]  # type: ignore[no-any-return]


def shield_names(codes: np.ndarray) -> np.ndarray:
    """Safety rule names of kernel rule codes (None where the shield changed nothing)."""
    return _RULE_NAMES[codes]


# Kernel pain codes -1..2 (physio_dsl.kernels.pain) as names, shifted by one.
_PAIN_NAMES = np.array([None, *PAIN_LEVELS], dtype=object)


def pain_name(code: int) -> str | None:
    """The pain level of a kernel pain code (None: no pain heard)."""
    return _PAIN_NAMES[int(code) + 1]  # type: ignore[no-any-return]


def pain_names(codes: np.ndarray) -> np.ndarray:
    """Pain levels of kernel pain codes (None where no pain was heard)."""
    return _PAIN_NAMES[codes + 1]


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
    model = result.model
    columns = columns_for(
        model.term_names, model.hears_pain, model.measures_rom, model.explore > 0.0
    )
    return table_records(set_table(result), columns)


def record(
    values: Mapping[str, Any],
    term_names: Sequence[str],
    extra: Sequence[Column] = (),
    pain: bool = False,
    rom: bool = False,
    explore: bool = False,
) -> dict[str, Any]:
    """One record from its values by column name, in column order, as JSON-ready values.

    ``values`` must hold exactly the columns of :func:`columns_for` (with ``pain`` and
    ``explore``) plus ``extra``.
    """
    columns = [*columns_for(term_names, pain, rom, explore), *extra]
    names = {c.name for c in columns}
    missing = [c.name for c in columns if c.name not in values]
    unknown = [k for k in values if k not in names]
    if missing or unknown:
        raise PhysioError(f"a per-set record needs {missing} and has no column {unknown}")
    return {c.name: _json_value(c, values[c.name]) for c in columns}


_CONVERT: dict[str, Any] = {
    "integer": int,
    "number": float,
    "boolean": bool,
    "string": str,
    "list": list,
    "object": dict,
}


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

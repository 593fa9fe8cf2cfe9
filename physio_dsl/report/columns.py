"""The per-set log table: its columns, units and descriptions (the data dictionary)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..schema import EXERCISES, MODES, TOLERANCES
from ..sim.simulate import SimulationResult

__all__ = ["Column", "COLUMNS", "columns_for", "log_table"]


@dataclass(frozen=True)
class Column:
    """One column of the per-set logs."""

    name: str  # JSONL and Parquet name (the same as ``physio sim``)
    csv_name: str  # spreadsheet header, with the unit
    unit: str
    description: str


COLUMNS: tuple[Column, ...] = (
    Column("policy", "policy", "-", "Policy that chose the instructions."),
    Column("episode", "episode", "-", "Simulated session number within the policy (0-based)."),
    Column("set", "set", "-", "Set number in the session (1-based)."),
    Column("phase", "phase", "-", "Phase of the session (1 or 2)."),
    Column("block", "block", "-", "Exercise block in the session (1-based)."),
    Column("set_in_block", "set_in_block", "-", "Set within the block (1-based)."),
    Column("exercise", "exercise", "-", "abduction, flexion or rotation (external rotation)."),
    Column("mode", "mode", "-", "assistive, active or resistive."),
    Column("patient", "patient", "-", "Patient profile id."),
    Column("tolerance", "tolerance", "-", "Exertion tolerance group: low, average or high."),
    Column("pattern", "pattern", "-", "Daily performance pattern id."),
    Column("goal_reps", "goal_reps (reps)", "reps", "Goal repetitions of the set in the plan."),
    Column(
        "action", "action (fraction of goal)", "fraction", "Chosen adjustment, e.g. 0.1 = +10%."
    ),
    Column(
        "instructed_reps", "instructed_reps (reps)", "reps", "Repetitions the robot instructed."
    ),
    Column(
        "baseline_reps",
        "baseline_reps (reps)",
        "reps",
        "Repetitions the patient could do in this set (hidden from the robot).",
    ),
    Column("achieved_reps", "achieved_reps (reps)", "reps", "Repetitions achieved (paper Eq. 1)."),
    Column("pe_score", "pe_score (Borg CR10, 0-10)", "Borg CR10", "Perceived exertion of the set."),
    Column(
        "pe_asked", "pe_asked (true/false)", "-", "Whether the robot asked for exertion after it."
    ),
    Column(
        "observed_reps",
        "observed_reps (reps)",
        "reps",
        "Repetitions the robot's IMU counter reported (achieved reps through the plan's "
        "declared perception error; equal to achieved_reps with perfect perception).",
    ),
    Column(
        "reported_pe",
        "reported_pe (Borg CR10, 0-10)",
        "Borg CR10",
        "Exertion score the robot heard (pe_score through the declared interpreter error); "
        "empty when it did not ask or did not understand the answer.",
    ),
    Column(
        "reward", "reward (per set, -1..1)", "reward", "Per-set reward (paper Eq. 2 by default)."
    ),
)


def columns_for(term_names: tuple[str, ...]) -> list[Column]:
    """All columns, with one ``reward_<term>`` column per reward term."""
    terms = [
        Column(
            f"reward_{t}", f"reward_{t} (unweighted term)", "reward", f"Raw value of term '{t}'."
        )
        for t in term_names
    ]
    tail = [
        Column("state", "state (code)", "-", "State code the policy observed before the set."),
        Column(
            "robot_action",
            "robot_action",
            "-",
            "The robot's action string, e.g. instruct-active-abduction-set-2-reps-6.",
        ),
    ]
    return [*COLUMNS, *terms, *tail]


def log_table(result: SimulationResult) -> dict[str, np.ndarray]:
    """Columnar per-set log of a simulation (episode-major, one row per set)."""
    m = result.model
    sess = m.session
    n, s = result.n_episodes, sess.n_sets
    episode = np.repeat(np.arange(n), s)
    set_idx = np.tile(np.arange(s), n)
    patient = result.patient_idx[episode]
    pattern = result.pattern_idx[episode]
    modes = np.array(MODES, dtype=object)[sess.mode][set_idx]
    exercises = np.array(EXERCISES, dtype=object)[sess.exercise][set_idx]
    set_in_block = (sess.set_in_block + 1)[set_idx]
    instructed = result.instructed.reshape(-1)
    table: dict[str, np.ndarray] = {
        "policy": np.full(n * s, result.policy, dtype=object),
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
        "goal_reps": sess.goal[set_idx],
        "action": m.actions[result.action.reshape(-1)],
        "instructed_reps": instructed,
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
            f"instruct-{mo}-{ex}-set-{sb}-reps-{ins}"
            for mo, ex, sb, ins in zip(modes, exercises, set_in_block, instructed, strict=True)
        ],
        dtype=object,
    )
    return table

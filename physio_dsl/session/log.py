"""A session's log: the ``physio sim`` per-set records plus who said what.

Each finished set becomes one record with the columns of ``physio sim`` and those of
:data:`~physio_dsl.sim.records.WALKTHROUGH_COLUMNS` (the seed, whether the policy, a
wizard or a role-player decided the set, the question asked and the answer given). The log
is written as JSON Lines, atomically.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from dataclasses import fields
from pathlib import Path
from typing import Any

from ..atomic import write_lines_atomic
from ..errors import PhysioError
from ..schema import PatientProfile, PerformancePattern
from ..sim.records import COLUMNS, TAIL_COLUMNS, WALKTHROUGH_COLUMNS, record, records_to_jsonl
from ..sim.session import SetOutcome
from .slots import SetSlot
from .views import SetRecord

__all__ = ["session_records", "write_session_log"]

_OUTCOME_FIELDS = {f.name for f in fields(SetOutcome)}


def session_records(
    sets: Sequence[SetRecord],
    slots: Sequence[SetSlot],
    patient: PatientProfile,
    pattern: PerformancePattern,
    policy: str,
    seed: int,
    term_names: Sequence[str],
    pain: bool = False,
    rom: bool = False,
    explore: bool = False,
) -> Iterator[dict[str, Any]]:
    """One dict per finished set, in the ``physio sim`` record format plus the columns
    of :data:`~physio_dsl.sim.records.WALKTHROUGH_COLUMNS` (seed, source, answers);
    ``pain``: the model hears pain, ``rom``: it measures ROM, ``explore``: the policy
    explores, and the records have their columns (pain, rom, propensity)."""
    for rec in sets:
        o = rec.outcome
        # The record columns a set outcome holds by the same name (from the per-set log),
        # then where the set is, who played it, and what was said.
        values: dict[str, Any] = {
            c.name: getattr(o, c.name)
            for c in (*COLUMNS, *TAIL_COLUMNS)
            if c.name in _OUTCOME_FIELDS
        }
        if pain:
            values["pain"] = o.pain
        if rom:
            values["rom"] = o.rom
        if explore:
            values["propensity"] = o.propensity
        values.update(
            {
                "episode": 0,
                "set": o.set_number,
                "block": slots[o.set_number - 1].block,
                "patient": patient.id,
                "tolerance": patient.tolerance,
                "pattern": pattern.id,
                "policy": policy,
                **{f"reward_{name}": value for name, value in o.terms.items()},
                "robot_action": rec.instruction.action_string,
                "seed": seed,
                "source": (
                    "role-play" if rec.reply.source == "role-play" else rec.instruction.source
                ),
                "question": rec.reply.question,
                "answer": rec.reply.answer,
            }
        )
        yield record(values, term_names, WALKTHROUGH_COLUMNS, pain, rom, explore)


def write_session_log(records: Iterable[dict[str, Any]], path: str | Path) -> Path:
    """Write the records as JSON Lines, atomically (a reader never sees half a file).

    Raises:
        PhysioError: when the folder does not exist (it is not created: a mistyped
            folder should not quietly appear) or the file cannot be written.
    """
    target = Path(path)
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        raise PhysioError(f"cannot write {target}: folder {folder} does not exist")
    write_lines_atomic(target, records_to_jsonl(records))
    return target

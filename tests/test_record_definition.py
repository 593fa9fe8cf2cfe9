"""The per-set record has one definition: :class:`~physio_dsl.kernels.buffers.SetLog`.

Every other form of it is derived from SetLog's declared fields (the batch arrays, the
record table and its columns, the session logs) or checked against them here (the typed
:class:`~physio_dsl.sim.session.SetOutcome`). The scan fails when a class anywhere in the
package declares most of the record's quantities again: a second definition to keep in step.
"""

from __future__ import annotations

import ast
import dataclasses
from pathlib import Path

from physio_dsl.kernels.buffers import log_fields
from physio_dsl.sim.records import COLUMNS, PAIN_COLUMN, PROPENSITY_COLUMN, ROM_COLUMN
from physio_dsl.sim.session import SetOutcome

PACKAGE = Path(__file__).absolute().parent.parent / "physio_dsl"
FIELDS = log_fields()
# One value per set, shown in the records: what SetOutcome and the logs carry.
LOGGED = [f.column for f in FIELDS.values() if f.column and not f.width]
# The one definition; the typed view checked against it below; and what physio ope reads
# back from logs by the record's column names (a subset, with the reader's missing values).
ALLOWED = {
    ("kernels/buffers.py", "SetLog"),
    ("sim/session.py", "SetOutcome"),
    ("ope/logs.py", "LoggedSessions"),
}


def _declared(node: ast.ClassDef) -> set[str]:
    return {
        n.target.id
        for n in node.body
        if isinstance(n, ast.AnnAssign) and isinstance(n.target, ast.Name)
    }


def test_set_outcome_carries_exactly_the_logged_columns() -> None:
    names = [f.name for f in dataclasses.fields(SetOutcome)]
    assert sorted(names[names.index("action_index") :]) == sorted([*LOGGED, "terms"])


def test_every_logged_column_is_a_declared_record_column() -> None:
    declared = {c.name for c in (*COLUMNS, PAIN_COLUMN, ROM_COLUMN, PROPENSITY_COLUMN)}
    declared.add("state")  # a tail column (TAIL_COLUMNS)
    assert set(LOGGED) <= declared


def test_no_second_definition_of_the_record() -> None:
    quantities = set(FIELDS) | set(LOGGED)
    most = len(LOGGED) // 2 + 1
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        where = path.relative_to(PACKAGE).as_posix()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ClassDef) and (where, node.name) not in ALLOWED:
                again = _declared(node) & quantities
                if len(again) >= most:
                    found.append(f"{where}: {node.name} declares {sorted(again)}")
    assert not found, "the per-set record is defined again (derive it from SetLog):\n" + "\n".join(
        found
    )


def test_the_scan_sees_a_copy(tmp_path: Path) -> None:
    copy = ast.parse(
        "class Row:\n" + "".join(f"    {name}: int\n" for name in LOGGED[: len(LOGGED) // 2 + 1])
    )
    (node,) = [n for n in ast.walk(copy) if isinstance(n, ast.ClassDef)]
    assert len(_declared(node) & set(LOGGED)) >= len(LOGGED) // 2 + 1

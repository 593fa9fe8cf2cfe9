"""The labelled development answers the embedding reader searches, shipped as package data.

``data/pe_examples.csv`` is generated from the development CSVs in the repository's
``perception/`` folder (:data:`SOURCES`; never ``pe_heldout5.csv``, the set kept out) so
that an installed package, which has no ``perception/`` folder, still has them. Regenerate
it after editing one of them::

    python -m physio_dsl.perception.examples perception

A test regenerates it and fails when it differs from the file shipped.
"""

from __future__ import annotations

import csv
import io
from functools import lru_cache
from pathlib import Path

from ._data import data_file

__all__ = ["EXAMPLES_FILE", "SOURCES", "Example", "labelled_examples", "write_examples"]

SOURCES: tuple[str, ...] = (
    "pe_answers",
    "pe_dev_g",
    "pe_dev_g2",
    "pe_dev_g3",
    "pe_heldout",
    "pe_heldout2",
    "pe_heldout3",
    "pe_heldout4",
)
"""The development CSVs the examples are made from, in this order."""
EXAMPLES_FILE = "pe_examples.csv"
_COLUMNS = ("source", "label", "text")

Example = tuple[str, float | None, str]
"""(source file, Borg CR10 label or None for off-topic, answer)."""


def write_examples(folder: Path, names: tuple[str, ...] | list[str] = SOURCES) -> str:
    """The text of ``data/pe_examples.csv`` made from the labelled CSVs ``folder/<name>.csv``."""
    out = io.StringIO()
    out.write(
        "# Labelled development answers the embedding reader searches (generated: do not edit).\n"
        "# Made by `python -m physio_dsl.perception.examples perception` from "
        + ", ".join(names)
        + ".\n"
    )
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(_COLUMNS)
    for name in names:
        text = (folder / f"{name}.csv").read_text(encoding="utf-8-sig")
        for row in csv.DictReader(text.splitlines()):
            raw = (row["label"] or "").strip()
            writer.writerow((name, repr(float(raw)) if raw else "", row["text"] or ""))
    return out.getvalue()


@lru_cache(maxsize=1)
def labelled_examples() -> tuple[Example, ...]:
    """The shipped examples, read once per process."""
    lines = data_file(EXAMPLES_FILE).read_text(encoding="utf-8").splitlines(keepends=True)
    skip = next(i for i, ln in enumerate(lines) if not ln.startswith("#"))  # the header
    rows = csv.DictReader(io.StringIO("".join(lines[skip:])))
    return tuple(
        (row["source"], float(row["label"]) if row["label"] else None, row["text"]) for row in rows
    )


if __name__ == "__main__":  # pragma: no cover - regenerates data/pe_examples.csv
    import sys

    folder = Path(sys.argv[1] if len(sys.argv) > 1 else "perception")
    Path(str(data_file(EXAMPLES_FILE))).write_text(write_examples(folder), encoding="utf-8")

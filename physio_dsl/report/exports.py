"""Per-set logs as JSONL, CSV and Parquet, and the data dictionary that describes them.

Every file is written to a temporary name and renamed into place, so an interrupted run
never leaves a half-written log.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from ..atomic import write_file_atomic, write_text_atomic
from ..errors import PhysioError
from ..sim.records import Column

__all__ = [
    "DEFAULT_LOGS",
    "arrow_table",
    "LOG_FORMATS",
    "log_formats",
    "write_logs",
    "data_dictionary_markdown",
]

# Log format -> file. Parquet alone by default: the same rows as CSV are ~60x larger.
LOG_FORMATS = {"parquet": "sets.parquet", "csv": "sets.csv", "jsonl": "sets.jsonl.gz"}
DEFAULT_LOGS: tuple[str, ...] = ("parquet",)


def log_formats(text: str) -> tuple[str, ...]:
    """The formats of ``--logs csv,jsonl,parquet`` (in that order, each once)."""
    asked = [part.strip().lower() for part in text.split(",") if part.strip()]
    unknown = [a for a in asked if a not in LOG_FORMATS]
    if unknown or not asked:
        raise PhysioError(
            f"--logs takes a comma-separated list of {', '.join(LOG_FORMATS)}, got '{text}'"
        )
    return tuple(f for f in LOG_FORMATS if f in asked)


_BOM = b"\xef\xbb\xbf"  # so spreadsheet programs read the CSV as UTF-8


def arrow_table(tables: list[dict[str, np.ndarray]], columns: list[Column]) -> Any:
    """The rows of ``tables`` (column arrays by name), one after the other, as a pyarrow
    table of ``columns``."""
    import pyarrow as pa

    merged = {c.name: np.concatenate([t[c.name] for t in tables]) for c in columns}
    arrays = []
    for c in columns:
        values = merged[c.name]
        # from_pandas: NaN becomes null (reported_pe when no score was heard).
        arrays.append(
            pa.array(values.tolist() if values.dtype == object else values, from_pandas=True)
        )
    return pa.table(arrays, names=[c.name for c in columns])


def write_logs(
    folder: Path,
    tables: list[dict[str, np.ndarray]],
    columns: list[Column],
    formats: tuple[str, ...] = DEFAULT_LOGS,
) -> None:
    """Write the per-set logs in ``formats`` (sets.parquet, sets.csv — UTF-8 with BOM,
    units in headers — and sets.jsonl.gz) and the data dictionary; a log of a format not
    asked for, left by an earlier run, is removed (it would describe another run)."""
    try:
        import pyarrow.csv as pacsv
        import pyarrow.parquet as pq
    except ImportError:
        raise PhysioError("writing logs needs pyarrow: pip install 'physio-dsl[report]'") from None
    folder.mkdir(parents=True, exist_ok=True)
    table = arrow_table(tables, columns)

    def parquet(tmp: Path) -> None:
        pq.write_table(table, tmp, compression="zstd")

    def csv(tmp: Path) -> None:
        with tmp.open("wb") as fh:
            fh.write(_BOM)
            pacsv.write_csv(table.rename_columns([c.csv_name for c in columns]), fh)

    def jsonl(tmp: Path) -> None:
        # gzip: a full evaluation is about a million rows (hundreds of MB as plain text);
        # pandas and polars read .jsonl.gz directly. mtime 0 keeps the bytes reproducible.
        frame = table.to_pandas()
        frame.to_json(
            tmp,
            orient="records",
            lines=True,
            double_precision=15,
            force_ascii=False,
            compression={"method": "gzip", "compresslevel": 1, "mtime": 0},
        )

    writers = {"parquet": parquet, "csv": csv, "jsonl": jsonl}
    for fmt, name in LOG_FORMATS.items():
        if fmt in formats:
            write_file_atomic(folder / name, writers[fmt])
        else:
            (folder / name).unlink(missing_ok=True)
    write_text_atomic(folder / "data_dictionary.md", data_dictionary_markdown(columns, formats))
    write_text_atomic(
        folder / "data_dictionary.json",
        json.dumps(
            [
                {
                    "name": c.name,
                    "csv_name": c.csv_name,
                    "type": c.type,
                    "nullable": c.nullable,
                    "unit": c.unit,
                    "description": c.description,
                }
                for c in columns
            ],
            indent=2,
        )
        + "\n",
    )


_FORMAT_WORDS = {
    "parquet": "`sets.parquet`",
    "csv": "`sets.csv`",
    "jsonl": "`sets.jsonl.gz` (gzip-compressed JSON Lines)",
}


def data_dictionary_markdown(columns: list[Column], formats: tuple[str, ...] = DEFAULT_LOGS) -> str:
    """The columns of the per-set logs as a Markdown table."""
    files = " and ".join(_FORMAT_WORDS[f] for f in formats)
    lines = [
        "# Data dictionary: per-set logs",
        "",
        f"{files} {'hold' if len(formats) > 1 else 'holds'} one row per simulated set of",
        "every evaluated session, for every policy (`physio run --logs csv,jsonl,parquet`",
        "writes the others too). JSONL and Parquet use the names below (the same as",
        "`physio sim`); a CSV header adds the unit, and the CSV is UTF-8 with a byte order",
        "mark so that spreadsheet programs open it correctly.",
        "",
        "| column | CSV header | type | unit | meaning |",
        "|---|---|---|---|---|",
    ]
    for c in columns:
        kind = f"{c.type} or empty" if c.nullable else c.type
        lines.append(f"| `{c.name}` | `{c.csv_name}` | {kind} | {c.unit} | {c.description} |")
    return "\n".join(lines) + "\n"

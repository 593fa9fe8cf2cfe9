"""``physio bench``: throughput and JIT figures, measured in the same run."""

from __future__ import annotations

from pathlib import Path

from rich.table import Table

from ..bench.kernel import run_all, shipped_plan_path
from .console import console, print_json, styled


def bench(plan: Path | None, seconds: float, json_out: bool, train: bool) -> None:
    """Measure and print the figures (a table on stderr, JSON on stdout with ``json_out``)."""
    figures = run_all(plan or shipped_plan_path(), seconds, train)
    if json_out:
        print_json(figures)
    table = Table(title="physio bench")
    table.add_column("section")
    table.add_column("figure")
    table.add_column("value", justify="right")
    for section, values in figures.items():
        for key, value in values.items():
            shown = f"{value:,.3f}" if abs(value) < 1000 else f"{value:,.0f}"
            table.add_row(styled(section), styled(key), shown)
    console().print(table)

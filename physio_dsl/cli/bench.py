"""``physio bench``: throughput and JIT figures, measured in the same run."""

from __future__ import annotations

from pathlib import Path

import typer

from .app import app
from .console import err_console, print_json


@app.command()
def bench(
    plan: Path | None = typer.Option(
        None, "--plan", help="Plan to simulate (default: paper_uniform_10)."
    ),
    seconds: float = typer.Option(
        1.5, "--seconds", min=0.1, max=60.0, help="Time per measurement."
    ),
    json_out: bool = typer.Option(False, "--json", help="Print the figures as JSON on stdout."),
) -> None:
    """Kernel vs pure-Python gymnasium twin set-steps per second, and JIT compile times."""
    from rich.table import Table

    from ..bench import run_all, shipped_plan_path

    figures = run_all(plan or shipped_plan_path(), seconds)
    if json_out:
        print_json(figures)
    table = Table(title="physio bench")
    table.add_column("section")
    table.add_column("figure")
    table.add_column("value", justify="right")
    for section, values in figures.items():
        for key, value in values.items():
            table.add_row(section, key, f"{value:,.3f}" if value < 1000 else f"{value:,.0f}")
    err_console.print(table)

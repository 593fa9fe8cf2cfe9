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
    train: bool = typer.Option(
        True, "--train/--no-train", help="Also time Q-learning against PPO (needs torch)."
    ),
) -> None:
    """Kernel vs pure-Python gymnasium twin, JIT times, and Q-learning vs PPO throughput."""
    from rich.table import Table

    from ..bench.kernel import run_all, shipped_plan_path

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
            table.add_row(section, key, shown)
    err_console.print(table)

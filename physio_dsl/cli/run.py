"""``physio run``: train or reuse, evaluate and report every plan given."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import typer

from .app import app
from .console import err_console, finish


@app.command()
def run(
    plans: list[Path] = typer.Argument(..., help="Exercise plan files (e.g. plans/*.yaml)."),
    out: Path = typer.Option(Path("reports"), "--out", help="Folder for the report folders."),
    jobs: int = typer.Option(
        0, "--jobs", min=0, max=64, help="Plans evaluated in parallel (0: one per core)."
    ),
    seed: int | None = typer.Option(None, "--seed", min=0, help="Override every plan's seed."),
    episodes: int | None = typer.Option(
        None, "--episodes", min=1, max=1_000_000, help="Override sessions per cell."
    ),
    force: bool = typer.Option(False, "--force", help="Retrain learned policies even if cached."),
) -> None:
    """Evaluate every plan's policies over its cohort and write DIR/<plan>/ reports.

    Learned policies are trained once and cached by config hash under DIR/policies/.
    A broken plan is reported (file, line, message) and the others still complete;
    the exit code is 1 when any plan failed.
    """
    from rich.progress import BarColumn, Progress, TaskID, TextColumn, TimeElapsedColumn
    from rich.table import Table

    from ..report.batch import PlanOutcome, run_batch

    n_jobs = jobs or (os.cpu_count() or 1)
    progress = Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        TextColumn("{task.fields[stage]}"),
        TimeElapsedColumn(),
        console=err_console,
        transient=False,
    )
    tasks: dict[str, TaskID] = {}

    def on_progress(plan: str, message: str) -> None:
        if plan not in tasks:
            tasks[plan] = progress.add_task(Path(plan).name, total=None, stage="")
        progress.update(tasks[plan], stage=message)

    def on_done(outcome: PlanOutcome) -> None:
        key = str(outcome.plan)
        if key not in tasks:
            tasks[key] = progress.add_task(outcome.plan.name, total=1, stage="")
        progress.update(
            tasks[key], total=1, completed=1, stage="[green]done" if outcome.ok else "[red]failed"
        )

    def log(message: str) -> None:
        progress.console.print(message, highlight=False)

    with progress:
        result = run_batch(plans, out, n_jobs, seed, episodes, force, log, on_progress, on_done)
    for outcome in result.outcomes:
        for problem in outcome.problems:
            print(problem.format(), file=sys.stderr)
        if outcome.error:
            err_console.print(f"[red]{outcome.plan}:[/red] {outcome.error}", highlight=False)
    table = Table(title=f"physio run → {out}")
    table.add_column("plan")
    table.add_column("status")
    table.add_column("policy")
    table.add_column("mean episode reward", justify="right")
    for outcome in result.outcomes:
        if not outcome.ok or outcome.summary is None:
            table.add_row(str(outcome.plan), "[red]failed", "", "")
            continue
        n = outcome.summary["plan"]["n_sets"]
        for i, p in enumerate(outcome.summary["policies"]):
            table.add_row(
                outcome.summary["plan"]["name"] if i == 0 else "",
                "[green]ok" if i == 0 else "",
                p["name"],
                f"{p['mean_episode_reward']:.2f} / {n}",
            )
    err_console.print(table)
    finish(0 if result.ok else 1)

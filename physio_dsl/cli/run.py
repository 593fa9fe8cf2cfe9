"""``physio run``: train or reuse, evaluate and report every plan given."""

from __future__ import annotations

import os
import sys
from pathlib import Path

from rich.progress import (
    BarColumn,
    Progress,
    ProgressColumn,
    Task,
    TaskID,
    TextColumn,
    TimeElapsedColumn,
)
from rich.table import Table
from rich.text import Text

from ..errors import InvalidDocument
from ..report.batch import PlanOutcome, run_batch
from ..report.exports import DEFAULT_LOGS, log_formats
from .console import console, finish, say, styled


class _StageColumn(ProgressColumn):
    """A plan's current stage, as given (never read as markup)."""

    def render(self, task: Task) -> Text:
        stage = task.fields.get("stage", "")
        return stage if isinstance(stage, Text) else Text(str(stage))


def run(
    plans: list[Path],
    out: Path,
    jobs: int,
    seed: int | None,
    episodes: int | None,
    force: bool,
    policies: Path | None = None,
    backend: str = "local",
    address: str | None = None,
    logs: tuple[str, ...] = DEFAULT_LOGS,
) -> None:
    """Report every plan under ``out``, with learned policies from the store ``policies``
    (default: the policy store); exit 1 when any plan failed. With ``backend`` ray every
    plan's evaluation is a Ray task (training stays here, once per config)."""
    n_jobs = jobs or (os.cpu_count() or 1)
    progress = Progress(
        TextColumn("{task.description}", markup=False),
        BarColumn(),
        _StageColumn(),
        TimeElapsedColumn(),
        console=console(),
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
            tasks[key],
            total=1,
            completed=1,
            stage=styled(("done", "green")) if outcome.ok else styled(("failed", "red")),
        )

    def log(message: str) -> None:
        progress.console.print(styled(message))

    from ..research.backend import open_backend

    with open_backend(backend, address) as runner, progress:
        pool = runner if backend != "local" else None
        result = run_batch(
            plans,
            out,
            n_jobs,
            seed,
            episodes,
            force,
            log,
            on_progress,
            on_done,
            policies,
            pool,
            logs,
        )
    for outcome in result.outcomes:
        for problem in outcome.problems:
            print(problem.format(), file=sys.stderr)
        if outcome.error:
            say((f"{outcome.plan}:", "red"), f" {outcome.error}")
    table = Table(title=styled(f"physio run → {out}"))
    table.add_column("plan")
    table.add_column("status")
    table.add_column("policy")
    table.add_column("mean episode reward", justify="right")
    for outcome in result.outcomes:
        if not outcome.ok or outcome.summary is None:
            table.add_row(styled(str(outcome.plan)), styled(("failed", "red")), "", "")
            continue
        n = outcome.summary["plan"]["n_sets"]
        for i, p in enumerate(outcome.summary["policies"]):
            table.add_row(
                styled(outcome.summary["plan"]["name"]) if i == 0 else "",
                styled(("ok", "green")) if i == 0 else "",
                styled(p["name"]),
                f"{p['mean_episode_reward']:.2f} / {n}",
            )
    console().print(table)
    finish(0 if result.ok else 1)


def logs_option(text: str) -> tuple[str, ...]:
    """``--logs csv,jsonl,parquet`` as formats (a clear error for anything else)."""
    return log_formats(text)


def check(plans: list[Path]) -> None:
    """Validate and compile every plan and the policy configs it evaluates; simulate
    nothing. One line per plan; every problem as ``validate`` prints it; exit 1 on any."""
    from ..agents.policies import policy_specs
    from ..loader import load_plan, load_policy_config
    from ..report.evaluation import plan_model
    from ..schema import ActionSpec, StateSpec

    failed = 0
    for path in plans:
        try:
            bundle = load_plan(path)
            specs: list[tuple[StateSpec | None, ActionSpec | None]] = [(None, None)]
            for ref in bundle.policies:
                if ref.path is not None:
                    config = load_policy_config(ref.path).config
                    specs.append((config.state, config.actions))
                else:
                    specs.append(policy_specs(ref.name))
            for state, actions in specs:
                plan_model(bundle, state, actions)  # what evaluation compiles
        except InvalidDocument as exc:
            failed += 1
            for problem in exc.problems:
                print(problem.format(), file=sys.stderr)
            continue
        say(
            ("ok", "green"),
            f": {path} ({bundle.plan.n_sets} sets, {len(bundle.policies)} policies, "
            f"{len(bundle.patients)} patients x {len(bundle.patterns)} patterns) compiles",
        )
    finish(1 if failed else 0)

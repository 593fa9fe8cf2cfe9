"""``physio run``: train or reuse, evaluate and report every plan given."""

from __future__ import annotations

import os
import sys
from collections.abc import Callable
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

from ..errors import InvalidDocument, PhysioError
from ..report.batch import PlanOutcome, RunOptions, run_batch
from .console import console, finish, say, styled
from .options import refuse_episodes_with_sessions


class _StageColumn(ProgressColumn):
    """A plan's current stage, as given (never read as markup)."""

    def render(self, task: Task) -> Text:
        stage = task.fields.get("stage", "")
        return stage if isinstance(stage, Text) else Text(str(stage))


def run(
    plans: list[Path],
    out: Path,
    options: RunOptions,
    jobs: int,
    force: bool,
    policies: Path | None,
    backend: str,
    address: str | None,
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
        result = run_batch(
            plans,
            out,
            n_jobs,
            options=options,
            force=force,
            policies=policies,
            pool=runner if backend != "local" else None,
            log=log,
            on_progress=on_progress,
            on_done=on_done,
        )
    _print_outcomes(result.outcomes, out)
    finish(0 if result.ok else 1)


def _print_outcomes(outcomes: list[PlanOutcome], out: Path) -> None:
    """Every failure on stderr, then one table row per plan and policy."""
    for outcome in outcomes:
        for problem in outcome.problems:
            print(problem.format(), file=sys.stderr)
        if outcome.error:
            say((f"{outcome.plan}:", "red"), f" {outcome.error}")
    table = Table(title=styled(f"physio run → {out}"))
    table.add_column("plan")
    table.add_column("status")
    table.add_column("policy")
    table.add_column("mean episode reward", justify="right")
    for outcome in outcomes:
        if not outcome.ok or outcome.summary is None:
            table.add_row(styled(str(outcome.plan)), styled(("failed", "red")), "", "")
            continue
        n = outcome.summary["plan"]["n_sets"]
        digits = 3 if "sessions" in outcome.summary else 2
        for i, p in enumerate(outcome.summary["policies"]):
            table.add_row(
                styled(outcome.summary["plan"]["name"]) if i == 0 else "",
                styled(("ok", "green")) if i == 0 else "",
                styled(p["name"]),
                f"{p['mean_episode_reward']:.{digits}f} / {n}",
            )
    console().print(table)


def check_sessions(
    sessions: int, episodes: int | None, jobs: int, logs: tuple[str, ...] | None
) -> bool:
    """Refuse options that do not go with ``--sessions`` (one line, exit 1); return whether
    per-set records are streamed (``--logs parquet``)."""
    refuse_episodes_with_sessions(episodes, sessions)
    if jobs:
        raise PhysioError(
            "--jobs does not apply with --sessions: the chunks run one after the other here, "
            "or as Ray tasks with --backend ray"
        )
    if logs is not None and logs != ("parquet",):
        raise PhysioError(
            f"with --sessions, --logs takes parquet only (streamed, one file per policy), "
            f"got '{','.join(logs)}'"
        )
    return logs is not None


def run_sessions(
    plans: list[Path],
    out: Path,
    sessions: int,
    seed: int | None,
    force: bool,
    policies: Path | None,
    backend: str,
    address: str | None,
    keep_logs: bool,
) -> None:
    """``physio run --sessions N``: every plan's policies each on a streamed cohort of N
    sessions (as ``physio eval --sessions N``); a summary per plan, per-set records only
    with ``keep_logs``; exit 1 when any plan failed."""
    from ..report.batch import prepare_batch
    from ..research.backend import open_backend
    from ..research.plan_cohorts import evaluate_plan_cohorts
    from .eval_chunks import check_backend

    check_backend(backend)

    def log(message: str) -> None:
        console().print(styled(message))

    prepared = prepare_batch(plans, force, log, policies=policies)
    progress = Progress(
        TextColumn("{task.description}", markup=False),
        BarColumn(),
        TextColumn("{task.completed}/{task.total} chunks"),
        TimeElapsedColumn(),
        console=console(),
        transient=False,
    )

    def chunk_bar(plan: str, policy: str) -> Callable[[int, int], None]:
        """A progress bar for one policy's chunks."""
        task = progress.add_task(f"{plan} · {policy}", total=None)

        def advance(done_chunks: int, total: int) -> None:
            progress.update(task, completed=done_chunks, total=total)

        return advance

    with open_backend(backend, address) as runner, progress:
        for path in prepared.runnable:
            outcome = prepared.outcomes[str(path)]
            try:
                outcome.summary = evaluate_plan_cohorts(
                    path,
                    prepared.bundles[str(path)],
                    prepared.learned,
                    out,
                    sessions,
                    seed,
                    runner,
                    keep_logs,
                    on_policy=chunk_bar,
                )
            except InvalidDocument as exc:
                outcome.problems = exc.problems
            except PhysioError as exc:
                outcome.error = str(exc)
            if outcome.summary is not None:
                mem = outcome.summary["peak_rss_mb"]
                worker = f", largest Ray worker {mem['worker']:.0f} MiB"
                where = "" if backend == "local" else worker
                progress.console.print(
                    f"{outcome.name}: wrote {out / str(outcome.name)}/summary.json; "
                    f"peak memory {mem['driver']:.0f} MiB in this process{where}"
                )
    outcomes = [prepared.outcomes[str(p)] for p in plans]
    _print_outcomes(outcomes, out)
    finish(0 if all(o.ok for o in outcomes) else 1)


def check_plans(plans: list[Path]) -> None:
    """Validate and compile every plan and the policy configs it evaluates; simulate
    nothing. One line per plan; every problem as ``validate`` prints it; exit 1 on any."""
    from ..agents.policies import policy_specs
    from ..compile.evaluation import plan_model
    from ..loader import load_plan, load_policy_config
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

"""``physio run``: train or reuse, evaluate and report every plan given."""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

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
from ..loader import PlanBundle
from ..report.batch import PlanOutcome, run_batch
from ..report.exports import DEFAULT_LOGS, log_formats
from ..report.learned import LearnedPolicy
from .console import console, finish, say, styled

if TYPE_CHECKING:
    from ..research.backend import Backend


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
    if sessions < 1:
        raise PhysioError(f"--sessions takes a number of sessions of at least 1, got {sessions}")
    if episodes is not None:
        raise PhysioError("give either --episodes (per cell) or --sessions (in all), not both")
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
    from .cohort_eval import check_backend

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
    with open_backend(backend, address) as runner, progress:
        for path in prepared.runnable:
            outcome = prepared.outcomes[str(path)]
            try:
                outcome.summary = _plan_cohorts(
                    path,
                    prepared.bundles[str(path)],
                    prepared.learned,
                    out,
                    sessions,
                    seed,
                    runner,
                    keep_logs,
                    progress,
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


def _plan_cohorts(
    path: Path,
    bundle: PlanBundle,
    learned: dict[str, LearnedPolicy],
    out: Path,
    sessions: int,
    seed: int | None,
    runner: Backend,
    keep_logs: bool,
    progress: Progress,
) -> dict[str, Any]:
    """One plan's streamed cohorts, its summary rewritten (atomically) after each policy."""
    from ..agents.policies import BUILTIN_DESCRIPTIONS
    from ..report.cohort_report import SUMMARY_KIND, write_cohort_summary
    from ..report.plan_run import SCHEMA_VERSION, _versions, learned_entry, plan_section
    from ..research.backend import peak_rss_mb
    from ..research.cohort import evaluate_cohort
    from .cohort_eval import cohort_window, make_recipe

    plan = bundle.plan
    folder = out / plan.name
    folder.mkdir(parents=True, exist_ok=True)
    patients = [p.id for p in bundle.patients]
    done: list[dict[str, Any]] = []
    summary: dict[str, Any] = {
        "schema_version": SCHEMA_VERSION,
        "kind": SUMMARY_KIND,
        "complete": False,
        "plan": plan_section(plan, path),
        "sessions": sessions,
        "seed": None,
        "noise_sd": None,
        "backend": runner.name,
        "reward": bundle.reward.id,
        "patients": patients,
        "patterns": [k.id for k in bundle.patterns],
        "versions": _versions(),
        "logs": ["parquet"] if keep_logs else [],
        "policy_names": [ref.name for ref in bundle.policies],
        "policies": done,
        "peak_rss_mb": {"driver": 0.0, "worker": 0.0},
    }
    for ref in bundle.policies:
        entry: dict[str, Any] = {"name": ref.name}
        policy: str | Path
        if ref.path is None:
            policy = ref.name
            entry.update(kind="builtin", description=BUILTIN_DESCRIPTIONS.get(ref.name, ""))
        else:
            art = learned[str(ref.path.resolve())]
            policy = art.artifact
            entry.update(learned_entry(ref.path, art, folder))
        recipe = make_recipe(path, bundle, policy, seed, None)
        target = folder / f"{ref.name}.parquet" if keep_logs else None
        task = progress.add_task(f"{plan.name} · {ref.name}", total=None)

        def advance(done_chunks: int, total: int, task: TaskID = task) -> None:
            progress.update(task, completed=done_chunks, total=total)

        cohort = evaluate_cohort(
            recipe, sessions, runner, target, window=cohort_window(runner), progress=advance
        )
        data = cohort.data
        entry.update({k: v for k, v in data.items() if k not in ("policy", "plan", "seed")})
        entry.update(
            chunks=cohort.chunks,
            peak_rss_mb={
                "driver": round(peak_rss_mb(), 1),
                "worker": round(cohort.worker_peak_rss_mb, 1),
            },
            logs=None if target is None else target.name,
        )
        done.append(entry)
        summary["seed"] = data["seed"]
        summary["noise_sd"] = dict(zip(patients, data["noise_sd"], strict=True))
        summary["peak_rss_mb"] = {
            k: max(p["peak_rss_mb"][k] for p in done) for k in ("driver", "worker")
        }
        summary["complete"] = len(done) == len(bundle.policies)
        write_cohort_summary(folder, summary)
    return summary


def logs_option(text: str) -> tuple[str, ...]:
    """``--logs csv,jsonl,parquet`` as formats (a clear error for anything else)."""
    return log_formats(text)


def check(plans: list[Path]) -> None:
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

"""Run many plans: validate all, train or reuse learned policies once, evaluate in parallel.

One broken plan never stops the others: its problems are reported and the rest complete.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import queue
import sys
import traceback
from collections.abc import Callable
from concurrent.futures import Future, ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..errors import InvalidDocument, PhysioError, Problem
from ..schema.common import repeated
from .learned import LearnedPolicy, cached_or_trained
from .plan_run import RunOptions

if TYPE_CHECKING:
    from ..loader import PlanBundle

__all__ = [
    "PlanOutcome",
    "BatchResult",
    "PreparedBatch",
    "RunOptions",
    "prepare_batch",
    "run_batch",
]


@dataclass
class PlanOutcome:
    """What happened to one plan."""

    plan: Path
    name: str | None = None
    summary: dict[str, Any] | None = None
    problems: list[Problem] = field(default_factory=list)
    error: str | None = None

    @property
    def ok(self) -> bool:
        """True when the report was written."""
        return self.summary is not None


@dataclass
class BatchResult:
    """Every plan's outcome and the learned policies used."""

    outcomes: list[PlanOutcome]
    learned: dict[str, LearnedPolicy]

    @property
    def ok(self) -> bool:
        """True when every plan's report was written."""
        return all(o.ok for o in self.outcomes)


def _worker_init(threads: int) -> None:
    """Give each worker its share of the cores, before numba or torch start threads.

    numba re-reads NUMBA_NUM_THREADS at every compilation and refuses a value other than
    the one its threads started with; a spawned worker may have imported numba already
    (while importing the parent's main module), so its configuration is read again here.
    """
    os.environ["NUMBA_NUM_THREADS"] = str(threads)
    os.environ["OMP_NUM_THREADS"] = str(threads)
    numba = sys.modules.get("numba")
    if numba is not None:
        try:
            numba.config.reload_config()
        except RuntimeError:  # its threads are running: keep their count, use fewer
            os.environ["NUMBA_NUM_THREADS"] = str(numba.config.NUMBA_NUM_THREADS)
            numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))


def _evaluate_in_worker(
    plan: str,
    out: str,
    learned: dict[str, LearnedPolicy],
    options: RunOptions,
    messages: Any,
) -> dict[str, Any]:
    """One plan's report, as a result dict that pickles (its summary, problems or error);
    progress messages go to the queue ``messages`` (None: nowhere)."""
    from .plan_run import evaluate_plan

    def progress(message: str) -> None:
        if messages is not None:
            messages.put((plan, message))

    try:
        # torch, when a plan needs it (a PPO network without its stored action table),
        # reads OMP_NUM_THREADS as it starts; one already started is told here. Importing
        # it only to set its threads cost each worker about 5 s.
        torch_threads = int(os.environ.get("OMP_NUM_THREADS", "0"))
        torch = sys.modules.get("torch")
        if torch_threads and torch is not None:
            torch.set_num_threads(torch_threads)
        summary = evaluate_plan(Path(plan), Path(out), learned, options, progress)
        return {"summary": summary}
    except InvalidDocument as exc:
        return {"problems": exc.problems}
    except PhysioError as exc:
        return {"error": str(exc)}
    except Exception as exc:  # isolate the failure: other plans go on
        tail = traceback.format_exception_only(type(exc), exc)[-1].strip()
        return {"error": f"internal error: {tail}"}


@dataclass
class PreparedBatch:
    """The plans of a run checked and their learned policies trained or reused."""

    outcomes: dict[str, PlanOutcome]
    """Every plan's outcome by path (failed ones already carry their problems or error)."""
    runnable: list[Path]
    """The plans ready to evaluate, in the order given."""
    learned: dict[str, LearnedPolicy]
    """Trained policies by config path (resolved)."""
    bundles: dict[str, PlanBundle] = field(default_factory=dict)
    """The loaded plans by path."""


def prepare_batch(
    plans: list[Path],
    force: bool = False,
    log: Callable[[str], None] = print,
    on_done: Callable[[PlanOutcome], None] = lambda outcome: None,
    policies: Path | None = None,
) -> PreparedBatch:
    """Validate every plan, refuse repeated plan names, and train (once per config) or
    reuse every learned policy the plans evaluate; ``on_done`` hears of each plan that
    cannot run."""
    from ..loader import load_plan

    outcomes = {str(p): PlanOutcome(plan=p) for p in plans}
    bundles: dict[str, PlanBundle] = {}
    valid: list[Path] = []
    needs: dict[str, tuple[Path, Path]] = {}
    for path in plans:
        outcome = outcomes[str(path)]
        try:
            bundle = load_plan(path)
        except InvalidDocument as exc:
            outcome.problems = exc.problems
            on_done(outcome)
            continue
        outcome.name = bundle.plan.name
        bundles[str(path)] = bundle
        valid.append(path)
        for ref in bundle.policies:
            if ref.path is not None:
                needs.setdefault(str(ref.path.resolve()), (ref.path, path))
    names = [outcomes[str(p)].name for p in valid]
    for name in repeated(names):
        for p in valid:
            if outcomes[str(p)].name == name:
                outcomes[str(p)].error = f"another plan in this run is also named '{name}'"
    valid = [p for p in valid if outcomes[str(p)].error is None]

    learned: dict[str, LearnedPolicy] = {}
    failed_configs: dict[str, str] = {}
    for key, (config, plan) in needs.items():
        try:
            learned[key] = cached_or_trained(config, plan, policies, force, log)
        except InvalidDocument as exc:
            failed_configs[key] = "; ".join(p.format() for p in exc.problems)
        except PhysioError as exc:
            failed_configs[key] = str(exc)

    runnable = []
    for path in valid:
        bundle = bundles[str(path)]
        broken = [
            failed_configs[str(ref.path.resolve())]
            for ref in bundle.policies
            if ref.path is not None and str(ref.path.resolve()) in failed_configs
        ]
        if broken:
            outcomes[str(path)].error = "policy could not be trained: " + broken[0]
            on_done(outcomes[str(path)])
        else:
            runnable.append(path)

    return PreparedBatch(outcomes, runnable, learned, bundles)


def run_batch(
    plans: list[Path],
    out: Path,
    jobs: int = 1,
    *,
    options: RunOptions = RunOptions(),
    force: bool = False,
    policies: Path | None = None,
    pool: Any = None,
    log: Callable[[str], None] = print,
    on_progress: Callable[[str, str], None] = lambda plan, message: None,
    on_done: Callable[[PlanOutcome], None] = lambda outcome: None,
) -> BatchResult:
    """Validate, train (once per config), evaluate every plan with ``options`` and write
    its report, ``jobs`` plans at a time.

    Learned policies come from, and are trained into, the policy store ``policies``
    (default: :func:`physio_dsl.agents.store.policy_root`); ``force`` trains them again.
    With ``pool`` (an object whose ``map(fn, items)`` runs ``fn`` elsewhere, e.g. a Ray
    backend) every plan's evaluation is one task of it instead of a local worker process;
    the reports are the same. ``log`` hears of training, ``on_progress`` of each plan's
    stage (plan, message), ``on_done`` of each plan's outcome.
    """
    prepared = prepare_batch(plans, force, log, on_done, policies)
    outcomes, runnable, learned = prepared.outcomes, prepared.runnable, prepared.learned

    def record(path: Path, result: dict[str, Any]) -> None:
        outcome = outcomes[str(path)]
        outcome.summary = result.get("summary")
        outcome.problems = result.get("problems", [])
        outcome.error = result.get("error")
        on_done(outcome)

    jobs = max(1, min(jobs, len(runnable)))
    if pool is not None and runnable:
        cwd = os.getcwd()
        for path in runnable:
            on_progress(str(path), "evaluating (remote task)")
        tasks = [(cwd, str(p), str(out), learned, options) for p in runnable]
        for path, result in zip(runnable, pool.map(_evaluate_task, tasks), strict=True):
            record(path, result)
    elif jobs == 1:
        for path in runnable:
            record(
                path,
                _evaluate_in_worker(
                    str(path), str(out), learned, options, _ImmediateQueue(on_progress)
                ),
            )
    elif runnable:
        threads = max(1, (os.cpu_count() or 1) // jobs)
        ctx = mp.get_context("spawn")  # numba's and torch's thread pools do not survive fork
        with ctx.Manager() as manager:
            messages = manager.Queue()
            # The largest plans first: a large plan started last keeps one worker busy
            # while the others wait (outcomes are still reported in the order given).
            order = sorted(
                runnable,
                key=lambda p: -_sets_evaluated(prepared.bundles[str(p)], options),
            )
            with ProcessPoolExecutor(
                jobs, mp_context=ctx, initializer=_worker_init, initargs=(threads,)
            ) as pool:
                futures: dict[Future[dict[str, Any]], Path] = {
                    pool.submit(
                        _evaluate_in_worker,
                        str(p),
                        str(out),
                        learned,
                        options,
                        messages,
                    ): p
                    for p in order
                }
                pending = set(futures)
                while pending:
                    try:
                        plan, message = messages.get(timeout=0.2)
                        on_progress(plan, message)
                    except queue.Empty:
                        pass
                    for fut in [f for f in pending if f.done()]:
                        pending.discard(fut)
                        try:
                            record(futures[fut], fut.result())
                        except Exception as exc:  # a worker died (killed, out of memory)
                            record(futures[fut], {"error": f"worker failed: {exc}"})
    return BatchResult([outcomes[str(p)] for p in plans], learned)


def _sets_evaluated(bundle: PlanBundle, options: RunOptions) -> int:
    """How many sets a plan's evaluation plays (every policy, patient, pattern and episode):
    what its time grows with."""
    ev = bundle.plan.evaluate
    episodes = ev.episodes if options.episodes is None else options.episodes
    cells = len(bundle.patients) * len(bundle.patterns)
    return len(bundle.policies) * cells * episodes * bundle.plan.n_sets


def _evaluate_task(
    job: tuple[str, str, str, dict[str, LearnedPolicy], RunOptions],
) -> dict[str, Any]:
    """One plan's evaluation as a remote task (run in the driver's working folder)."""
    cwd, plan, out, learned, options = job
    if os.path.isdir(cwd):
        os.chdir(cwd)
    return _evaluate_in_worker(plan, out, learned, options, None)


class _ImmediateQueue:
    """A queue stand-in that reports progress immediately (no worker processes)."""

    def __init__(self, callback: Callable[[str, str], None]) -> None:
        self.callback = callback

    def put(self, item: tuple[str, str]) -> None:
        self.callback(*item)

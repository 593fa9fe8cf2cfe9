"""``physio eval --backend ray`` and ``physio eval --sessions N``: evaluations in chunks."""

from __future__ import annotations

from pathlib import Path

from ..errors import PhysioError
from ..loader import load_plan
from ..research.backend import BACKENDS, open_backend, peak_rss_mb
from ..research.cohort import EvalRecipe, cohort_window, evaluate_chunked, evaluate_cohort
from .console import print_json, say
from .eval_cmd import EvalRequest, describe_plan, print_evaluation
from .options import refuse_episodes_with_sessions


def check_backend(backend: str) -> None:
    """Exit with a clear message when ``backend`` is not known."""
    if backend not in BACKENDS:
        raise PhysioError(f"unknown --backend '{backend}' (one of: {', '.join(BACKENDS)})")


def evaluate(
    request: EvalRequest,
    backend: str,
    address: str | None,
    sessions: int | None,
    logs: Path | None,
) -> None:
    """``physio eval`` in chunks: per cell on a backend, or a streamed cohort of N sessions."""
    check_backend(backend)
    if logs is not None and sessions is None:
        raise PhysioError("--logs needs --sessions N (the streamed cohort)")
    if logs is not None and logs.suffix != ".parquet":
        raise PhysioError(f"--logs writes Parquet: give a .parquet file, not '{logs}'")
    refuse_episodes_with_sessions(request.episodes, sessions)
    bundle = load_plan(request.plan)
    recipe = EvalRecipe.of(
        request.plan,
        bundle,
        request.policy,
        request.seed,
        request.noise_sd,
        perception=not request.perception_off,
    )
    with open_backend(backend, address) as runner:
        if sessions is None:
            chunks = 2 * int(getattr(runner, "cpus", 1))
            ev = bundle.plan.evaluate
            episodes = ev.episodes if request.episodes is None else request.episodes
            result, worker_peak = evaluate_chunked(recipe, episodes, runner, chunks)
            data = result.to_json()
        else:
            cohort = evaluate_cohort(recipe, sessions, runner, logs, window=cohort_window(runner))
            data = cohort.data
            worker_peak = cohort.worker_peak_rss_mb
    describe_plan(data, bundle, request.perception_off)
    data["backend"] = backend
    data["peak_rss_mb"] = {"driver": round(peak_rss_mb(), 1), "worker": round(worker_peak, 1)}
    print_evaluation(data)
    mem = data["peak_rss_mb"]
    where = "" if backend == "local" else f", largest Ray worker {mem['worker']:.0f} MiB"
    say(f"backend {backend}: peak memory {mem['driver']:.0f} MiB in this process{where}")
    if sessions is not None:
        say(f"{sessions:,} sessions in {cohort.chunks} chunk(s), {cohort.seconds:.1f} s")
        if logs is not None:
            say(f"wrote {logs}")
    if request.json_out:
        print_json(data)

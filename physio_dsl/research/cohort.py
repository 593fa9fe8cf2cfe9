"""Evaluations split into chunks of sessions: on Ray, and over cohorts larger than memory.

Two modes, each giving the same numbers on every backend:

* :func:`evaluate_chunked` is ``physio eval`` (sessions per cell) with its episodes split
  over tasks: every chunk simulates its range of episodes (episode ``e`` seeds itself from
  (seed, e), so a chunk's sessions are the ones the whole batch would have played), the
  chunks' arrays are put back together in order and summarised exactly as
  :func:`physio_dsl.report.evaluation.evaluate_policy` does; bit-identical to it.
* :func:`evaluate_cohort` is ``physio eval --sessions N``: N sessions in all, session ``e``
  in cell ``e mod cells``, simulated in chunks of :data:`COHORT_CHUNK` sessions whose
  per-cell sums are added in chunk order, so memory stays bounded by a chunk whatever N
  is; with a logs file each chunk's records are appended to it as one Parquet row group.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .backend import Backend, peak_rss_mb

if TYPE_CHECKING:
    from ..loader import PlanBundle

__all__ = [
    "EvalRecipe",
    "COHORT_CHUNK",
    "cohort_window",
    "evaluate_chunked",
    "evaluate_cohort",
    "CohortResult",
]

COHORT_CHUNK = 16_384
"""Sessions per chunk of a streamed cohort (fixed: the sums do not depend on the backend)."""


@dataclass(frozen=True)
class EvalRecipe:
    """How a worker rebuilds the evaluation (plain data: it travels to Ray workers)."""

    plan: str
    policy: str
    perception: bool
    seed: int
    noise_sd: float | None

    @classmethod
    def of(
        cls,
        plan: Path,
        bundle: PlanBundle,
        policy: str | Path,
        seed: int | None = None,
        noise_sd: float | None = None,
        perception: bool = True,
    ) -> EvalRecipe:
        """The recipe ``physio eval`` and ``physio run --sessions`` give the chunks: the
        options given, else the plan's ``evaluate`` settings; a trained policy folder as
        an absolute path (workers may run elsewhere)."""
        from ..compile.evaluation import eval_settings

        run_seed, run_noise = eval_settings(bundle, seed, noise_sd)
        folder = Path(policy)
        return cls(
            plan=str(plan.resolve()),
            policy=str(folder.resolve()) if folder.exists() else str(policy),
            perception=perception,
            seed=run_seed,
            noise_sd=run_noise,
        )


def cohort_window(backend: Backend) -> int:
    """Chunks in flight: two per CPU of the backend (at least two)."""
    return max(2, 2 * int(getattr(backend, "cpus", 1)))


@lru_cache(maxsize=4)
def _setup(recipe: EvalRecipe) -> tuple[Any, Any, Any]:
    from ..agents.policies import policy_specs, resolve_policy
    from ..compile.evaluation import plan_model
    from ..loader import load_plan

    bundle = load_plan(recipe.plan)
    state, actions = policy_specs(recipe.policy)
    model = plan_model(bundle, state, actions, perception=recipe.perception)
    return bundle, model, resolve_policy(recipe.policy, model)


def _simulate(
    model: Any,
    policy: Any,
    pi: np.ndarray,
    ki: np.ndarray,
    seed: int,
    noise_sd: float | None,
    offset: int,
) -> Any:
    """The sessions ``offset .. offset + len(pi)`` of a batch, with full records."""
    from ..sim.simulate import simulate_policy

    return simulate_policy(model, policy, pi, ki, seed, noise_sd, episode_offset=offset)


def _chunk_arrays(job: tuple[EvalRecipe, np.ndarray, np.ndarray, int]) -> dict[str, Any]:
    """A chunk's per-set log (by field) and returns, and the worker's peak memory."""
    recipe, pi, ki, offset = job
    _, model, policy = _setup(recipe)
    sim = _simulate(model, policy, pi, ki, recipe.seed, recipe.noise_sd, offset)
    out: dict[str, Any] = sim.log._asdict()
    out["returns"] = sim.returns
    out["peak_rss_mb"] = peak_rss_mb()
    return out


def evaluate_chunked(
    recipe: EvalRecipe, episodes_per_cell: int, backend: Backend, chunks: int
) -> tuple[Any, float]:
    """``evaluate_policy`` of the recipe, its episodes simulated in ``chunks`` tasks;
    returns the :class:`~physio_dsl.report.evaluation.EvaluationResult` and the largest
    peak memory of a worker (MiB)."""
    from ..kernels.buffers import SetLog
    from ..report.evaluation import EvaluationResult, cell_results, group_results, shield_counts
    from ..sim.records import SimulationResult
    from ..sim.simulate import cell_indices, evaluation_path

    bundle, model, policy = _setup(recipe)
    pi, ki = cell_indices(model, episodes_per_cell)
    n = int(pi.shape[0])
    bounds = np.linspace(0, n, max(1, min(chunks, n)) + 1).astype(int)
    jobs = [
        (recipe, pi[lo:hi], ki[lo:hi], int(lo))
        for lo, hi in zip(bounds[:-1], bounds[1:], strict=True)
    ]
    start = time.perf_counter()
    parts = backend.map(_chunk_arrays, jobs)
    seconds = time.perf_counter() - start
    merged = {k: np.concatenate([p[k] for p in parts]) for k in parts[0] if k != "peak_rss_mb"}
    sim = SimulationResult(
        model=model,
        policy=policy.name,
        seed=recipe.seed,
        noise_sd=recipe.noise_sd,
        patient_idx=pi,
        pattern_idx=ki,
        log=SetLog(**{name: merged[name] for name in SetLog._fields}),
        returns=merged["returns"],
    )
    activations, rules = shield_counts(sim.shield)
    sds = (
        model.cohort.noise_sd
        if recipe.noise_sd is None
        else np.full(len(model.patient_ids), recipe.noise_sd)
    )
    result = EvaluationResult(
        policy=policy.name,
        plan=bundle.plan.name,
        seed=recipe.seed,
        episodes_per_cell=episodes_per_cell,
        noise_sd=[float(x) for x in sds],
        path=evaluation_path(policy, model),
        seconds=seconds,
        mean_episode_reward=float(sim.returns.mean()),
        cells=cell_results(sim),
        tolerances=group_results(sim),
        returns=sim.returns,
        shield_activations=activations,
        shield_rules=rules,
    )
    return result, max(float(p["peak_rss_mb"]) for p in parts)


# --- streamed cohorts ----------------------------------------------------------------------


@dataclass(frozen=True)
class _CohortChunk:
    recipe: EvalRecipe
    lo: int
    hi: int
    logs: bool


def _cohort_cells(model: Any) -> tuple[np.ndarray, np.ndarray]:
    from ..sim.simulate import cell_indices

    return cell_indices(model, 1)


def _cohort_chunk(task: _CohortChunk) -> dict[str, Any]:
    """Per-cell sums of sessions ``lo .. hi`` (and their records when logs are kept)."""
    from ..schema.safety import SHIELD_RULES

    _, model, policy = _setup(task.recipe)
    cell_p, cell_k = _cohort_cells(model)
    n_cells = int(cell_p.shape[0])
    e = np.arange(task.lo, task.hi, dtype=np.int64)
    cell = e % n_cells
    pi, ki = cell_p[cell], cell_k[cell]
    sim = _simulate(model, policy, pi, ki, task.recipe.seed, task.recipe.noise_sd, task.lo)
    played = sim.instructed > 0
    diff = np.where(played, sim.instructed - sim.baseline, 0).astype(np.float64)
    pe = np.where(played, sim.pe, 0.0)
    rules = len(SHIELD_RULES) + 1
    out: dict[str, Any] = {
        "episodes": np.bincount(cell, minlength=n_cells).astype(np.int64),
        "returns": np.bincount(cell, weights=sim.returns, minlength=n_cells),
        "returns_sq": np.bincount(cell, weights=sim.returns**2, minlength=n_cells),
        "played": np.bincount(cell, weights=played.sum(axis=1), minlength=n_cells),
        "diff": np.bincount(cell, weights=diff.sum(axis=1), minlength=n_cells),
        "pe": np.bincount(cell, weights=pe.sum(axis=1), minlength=n_cells),
        "shield": np.stack(
            [
                np.bincount(sim.shield[cell == c].reshape(-1), minlength=rules)
                for c in range(n_cells)
            ]
        ).astype(np.int64),
    }
    if task.logs:
        from ..report.exports import arrow_table
        from ..sim.records import columns_for, set_table

        table = set_table(sim)
        table["episode"] = table["episode"] + task.lo
        out["records"] = arrow_table(
            [table], columns_for(model.term_names, model.hears_pain, model.measures_rom)
        )
    out["peak_rss_mb"] = peak_rss_mb()
    return out


@dataclass
class CohortResult:
    """A streamed cohort's summary (``physio eval --json`` fields) and its costs."""

    data: dict[str, Any]
    sessions: int
    chunks: int
    seconds: float
    driver_peak_rss_mb: float
    worker_peak_rss_mb: float
    logs: Path | None


def evaluate_cohort(
    recipe: EvalRecipe,
    sessions: int,
    backend: Backend,
    logs: Path | None = None,
    window: int = 4,
    chunk: int = COHORT_CHUNK,
    progress: Callable[[int, int], None] = lambda done, total: None,
) -> CohortResult:
    """``sessions`` sessions spread over the cells, in chunks, summary only (and records
    streamed to the Parquet file ``logs`` when given); at most ``window`` chunks in flight."""
    from ..schema import TOLERANCES
    from ..schema.safety import SHIELD_RULES
    from ..sim.simulate import evaluation_path

    bundle, model, policy = _setup(recipe)
    cell_p, cell_k = _cohort_cells(model)
    n_cells = int(cell_p.shape[0])
    tasks = [
        _CohortChunk(recipe, lo, min(sessions, lo + chunk), logs is not None)
        for lo in range(0, sessions, chunk)
    ]
    totals: dict[str, np.ndarray] = {}
    writer = None
    tmp = None
    worker_peak = 0.0
    start = time.perf_counter()
    try:
        for i, part in enumerate(backend.imap(_cohort_chunk, tasks, window)):
            worker_peak = max(worker_peak, float(part.pop("peak_rss_mb")))
            records = part.pop("records", None)
            if records is not None and logs is not None:
                import pyarrow.parquet as pq

                if writer is None:
                    logs.parent.mkdir(parents=True, exist_ok=True)
                    tmp = logs.with_name(f".{logs.name}.tmp")
                    writer = pq.ParquetWriter(tmp, records.schema, compression="zstd")
                writer.write_table(records)
                del records
            for k, v in part.items():
                totals[k] = v if k not in totals else totals[k] + v
            progress(i + 1, len(tasks))
    finally:
        if writer is not None:
            writer.close()
    if tmp is not None and logs is not None:
        tmp.replace(logs)
    seconds = time.perf_counter() - start

    def means(sel: np.ndarray) -> dict[str, Any]:
        eps = int(totals["episodes"][sel].sum())
        played = float(totals["played"][sel].sum())
        counts = totals["shield"][sel].sum(axis=0)
        rules = {name: int(counts[i + 1]) for i, name in enumerate(SHIELD_RULES) if counts[i + 1]}
        mean = float(totals["returns"][sel].sum()) / eps if eps else float("nan")
        sq = float(totals["returns_sq"][sel].sum()) / eps if eps else float("nan")
        return {
            "episodes": eps,
            "mean_episode_reward": mean,
            "sd_episode_reward": math.sqrt(max(0.0, sq - mean * mean)) if eps else float("nan"),
            "mean_instructed_minus_baseline": float(totals["diff"][sel].sum()) / played
            if played
            else float("nan"),
            "mean_pe": float(totals["pe"][sel].sum()) / played if played else float("nan"),
            "shield_activations": int(counts[1:].sum()),
            "shield_rules": rules,
        }

    tol_of = model.cohort.tolerance[cell_p]
    cells = []
    for c in range(n_cells):
        sel = np.zeros(n_cells, dtype=bool)
        sel[c] = True
        if totals["episodes"][c]:
            cells.append(
                {
                    "patient": model.patient_ids[int(cell_p[c])],
                    "tolerance": TOLERANCES[int(tol_of[c])],
                    "pattern": model.pattern_ids[int(cell_k[c])],
                    **means(sel),
                }
            )
    groups = [
        {"tolerance": tol, **means(tol_of == code)}
        for code, tol in enumerate(TOLERANCES)
        if totals["episodes"][tol_of == code].sum()
    ]
    overall = means(np.ones(n_cells, dtype=bool))
    sds = (
        model.cohort.noise_sd
        if recipe.noise_sd is None
        else np.full(len(model.patient_ids), recipe.noise_sd)
    )
    data = {
        "policy": policy.name,
        "plan": bundle.plan.name,
        "seed": recipe.seed,
        "sessions": sessions,
        "episodes_per_cell": sessions // n_cells,
        "noise_sd": [float(x) for x in sds],
        "evaluation_path": evaluation_path(policy, model),
        "seconds": round(seconds, 3),
        "mean_episode_reward": overall["mean_episode_reward"],
        "sd_episode_reward": overall["sd_episode_reward"],
        "mean_instructed_minus_baseline": overall["mean_instructed_minus_baseline"],
        "mean_pe": overall["mean_pe"],
        "shield_activations": overall["shield_activations"],
        "shield_rules": overall["shield_rules"],
        "tolerances": groups,
        "cells": cells,
    }
    return CohortResult(data, sessions, len(tasks), seconds, peak_rss_mb(), worker_peak, logs)

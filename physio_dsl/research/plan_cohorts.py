"""``physio run --sessions N`` for one plan: every policy on a streamed cohort of N sessions.

The plan's ``summary.json`` (and ``summary.md``) is rewritten atomically after each policy,
so a killed run leaves the policies finished so far, marked ``"complete": false``.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from ..loader import PlanBundle
from ..report.cohort_report import write_cohort_summary
from ..report.learned import LearnedPolicy
from ..report.run_summary import SUMMARY_KIND, plan_summary, policy_entry
from .backend import Backend, peak_rss_mb
from .cohort import EvalRecipe, cohort_window, evaluate_cohort

__all__ = ["evaluate_plan_cohorts"]

ChunkProgress = Callable[[int, int], None]
"""Hears (chunks done, chunks in all) as a policy's cohort runs."""


def evaluate_plan_cohorts(
    path: Path,
    bundle: PlanBundle,
    learned: dict[str, LearnedPolicy],
    out: Path,
    sessions: int,
    seed: int | None,
    backend: Backend,
    keep_logs: bool,
    on_policy: Callable[[str, str], ChunkProgress] = lambda plan, policy: lambda done, total: None,
) -> dict[str, Any]:
    """Evaluate each of ``bundle``'s policies on ``sessions`` sessions and write
    ``out/<plan name>/summary.json`` after each; per-set records (one Parquet file per
    policy) only with ``keep_logs``. ``on_policy`` is told (plan name, policy name) as each
    policy starts and gives the callback for its chunks. Returns the summary."""
    folder = out / bundle.plan.name
    folder.mkdir(parents=True, exist_ok=True)
    patients = [p.id for p in bundle.patients]
    done: list[dict[str, Any]] = []
    summary = plan_summary(
        bundle,
        path,
        head={"kind": SUMMARY_KIND, "complete": False},
        run={"sessions": sessions, "seed": None, "noise_sd": None, "backend": backend.name},
        rest={
            "logs": ["parquet"] if keep_logs else [],
            "policy_names": [ref.name for ref in bundle.policies],
            "policies": done,
            "peak_rss_mb": {"driver": 0.0, "worker": 0.0},
        },
    )
    for ref in bundle.policies:
        policy, entry = policy_entry(ref, learned, folder)
        recipe = EvalRecipe.of(path, bundle, policy, seed)
        target = folder / f"{ref.name}.parquet" if keep_logs else None
        cohort = evaluate_cohort(
            recipe,
            sessions,
            backend,
            target,
            window=cohort_window(backend),
            progress=on_policy(bundle.plan.name, ref.name),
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

"""A report folder's ``summary.json``: one schema for ``physio run`` and ``--sessions N``.

Both kinds of report start the same way (schema version, the plan, how it was run, its
reward and cohort, the package versions) and describe each policy the same way (built-in
with its description, or learned with its artifact); only the run settings and what
follows the cohort differ, and the callers give those in the order they are written. A
per-set report adds each policy's measures and per-set curves (:func:`summarize`,
:func:`per_set_curves`); a streamed cohort's come from the cohort.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..loader import PlanBundle, PolicyRef
from ..schema import TOLERANCES, ExercisePlan
from .learned import LearnedPolicy

if TYPE_CHECKING:
    from ..sim.simulate import SimulationResult

__all__ = [
    "SCHEMA_VERSION",
    "SUMMARY_KIND",
    "per_set_curves",
    "plan_section",
    "plan_summary",
    "policy_entry",
    "summarize",
]

SCHEMA_VERSION = 1

SUMMARY_KIND = "sessions"
"""``summary.json``'s ``kind`` for a streamed cohort (a per-set report has none)."""


def plan_section(plan: ExercisePlan, plan_path: Path) -> dict[str, Any]:
    """The ``plan`` entry of a report's ``summary.json``."""
    return {
        "name": plan.name,
        "title": plan.title,
        "file": str(plan_path),
        "ability": plan.ability,
        "phases": list(plan.phases),
        "blocks": list(plan.blocks),
        "n_sets": plan.n_sets,
        "goal_reps": plan.goal_per_set(),
        "feedback": plan.feedback,
        "safety": None
        if plan.safety is None
        else plan.safety.model_dump(mode="json", exclude_none=True),
    }


def plan_summary(
    bundle: PlanBundle,
    plan_path: Path,
    run: dict[str, Any],
    rest: dict[str, Any],
    head: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """A ``summary.json``: the schema version, ``head`` (a streamed cohort's kind and
    completeness), the plan, ``run`` (seed, sessions, noise ...), the reward, cohort and
    package versions, then ``rest`` (policies, figures, logs ...), each in the order given."""
    from ..agents.training import package_versions

    return {
        "schema_version": SCHEMA_VERSION,
        **(head or {}),
        "plan": plan_section(bundle.plan, plan_path),
        **run,
        "reward": bundle.reward.id,
        "patients": [p.id for p in bundle.patients],
        "patterns": [k.id for k in bundle.patterns],
        "versions": package_versions(),
        **rest,
    }


def policy_entry(
    ref: PolicyRef, learned: dict[str, LearnedPolicy], folder: Path
) -> tuple[str | Path, dict[str, Any]]:
    """The policy to evaluate for ``ref`` (a built-in's name or a trained artifact from
    ``learned``, by config path) and the start of its ``summary.json`` entry (a learned
    artifact's path relative to the report ``folder``)."""
    from ..agents.policies import BUILTIN_DESCRIPTIONS

    if ref.path is None:
        description = BUILTIN_DESCRIPTIONS.get(ref.name, "")
        return ref.name, {"name": ref.name, "kind": "builtin", "description": description}
    from ..agents.artifacts import read_meta

    art = learned[str(ref.path.resolve())]
    meta = read_meta(art.artifact)
    return art.artifact, {
        "name": ref.name,
        "final_training_reward": meta.get("final_training_reward"),
        "training_steps": meta.get("steps"),
        "kind": "learned",
        "algorithm": art.algorithm,
        "config": str(ref.path),
        "artifact": os.path.relpath(art.artifact, folder),
        "config_hash": art.config_hash,
        "trained_on": str(art.training_plan),
    }


def summarize(result: SimulationResult) -> dict[str, Any]:
    """Overall, per-tolerance and per-cell means (the paper's measures, as ``physio eval``)."""
    from .evaluation import cell_results, group_results, overall_means

    return {
        **overall_means(result),
        "tolerances": [g.to_json() for g in group_results(result)],
        "cells": [c.to_json() for c in cell_results(result)],
    }


def per_set_curves(result: SimulationResult) -> dict[str, dict[str, dict[str, list[float]]]]:
    """Mean instructed, baseline, PE and reward per set, by pattern then tolerance."""
    m = result.model
    tol_of = m.cohort.tolerance[result.patient_idx]
    out: dict[str, dict[str, dict[str, list[float]]]] = {}
    for k, pattern in enumerate(m.pattern_ids):
        out[pattern] = {}
        for code, tol in enumerate(TOLERANCES):
            sel = (result.pattern_idx == k) & (tol_of == code)
            if not sel.any():
                continue
            out[pattern][tol] = {
                "instructed": [round(float(x), 6) for x in result.instructed[sel].mean(axis=0)],
                "baseline": [round(float(x), 6) for x in result.baseline[sel].mean(axis=0)],
                "pe": [round(float(x), 6) for x in result.pe[sel].mean(axis=0)],
                "reward": [round(float(x), 6) for x in result.reward[sel].mean(axis=0)],
            }
    return out

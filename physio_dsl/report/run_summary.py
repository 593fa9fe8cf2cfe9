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
from ..loader.preview import safety_in_words
from ..schema import TOLERANCES, ExercisePlan
from ..schema.safety import SHIELD_RULES
from .learned import LearnedPolicy

if TYPE_CHECKING:
    from ..sim.simulate import SimulationResult

__all__ = [
    "SCHEMA_VERSION",
    "SUMMARY_KIND",
    "per_set_curves",
    "plan_section",
    "stopped_sessions",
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
        "safety_words": safety_in_words(plan.safety),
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
        "pattern_titles": {k.id: k.title or k.id for k in bundle.patterns},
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


def _played_means(values: Any, played: Any) -> list[float | None]:
    """Per-set means over the sessions that played the set (None where none did)."""
    import numpy as np

    n = played.sum(axis=0)
    sums = np.where(played, values, 0.0).sum(axis=0)
    return [round(float(t) / int(k), 6) if k else None for t, k in zip(sums, n, strict=True)]


def per_set_curves(
    result: SimulationResult,
) -> dict[str, dict[str, dict[str, list[float | None]]]]:
    """Per set, by pattern then tolerance: the mean instructed, baseline and PE over the
    sessions that played the set (a set a safety limit skipped has no instruction or
    exertion, and averaged in as 0 it would read as an easy set), the share of sessions
    that played it, and the mean reward over all sessions (a skipped set earns nothing)."""
    m = result.model
    tol_of = m.cohort.tolerance[result.patient_idx]
    out: dict[str, dict[str, dict[str, list[float | None]]]] = {}
    for k, pattern in enumerate(m.pattern_ids):
        out[pattern] = {}
        for code, tol in enumerate(TOLERANCES):
            sel = (result.pattern_idx == k) & (tol_of == code)
            if not sel.any():
                continue
            played = result.instructed[sel] > 0
            out[pattern][tol] = {
                "instructed": _played_means(result.instructed[sel], played),
                "baseline": _played_means(result.baseline[sel], played),
                "pe": _played_means(result.pe[sel], played),
                "reward": [round(float(x), 6) for x in result.reward[sel].mean(axis=0)],
                "played": [round(float(x), 6) for x in played.mean(axis=0)],
            }
    return out


def stopped_sessions(result: SimulationResult) -> list[dict[str, Any]]:
    """What the safety limits did to the sessions of each (patient, pattern) cell: how many
    ended early (their last set skipped), how many had a block stopped and how many blocks
    were, and how many sets were skipped in all."""
    import numpy as np

    m = result.model
    skipped = result.instructed == 0
    # A block stopped: some of its sets skipped because a high exertion ended it (the rule
    # code of stop_if_pe_at_least; the same code on a played set was a rest).
    high_pe = 1 + SHIELD_RULES.index("stop_if_pe_at_least")
    ended = skipped & (result.shield == high_pe)
    block_of = m.session.block
    per_block = [ended[:, block_of == b].any(axis=1) for b in range(m.session.n_blocks)]
    stopped_blocks = np.stack(per_block, axis=1).sum(axis=1)
    out = []
    for p, patient in enumerate(m.patient_ids):
        for k, pattern in enumerate(m.pattern_ids):
            sel = (result.patient_idx == p) & (result.pattern_idx == k)
            if not sel.any():
                continue
            out.append(
                {
                    "patient": patient,
                    "tolerance": TOLERANCES[int(m.cohort.tolerance[p])],
                    "pattern": pattern,
                    "sessions": int(sel.sum()),
                    "ended_early": int(skipped[sel, -1].sum()),
                    "sessions_with_a_block_stopped": int((stopped_blocks[sel] > 0).sum()),
                    "blocks_stopped": int(stopped_blocks[sel].sum()),
                    "sets_skipped": int(skipped[sel].sum()),
                }
            )
    return out

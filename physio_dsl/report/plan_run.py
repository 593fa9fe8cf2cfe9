"""Evaluate one plan with every configured policy and write its report folder."""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ..atomic import write_text_atomic
from ..schema import ExercisePlan
from .learned import LearnedPolicy

__all__ = ["SCHEMA_VERSION", "evaluate_plan", "learned_entry", "plan_section"]

SCHEMA_VERSION = 1


def _versions() -> dict[str, str]:
    from ..agents.training import package_versions

    return package_versions()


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


def learned_entry(config: Path, art: LearnedPolicy, folder: Path) -> dict[str, Any]:
    """A learned policy's facts in a report's ``summary.json`` (its artifact relative to
    the report ``folder``)."""
    from ..agents.artifacts import read_meta

    meta = read_meta(art.artifact)
    return {
        "final_training_reward": meta.get("final_training_reward"),
        "training_steps": meta.get("steps"),
        "kind": "learned",
        "algorithm": art.algorithm,
        "config": str(config),
        "artifact": os.path.relpath(art.artifact, folder),
        "config_hash": art.config_hash,
        "trained_on": str(art.training_plan),
    }


def evaluate_plan(
    plan_path: Path,
    out_root: Path,
    learned: dict[str, LearnedPolicy],
    seed: int | None = None,
    episodes: int | None = None,
    progress: Callable[[str], None] = lambda message: None,
    logs: tuple[str, ...] = ("parquet",),
) -> dict[str, Any]:
    """Evaluate ``plan_path``'s policies over its cohort; write ``out_root/<plan name>/``.

    ``learned`` maps a policy config path (as resolved) to its trained artifact; ``logs``
    are the per-set log formats to write (parquet, csv, jsonl). Returns the summary (the
    content of ``summary.json``).
    """
    from ..agents.policies import resolve_policy
    from ..compile.evaluation import plan_model
    from ..loader import load_plan
    from ..sim.records import columns_for, set_table
    from ..sim.simulate import cell_indices, simulate_policy
    from .exports import write_logs
    from .figures import policy_figure, reward_figure
    from .markdown import report_markdown
    from .paper import compare_with_paper
    from .summary import per_set_curves, summarize

    bundle = load_plan(plan_path)
    plan = bundle.plan
    ev = plan.evaluate
    run_seed = ev.seed if seed is None else seed
    n_episodes = ev.episodes if episodes is None else episodes
    folder = out_root / plan.name
    (folder / "figures").mkdir(parents=True, exist_ok=True)
    base_model = plan_model(bundle)
    policies: list[dict[str, Any]] = []
    tables = []
    for ref in bundle.policies:
        model = base_model
        entry: dict[str, Any] = {"name": ref.name}
        if ref.is_builtin:
            policy = resolve_policy(ref.name, model)
            entry.update(kind="builtin", description=getattr(policy, "description", ""))
        else:
            from ..agents.artifacts import artifact_specs

            assert ref.path is not None
            art = learned[str(ref.path.resolve())]
            state, actions = artifact_specs(art.artifact)
            model = plan_model(bundle, state, actions)
            policy = resolve_policy(art.artifact, model)
            entry.update(learned_entry(ref.path, art, folder))
        progress(f"evaluating {ref.name}")
        pi, ki = cell_indices(model, n_episodes)
        result = simulate_policy(model, policy, pi, ki, run_seed, ev.noise_sd)
        entry.update(summarize(result))
        entry["per_set"] = per_set_curves(result)
        policies.append(entry)
        tables.append(set_table(result))
    progress("writing logs")
    write_logs(folder, tables, columns_for(base_model.term_names), logs)
    progress("drawing figures")
    goal = plan.goal_per_set()
    figures = []
    # One figure per policy (its patterns as panels); figures of an earlier run's layout
    # or policies would describe another run.
    for old in (folder / "figures").glob("*.png"):
        old.unlink()
    for entry in policies:
        if entry["name"] == "random":
            continue
        name = f"figures/{entry['name']}.png"
        title = f"{plan.name} · {entry['name']}: instructed vs baseline reps and PE per set"
        policy_figure(folder / name, title, entry["per_set"], goal)
        figures.append({"policy": entry["name"], "file": name})
    cell_keys = [(c["tolerance"], c["pattern"]) for c in policies[0]["cells"]]
    values = [
        [
            next(
                c["mean_episode_reward"]
                for c in p["cells"]
                if (c["tolerance"], c["pattern"]) == key
            )
            for key in cell_keys
        ]
        for p in policies
    ]
    reward_figure(
        folder / "figures/reward_by_cell.png",
        f"{plan.name}: mean episode reward per patient and daily pattern",
        [p["name"] for p in policies],
        [f"{t} · {k}" for t, k in cell_keys],
        values,
        plan.n_sets,
    )
    noise = {
        pid: float(sd)
        for pid, sd in zip(base_model.patient_ids, base_model.cohort.noise_sd, strict=True)
    }
    summary: dict[str, Any] = {
        "schema_version": SCHEMA_VERSION,
        "plan": plan_section(plan, plan_path),
        "seed": run_seed,
        "episodes_per_cell": n_episodes,
        "noise_sd": noise,
        "reward": bundle.reward.id,
        "patients": list(base_model.patient_ids),
        "patterns": list(base_model.pattern_ids),
        "versions": _versions(),
        "policies": policies,
        "figures": figures,
        "logs": list(logs),
    }
    comparison = compare_with_paper(plan.name, policies)
    if comparison:
        summary["paper_comparison"] = comparison
    progress("writing report")
    write_text_atomic(
        folder / "summary.json", json.dumps(summary, indent=2, allow_nan=False) + "\n"
    )
    write_text_atomic(folder / "report.md", report_markdown(summary))
    return summary

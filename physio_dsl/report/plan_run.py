"""Evaluate one plan with every configured policy and write its report folder."""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..atomic import write_text_atomic
from .exports import DEFAULT_LOGS
from .learned import LearnedPolicy

__all__ = ["RunOptions", "evaluate_plan"]


@dataclass(frozen=True)
class RunOptions:
    """How every plan of a ``physio run`` is evaluated (plain data: it travels to workers)."""

    seed: int | None = None
    """The seed of every plan (default: each plan's ``evaluate.seed``)."""
    episodes: int | None = None
    """Sessions per patient and daily pattern (default: each plan's ``evaluate.episodes``)."""
    logs: tuple[str, ...] = DEFAULT_LOGS
    """The per-set log formats to write (parquet, csv, jsonl)."""


def evaluate_plan(
    plan_path: Path,
    out_root: Path,
    learned: dict[str, LearnedPolicy],
    options: RunOptions = RunOptions(),
    progress: Callable[[str], None] = lambda message: None,
) -> dict[str, Any]:
    """Evaluate ``plan_path``'s policies over its cohort; write ``out_root/<plan name>/``.

    ``learned`` maps a policy config path (as resolved) to its trained artifact. Returns
    the summary (the content of ``summary.json``).
    """
    from ..agents.policies import resolve_policy
    from ..compile.evaluation import plan_model
    from ..loader import load_plan
    from ..sim.records import columns_for, set_table
    from ..sim.simulate import cell_indices, simulate_policy
    from .exports import write_logs
    from .figures import PolicyFigures, reward_figure
    from .markdown import report_markdown
    from .paper import compare_with_paper
    from .run_summary import (
        per_set_curves,
        plan_summary,
        policy_entry,
        stopped_sessions,
        summarize,
    )

    bundle = load_plan(plan_path)
    plan = bundle.plan
    ev = plan.evaluate
    run_seed = ev.seed if options.seed is None else options.seed
    n_episodes = ev.episodes if options.episodes is None else options.episodes
    logs = options.logs
    folder = out_root / plan.name
    (folder / "figures").mkdir(parents=True, exist_ok=True)
    base_model = plan_model(bundle)
    policies: list[dict[str, Any]] = []
    tables = []
    for ref in bundle.policies:
        chosen, entry = policy_entry(ref, learned, folder)
        model = base_model
        if ref.path is not None:
            from ..agents.artifacts import artifact_specs

            model = plan_model(bundle, *artifact_specs(chosen))
        policy = resolve_policy(chosen, model)
        progress(f"evaluating {ref.name}")
        pi, ki = cell_indices(model, n_episodes)
        result = simulate_policy(model, policy, pi, ki, run_seed, ev.noise_sd)
        entry.update(summarize(result))
        entry["per_set"] = per_set_curves(result)
        entry["stopped"] = stopped_sessions(result)
        policies.append(entry)
        tables.append(set_table(result))
    progress("writing logs")
    write_logs(
        folder,
        tables,
        columns_for(base_model.term_names, base_model.hears_pain, base_model.measures_rom),
        logs,
    )
    progress("drawing figures")
    goal = plan.goal_per_set()
    day_titles = {k.id: k.title or k.id for k in bundle.patterns}
    figures = []
    # One figure per policy (its patterns as panels); figures of an earlier run's layout
    # or policies would describe another run.
    for old in (folder / "figures").glob("*.png"):
        old.unlink()
    with PolicyFigures(goal, day_titles) as drawn:
        for entry in policies:
            if entry["name"] == "random":
                continue
            name = f"figures/{entry['name']}.png"
            title = (
                f"{plan.title or plan.name} · {entry['name']}: reps asked and what the patient "
                "could do, and exertion, per set (sets played)"
            )
            drawn.draw(folder / name, title, entry["per_set"])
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
        f"{plan.title or plan.name}: mean reward per session, per patient group and day",
        [p["name"] for p in policies],
        [f"{t} · {day_titles.get(k, k)}" for t, k in cell_keys],
        values,
        plan.n_sets,
    )
    noise = {
        pid: float(sd)
        for pid, sd in zip(base_model.patient_ids, base_model.cohort.noise_sd, strict=True)
    }
    summary = plan_summary(
        bundle,
        plan_path,
        run={"seed": run_seed, "episodes_per_cell": n_episodes, "noise_sd": noise},
        rest={"policies": policies, "figures": figures, "logs": list(logs)},
    )
    comparison = compare_with_paper(plan.name, policies)
    if comparison:
        summary["paper_comparison"] = comparison
    progress("writing report")
    write_text_atomic(
        folder / "summary.json", json.dumps(summary, indent=2, allow_nan=False) + "\n"
    )
    titles = {i: d.entry.title for i, d in bundle.exercises.items() if d.entry.title}
    write_text_atomic(folder / "report.md", report_markdown(summary, titles))
    return summary

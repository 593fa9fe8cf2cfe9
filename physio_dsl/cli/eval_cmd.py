"""``physio eval``: a policy's mean episode reward over every cell of a plan's cohort."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import typer
from rich.table import Table

from .app import app
from .console import err_console, print_json


@app.command("eval")
def eval_cmd(
    plan: Path = typer.Option(..., "--plan", help="Plan whose cohort is evaluated."),
    policy: str = typer.Option(
        ...,
        "--policy",
        help="Built-in name (fixed, random, heuristic, oracle, belief) or a trained policy folder.",
    ),
    episodes: int | None = typer.Option(
        None,
        "--episodes",
        min=1,
        help="Sessions per (tolerance x pattern) cell "
        "(default: the plan's evaluate.episodes, 500).",
    ),
    seed: int | None = typer.Option(
        None, "--seed", min=0, help="Evaluation seed (default: the plan's evaluate.seed)."
    ),
    noise_sd: float | None = typer.Option(
        None, "--noise-sd", min=0.0, help="Override every patient's baseline noise (reps)."
    ),
    perception_off: bool = typer.Option(
        False,
        "--perception-off",
        help="Perfect perception, ignoring the plan's evaluate.perception (to compare).",
    ),
    json_out: bool = typer.Option(False, "--json", help="Print the evaluation as JSON on stdout."),
) -> None:
    """Evaluate a policy: mean episode reward, (instructed - baseline) reps and PE per cell."""
    from ..agents.artifacts import artifact_specs
    from ..agents.policies import BUILTIN_DESCRIPTIONS
    from ..loader import load_plan
    from ..report.evaluation import evaluate_policy, plan_model

    bundle = load_plan(plan)
    ev = bundle.plan.evaluate
    state = actions = None
    if policy not in BUILTIN_DESCRIPTIONS and Path(policy).is_dir():
        # A trained policy runs on the plan with the state and actions it was trained on.
        state, actions = artifact_specs(policy)
    model = plan_model(bundle, state, actions, perception=not perception_off)
    result = evaluate_policy(
        model,
        policy,
        episodes_per_cell=episodes if episodes is not None else ev.episodes,
        seed=seed if seed is not None else ev.seed,
        noise_sd=noise_sd if noise_sd is not None else ev.noise_sd,
    )
    data = result.to_json()
    data["plan"] = bundle.plan.name
    declared = None if perception_off else ev.perception
    data["perception"] = None if declared is None else declared.model_dump(mode="json")
    _print_table(data)
    if json_out:
        print_json(data)


def _perception_label(perception: dict[str, Any] | None) -> str:
    if perception is None:
        return "perfect perception"
    reps, pe = perception["reps"], perception["pe"]
    return (
        f"perception: reps miss {reps['miss_rate']:g}, extra {reps['extra_rate']:g}; "
        f"PE bias {pe['bias']:+g}, sd {pe['sd']:g}, not understood {pe['unrecognised_rate']:g}"
    )


def _print_table(data: dict[str, Any]) -> None:
    table = Table(
        title=f"{data['policy']} on {data['plan']}: {data['episodes_per_cell']} sessions per "
        f"cell, seed {data['seed']}, noise sd {sorted(set(data['noise_sd']))}, "
        f"{_perception_label(data['perception'])}",
        title_justify="left",
    )
    for col in ("tolerance", "pattern", "reward", "instr - base", "PE"):
        table.add_column(col, justify="right" if col not in ("tolerance", "pattern") else "left")
    for cell in data["cells"]:
        table.add_row(
            cell["tolerance"],
            cell["pattern"],
            f"{cell['mean_episode_reward']:.2f}",
            f"{cell['mean_instructed_minus_baseline']:+.2f}",
            f"{cell['mean_pe']:.2f}",
        )
    for group in data["tolerances"]:
        table.add_row(
            f"[bold]{group['tolerance']}[/bold]",
            "all",
            f"{group['mean_episode_reward']:.2f}",
            f"{group['mean_instructed_minus_baseline']:+.2f}",
            f"{group['mean_pe']:.2f}",
        )
    err_console.print(table)
    err_console.print(
        f"mean episode reward [bold]{data['mean_episode_reward']:.3f}[/bold] of "
        f"{len(data['cells'])} cells ({data['evaluation_path']} path, {data['seconds']:.1f} s)",
        highlight=False,
    )

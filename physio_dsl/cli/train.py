"""``physio train``: train a policy config and write its policy folder."""

from __future__ import annotations

from pathlib import Path

import typer

from .app import app
from .console import err_console, print_json


@app.command()
def train(
    config: Path = typer.Argument(..., help="Policy config YAML (kind: policy)."),
    plan: Path | None = typer.Option(
        None, "--plan", help="Plan to train on (default: the config's train.plan)."
    ),
    steps: int | None = typer.Option(
        None, "--steps", min=1, help="Training steps (default: the config's)."
    ),
    seed: int | None = typer.Option(
        None, "--seed", min=0, help="Training seed (default: the config's train.seed)."
    ),
    out: Path | None = typer.Option(
        None, "--out", help="Policy folder to write (default: policies/trained/<name>)."
    ),
    eval_freq: int | None = typer.Option(
        None, "--eval-freq", min=1, help="PPO only: evaluate every N timesteps while training."
    ),
    progress: bool = typer.Option(True, "--progress/--no-progress", help="PPO progress bar."),
    json_out: bool = typer.Option(
        False, "--json", help="Print the artifact's meta.json on stdout."
    ),
) -> None:
    """Train tabular Q-learning or PPO (or let `auto` choose) and save the policy.

    The folder holds the policy (q_table.npz or ppo_model.zip), config.resolved.yaml and
    meta.json (config hash, command, versions, seed, time, learner and why, final reward).
    """
    from ..agents.training import train_policy

    # The command as it was given, rebuilt from the parsed options (``main(argv)`` may be
    # called from Python, where sys.argv belongs to someone else).
    command = ["physio", "train", str(config)]
    for flag, value in (
        ("--plan", plan),
        ("--steps", steps),
        ("--seed", seed),
        ("--out", out),
        ("--eval-freq", eval_freq),
    ):
        if value is not None:
            command += [flag, str(value)]
    outcome = train_policy(
        config,
        plan=plan,
        steps=steps,
        seed=seed,
        out=out,
        command=command,
        progress=progress,
        eval_freq=eval_freq,
        log=lambda msg: err_console.print(msg, highlight=False),
    )
    meta = outcome.meta
    err_console.print(
        f"[green]trained[/green] {meta['name']}: {meta['steps']:,} steps in "
        f"{meta['training_seconds']:.2f} s, final training reward "
        f"{meta['final_training_reward']}, seed {meta['seed']} -> {outcome.path}",
        highlight=False,
    )
    if json_out:
        print_json(meta)

"""``physio sim``: simulate sessions with a policy and write one JSON record per set."""

from __future__ import annotations

import sys
from pathlib import Path

import typer

from .app import app
from .cohort import pick_patients, pick_patterns, pick_reward
from .console import err_console


@app.command()
def sim(
    plan: Path = typer.Argument(..., help="Exercise plan YAML file."),
    patient: str | None = typer.Option(
        None, "--patient", help="Patient file, or id/tolerance in the plan's cohort (default: all)."
    ),
    pattern: str | None = typer.Option(
        None, "--pattern", help="Pattern id in the plan's cohort, or a pattern file (default: all)."
    ),
    policy: str = typer.Option(
        "heuristic",
        "--policy",
        help="fixed, random, heuristic, oracle, belief, or a trained policy folder.",
    ),
    episodes: int = typer.Option(
        1, "--episodes", min=1, max=1_000_000, help="Sessions per (patient, pattern)."
    ),
    seed: int | None = typer.Option(None, "--seed", min=0, help="Run seed (default: the plan's)."),
    noise: float | None = typer.Option(
        None, "--noise-sd", min=0.0, max=10.0, help="Override baseline noise (sd, reps)."
    ),
    reward: Path | None = typer.Option(None, "--reward", help="Reward file (default: Eq. 2)."),
    out: Path | None = typer.Option(None, "--out", help="JSONL file to write (default: stdout)."),
) -> None:
    """Simulate sessions and write JSONL: one object per set (Eq. 1, PE, Eq. 2 per record)."""
    from ..agents.policies import policy_specs, resolve_policy
    from ..atomic import write_lines_atomic
    from ..compile import compile_model
    from ..loader import load_plan
    from ..sim.simulate import cell_indices, records_to_jsonl, simulate_policy

    bundle = load_plan(plan)
    patients = pick_patients(bundle, patient)
    patterns = pick_patterns(bundle, pattern)
    reward_spec = pick_reward(bundle, reward)
    run_seed = bundle.plan.evaluate.seed if seed is None else seed
    noise_sd = noise if noise is not None else bundle.plan.evaluate.noise_sd
    state, actions = policy_specs(policy)
    model = compile_model(
        bundle.plan,
        patients,
        patterns,
        reward_spec,
        state,
        actions,
        noise_sd=noise_sd,
        perception=bundle.plan.evaluate.perception,
    )
    chosen = resolve_policy(policy, model)
    model = getattr(chosen, "model", model)
    patient_idx, pattern_idx = cell_indices(model, episodes)
    result = simulate_policy(model, chosen, patient_idx, pattern_idx, run_seed, noise_sd)
    lines = records_to_jsonl(result.records())
    if out is None:
        for line in lines:
            sys.stdout.write(line)
        sys.stdout.flush()
    else:
        write_lines_atomic(out, lines)
    err_console.print(
        f"{result.n_episodes} session(s) x {model.session.n_sets} sets, policy {chosen.name}, "
        f"seed {run_seed}: mean episode reward {result.returns.mean():.3f} / {model.session.n_sets}"
        + (f" -> {out}" if out else "")
    )

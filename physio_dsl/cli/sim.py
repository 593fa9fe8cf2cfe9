"""``physio sim``: simulate sessions with a policy and write one JSON record per set."""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

from ..agents.policies import policy_specs, resolve_policy
from ..atomic import write_lines_atomic
from ..compile.evaluation import eval_settings, plan_model
from ..loader import load_plan
from ..loader.lookup import pick_patients, pick_patterns, pick_reward
from ..sim.simulate import cell_indices, records_to_jsonl, simulate_policy
from .console import say


def sim(
    plan: Path,
    patient: str | None,
    pattern: str | None,
    policy: str,
    episodes: int,
    seed: int | None,
    noise_sd: float | None,
    reward: Path | None,
    out: Path | None,
    explore: float | None = None,
) -> None:
    """Simulate ``episodes`` sessions per patient and daily pattern and write JSONL records."""
    bundle = load_plan(plan)
    run_seed, noise = eval_settings(bundle, seed, noise_sd)
    state, actions = policy_specs(policy)
    model = plan_model(
        bundle,
        state,
        actions,
        patients=pick_patients(bundle, patient),
        patterns=pick_patterns(bundle, pattern),
        reward=pick_reward(bundle, reward),
        noise_sd=noise,
    )
    if explore is not None:  # --explore replaces the plan's (0: none)
        model = dataclasses.replace(model, explore=float(explore))
    chosen = resolve_policy(policy, model)
    model = getattr(chosen, "model", model)
    patient_idx, pattern_idx = cell_indices(model, episodes)
    result = simulate_policy(model, chosen, patient_idx, pattern_idx, run_seed, noise)
    lines = records_to_jsonl(result.records())
    if out is None:
        for line in lines:
            sys.stdout.write(line)
        sys.stdout.flush()
    else:
        write_lines_atomic(out, lines)
    say(
        f"{result.n_episodes} session(s) x {model.session.n_sets} sets, policy {chosen.name}, "
        f"seed {run_seed}: mean episode reward {result.returns.mean():.3f} / {model.session.n_sets}"
        + (f" -> {out}" if out else "")
    )

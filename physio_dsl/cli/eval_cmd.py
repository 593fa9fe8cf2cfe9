"""``physio eval``: a policy's mean episode reward for each patient and daily pattern of a plan."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rich.table import Table

from ..agents.policies import policy_specs
from ..compile.evaluation import eval_settings, plan_model
from ..loader import PlanBundle, load_plan
from ..report.evaluation import evaluate_policy
from .console import console, print_json, say, styled


@dataclass(frozen=True)
class EvalRequest:
    """What ``physio eval`` is asked, whichever way it runs (here, in chunks or on Ray)."""

    plan: Path
    policy: str
    episodes: int | None  # per cell; None: the plan's evaluate.episodes
    seed: int | None  # None: the plan's evaluate.seed
    noise_sd: float | None  # None: the plan's evaluate.noise_sd, else each patient's own
    perception_off: bool  # perfect perception instead of the plan's evaluate.perception
    json_out: bool  # the evaluation as JSON on stdout too


def evaluate(request: EvalRequest) -> None:
    """Evaluate the policy on every cell of the plan's cohort and print the table."""
    bundle = load_plan(request.plan)
    ev = bundle.plan.evaluate
    # A trained policy runs on the plan with the state and actions it was trained on.
    state, actions = policy_specs(request.policy)
    model = plan_model(bundle, state, actions, perception=not request.perception_off)
    run_seed, run_noise = eval_settings(bundle, request.seed, request.noise_sd)
    result = evaluate_policy(
        model,
        request.policy,
        episodes_per_cell=request.episodes if request.episodes is not None else ev.episodes,
        seed=run_seed,
        noise_sd=run_noise,
    )
    data = result.to_json()
    describe_plan(data, bundle, request.perception_off)
    print_evaluation(data)
    if request.json_out:
        print_json(data)


def describe_plan(data: dict[str, Any], bundle: PlanBundle, perception_off: bool) -> None:
    """Add the plan's facts that the table and ``--json`` show to an evaluation's ``data``."""
    declared = None if perception_off else bundle.plan.evaluate.perception
    data["plan"] = bundle.plan.name
    data["perception"] = None if declared is None else declared.model_dump(mode="json")
    data["limits"] = bundle.plan.safety is not None
    data["sets_per_session"] = bundle.plan.n_sets


def _perception_label(perception: dict[str, Any] | None) -> str:
    if perception is None:
        return "perfect perception"
    reps, pe = perception["reps"], perception["pe"]
    return (
        f"perception: reps miss {reps['miss_rate']:g}, extra {reps['extra_rate']:g}; "
        f"PE bias {pe['bias']:+g}, sd {pe['sd']:g}, not understood {pe['unrecognised_rate']:g}"
    )


# The same words as report.md's tables and the TUI.
_COLUMNS = ("tolerance", "daily pattern", "reward", "instructed − baseline reps", "PE")
_SHIELD = "safety shield"


def _n(count: int, noun: str) -> str:
    return f"{count} {noun}" + ("" if count == 1 else "s")


def print_evaluation(data: dict[str, Any]) -> None:
    """An evaluation's table (per cell, then per tolerance) and its summary lines."""
    n_patterns = len({cell["pattern"] for cell in data["cells"]})
    table = Table(
        title=styled(
            f"{data['policy']} on {data['plan']}: {data['episodes_per_cell']} sessions per "
            f"patient and daily pattern, seed {data['seed']}, "
            f"noise sd {sorted(set(data['noise_sd']))}, "
            f"{_perception_label(data['perception'])}"
        ),
        title_justify="left",
    )
    shielded = data.get("limits", False)
    columns = (*_COLUMNS, _SHIELD) if shielded else _COLUMNS
    for col in columns:
        table.add_column(col, justify="left" if col in _COLUMNS[:2] else "right")
    for row, label in [(c, c["pattern"]) for c in data["cells"]] + [
        (g, "all") for g in data["tolerances"]
    ]:
        first = styled((row["tolerance"], "bold")) if label == "all" else styled(row["tolerance"])
        values = [
            first,
            styled(label) if label != "all" else "all",
            f"{row['mean_episode_reward']:.2f}",
            f"{row['mean_instructed_minus_baseline']:+.2f}",
            f"{row['mean_pe']:.2f}",
        ]
        if shielded:
            values.append(_shield_cell(row))
        table.add_row(*values)
    console().print(table)
    say(
        "mean episode reward ",
        (f"{data['mean_episode_reward']:.3f}", "bold"),
        f" over {_n(len(data['tolerances']), 'patient')} × {_n(n_patterns, 'daily pattern')}"
        f" ({data['seconds']:.1f} s)",
    )
    if shielded:
        sets = data["episodes_per_cell"] * len(data["cells"]) * data["sets_per_session"]
        say(
            "safety shield: ",
            (f"{data['shield_activations']}", "bold"),
            f" of {sets} sets changed by the plan's limits",
            f" ({_rules_text(data['shield_rules'])})" if data["shield_rules"] else "",
        )


def _rules_text(rules: dict[str, int]) -> str:
    return ", ".join(f"{name} {count}" for name, count in rules.items())


def _shield_cell(row: dict[str, Any]) -> str:
    """Activations, with the most frequent rule."""
    if not row["shield_activations"]:
        return "0"
    top = max(row["shield_rules"].items(), key=lambda kv: kv[1])[0]
    return f"{row['shield_activations']} ({top})"

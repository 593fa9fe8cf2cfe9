"""``physio ope``: a candidate policy's value estimated from logged sessions.

The command is declared here (``commands.py`` imports this module to register it); like
every command it imports its work (numba, the ope package) only when it runs.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import typer

from .application import app
from .options import logs_argument, seed_option

LOGS_HELP = (
    "The plan the logs were played on (a YAML file, first; default: paper_uniform_10), then "
    "the session logs: physio sim JSONL files, or physio serve --log folders (session.jsonl)."
)
METHOD_HELP = (
    "wis (per-decision weighted importance sampling), dr (weighted doubly robust), fqe "
    "(fitted Q evaluation) or model (the candidate simulated on patients fitted to the "
    "logs; needs no propensity); default: wis, dr and fqe."
)

# Written out, not read from ope (which imports numpy): tests/test_ope_cli.py holds the
# numbers to ope.evaluate.RESAMPLES and ope.model.MODEL_RESAMPLES.
RESAMPLES_HELP = "Bootstrap resamples of the sessions (default: 200; model: 100 refits)."


@app.command()
def ope(
    logs: list[Path] = logs_argument(LOGS_HELP, "[PLAN] LOGS..."),
    policy: str = typer.Option(
        ..., "--policy", help="The candidate: a built-in rule or a trained policy (its name)."
    ),
    method: list[str] = typer.Option([], "--method", help=METHOD_HELP),
    level: float = typer.Option(
        0.9, "--level", min=0.5, max=0.999, help="Confidence level of the bootstrap interval."
    ),
    resamples: int | None = typer.Option(
        None, "--resamples", min=20, max=100_000, help=RESAMPLES_HELP
    ),
    seed: int = seed_option("Bootstrap seed", default=None),
    json_out: bool = typer.Option(False, "--json", help="Print one JSON object per method."),
) -> None:
    """Estimate a candidate policy's value per session on logged patients (docs/ope.md).

    Each method prints its estimate with a bootstrap interval and its effective sample
    size, or why the logs cannot support it (no overlap with the candidate's actions, no
    logged propensity, no rewards). Exit 1 when no method gives an estimate.
    """
    from ..errors import PhysioError
    from ..loader import load_plan
    from ..loader.shipped import PAPER_PLAN, shipped_path
    from ..ope.evaluate import (
        METHODS,
        RESAMPLES,
        Estimate,
        NoOverlap,
        applicability,
        candidate,
        estimate_all,
        overlap,
    )
    from ..ope.logs import read_logged_sessions
    from ..ope.model import (
        MODEL_ASSUMES,
        MODEL_RESAMPLES,
        describe,
        fit_model,
        model_applicability,
        model_estimate,
    )
    from ..ope.rewards import plan_rewards
    from .console import say

    every = (*METHODS, "model")
    methods = list(method) or list(METHODS)
    unknown = [m for m in methods if m not in every]
    if unknown:
        raise PhysioError(f"unknown --method {', '.join(unknown)} (one of {', '.join(every)})")
    weighing = [m for m in methods if m != "model"]
    # The plan, when given, is the first positional argument (as in every command).
    from ..loader.yaml_source import YAML_SUFFIXES

    plan = logs[0] if logs and logs[0].suffix in YAML_SUFFIXES else None
    logs = logs[1:] if plan is not None else logs
    if not logs:
        raise PhysioError("give the session logs to evaluate on (after the plan)")
    plan_path = plan if plan is not None else shipped_path(PAPER_PLAN)
    bundle = load_plan(plan_path)
    n_sets = bundle.plan.n_sets
    read = read_logged_sessions(list(logs), n_sets, bundle.plan.goal_per_set(), str(plan_path))
    if read.n_sessions == 0:
        if not read.dropped:
            raise PhysioError(f"{', '.join(read.files)}: no logged set in these logs (empty)")
        raise PhysioError(
            f"no complete session of {n_sets} sets in the logs ({read.dropped} incomplete)"
        )
    logged = plan_rewards(bundle, read)
    dropped = f" ({logged.dropped} incomplete left out)" if logged.dropped else ""
    uses = applicability(logged)
    say(f"{logged.n_sessions} logged session(s){dropped}; {uses}; {model_applicability(logged)}")
    if logged.reward_note and logged.has_reward and weighing:
        say(f"rewards {logged.reward_note}")
    results: dict[str, Estimate | NoOverlap] = {}
    weighted = resamples or RESAMPLES
    if weighing:
        try:
            cand = candidate(bundle, logged, policy, seed)
        except NoOverlap as exc:
            raise PhysioError(f"{policy}: {exc}") from None
        if logged.has_reward:
            say(overlap(cand))
        found = estimate_all(cand, weighing, level=level, resamples=weighted, seed=seed)
        results.update(zip(weighing, found, strict=True))
    refits = resamples or MODEL_RESAMPLES
    if "model" in methods:
        try:
            fitted = fit_model(bundle, logged, refits, seed)
            say(f"model: fitted {describe(fitted.fitted)}; it {MODEL_ASSUMES}")
            results["model"] = model_estimate(fitted, policy, level)
        except NoOverlap as exc:
            results["model"] = exc
    estimated = 0
    for m in methods:
        result = results[m]
        if isinstance(result, NoOverlap):
            if json_out:
                row = {"policy": policy, "method": m, "refused": str(result)}
                sys.stdout.write(json.dumps(row) + "\n")
            say(f"{policy} {m}: refused: {result}")
            continue
        estimated += 1
        over = f"{refits} refits" if m == "model" else f"{weighted} resamples"
        if json_out:
            found_row = result.as_json() | ({"resamples": refits} if m == "model" else {})
            sys.stdout.write(json.dumps(found_row) + "\n")
        else:
            sys.stdout.write(
                f"{result.policy} {result.method}: {result.estimate:.3f} per session "
                f"[{result.ci_low:.3f}, {result.ci_high:.3f}] ({level:.0%} bootstrap over "
                f"{over}), {result.sessions} sessions, ESS {result.ess:.1f}\n"
            )
    sys.stdout.flush()
    if estimated == 0:
        if "model" not in methods and model_applicability(logged).startswith("model: applies"):
            say(
                f"no estimate from the logged rewards; --method model gives {policy}'s value "
                "on the simulator with the patients fitted to these logs (a model's value, "
                "not a measurement: docs/ope.md)"
            )
        raise typer.Exit(1)

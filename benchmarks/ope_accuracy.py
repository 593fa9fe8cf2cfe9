"""How well ``physio ope`` estimates a policy's value, against the simulated truth.

Logs come from the simulator under the heuristic exploring with epsilon 0.1 and 0.3 on the
paper's plan (patient and daily pattern drawn uniformly per session); every candidate is
replayed on them and estimated with each method (WIS, DR, FQE, 90% bootstrap intervals),
and compared with its true value on the same patients: the candidate simulated on the very
sessions of the logs (same seed, same episodes: the same baselines), averaged. Over the
repetitions (disjoint sessions of one large pool per epsilon) it reports, per candidate,
the overlap its sessions had (the behaviour's chance of its actions, how often they were
taken, how many sets some session follows it through, the per-decision weights' ESS, the
share of its decisions in a logged cell), and per method bias, RMSE and interval coverage,
or how often it refused and why, with what it would have said with its refusal rule off.
Prints a Markdown table; docs/ope.md holds the one measured on the 2-core machine.

    PHYSIO_POLICY_DIR=... python benchmarks/ope_accuracy.py            # 50 repetitions
    python benchmarks/ope_accuracy.py --reps 5 --candidates fixed,heuristic

The trained candidates (rich_q, belief_q, paper_q) must be in the policy store first
(``physio train policies/rich_q.yaml`` and so on).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
PLAN = ROOT / "plans" / "paper_uniform_10.yaml"
CANDIDATES = "rich_q,belief_q,paper_q,fixed,oracle,heuristic,random"


def _subset(c, rows):
    """The candidate's arrays on some of the logged sessions."""
    return dataclasses.replace(
        c,
        reward=np.ascontiguousarray(c.reward[rows]),
        ratio=np.ascontiguousarray(c.ratio[rows]),
        x=np.ascontiguousarray(c.x[rows]),
        a=np.ascontiguousarray(c.a[rows]),
        b=np.ascontiguousarray(c.b[rows]),
    )


def true_returns(bundle, policy: str, pi, ki, seed: int) -> np.ndarray:
    """Each logged session's return had ``policy`` played it (same patients and days)."""
    from physio_dsl.agents.policies import policy_specs, resolve_policy
    from physio_dsl.compile.evaluation import plan_model
    from physio_dsl.sim.simulate import simulate_policy

    state, actions = policy_specs(policy)
    model = plan_model(bundle, state, actions)
    chosen = resolve_policy(policy, model)
    model = getattr(chosen, "model", model)
    return simulate_policy(model, chosen, pi, ki, seed).returns


def _propensity_k(logs, behaviour_action: np.ndarray, epsilon: float) -> np.ndarray:
    """How many adjustments the behaviour could explore among at each logged decision."""
    own = logs.action == behaviour_action
    share = np.where(own, logs.propensity - (1.0 - epsilon), logs.propensity)
    return np.rint(epsilon / share).astype(np.int64)


def _reason(message: str) -> str:
    """A refusal's reason in a few words (the full message is printed below the table)."""
    if "bootstrap resamples" in message:
        return "over 1/4 of bootstrap resamples unsupported"
    if "no logged session of" in message:
        last = message.split("through set ")[1].split(" ")[0]
        return f"ESS 0: no session follows it through set {last}"
    if "effective sample size is" in message and "only" not in message:
        return "weights' ESS < 5"
    if "only" in message and "decisions" in message:
        share = message.split("only ")[1].split(" ")[0]
        return f"{share} of its decisions in a logged (set, state, action) (needed 99%)"
    if "which no logged session ever took there" in message:
        return "takes an action never logged at that set"
    return message


def run(args: argparse.Namespace) -> list[dict]:
    from physio_dsl.compile.evaluation import plan_model
    from physio_dsl.loader import load_plan
    from physio_dsl.ope.estimators import kish
    from physio_dsl.ope.evaluate import METHODS, NoOverlap, candidate, estimate, support
    from physio_dsl.ope.logs import sessions_from_simulation
    from physio_dsl.sim.simulate import simulate

    bundle = load_plan(PLAN)
    base = plan_model(bundle)
    rows: list[dict] = []
    sizes = sorted(int(n) for n in args.sizes.split(","))
    pool = args.reps * max(sizes)
    for epsilon in (float(e) for e in args.epsilons.split(",")):
        rng = np.random.default_rng(args.seed)
        pi = rng.integers(0, len(base.patient_ids), size=pool).astype(np.int64)
        ki = rng.integers(0, len(base.pattern_ids), size=pool).astype(np.int64)
        start = time.perf_counter()
        behaviour = dataclasses.replace(base, explore=epsilon)
        logs = sessions_from_simulation(simulate(behaviour, "heuristic", pi, ki, args.seed))
        print(
            f"eps {epsilon}: {pool} logged sessions in {time.perf_counter() - start:.1f} s",
            file=sys.stderr,
        )
        # The behaviour's own action at every logged history (before its exploration),
        # and how many adjustments its exploration drew among there.
        own = candidate(bundle, logs, "heuristic", seed=args.seed).b
        k = _propensity_k(logs, own, epsilon)
        for name in args.candidates.split(","):
            start = time.perf_counter()
            c = candidate(bundle, logs, name, seed=args.seed)
            truth = true_returns(bundle, name, pi, ki, args.seed)
            # The behaviour's probability of the candidate's action at each logged decision
            # (every adjustment allowed where k is the whole grid; its own action always).
            allowed = (k == c.n_actions) | (c.b == own)
            chance = (1.0 - epsilon) * (c.b == own) + epsilon / k * allowed
            for n in sizes:
                found: dict[str, list] = {m: [] for m in METHODS}
                unrefused: dict[str, list] = {m: [] for m in METHODS}
                refused: dict[str, list[str]] = {m: [] for m in METHODS}
                message: dict[str, str] = {}
                positivity, matched, followed, weights_ess, covered = [], [], [], [], []
                for r in range(args.reps):
                    sessions = np.arange(r * max(sizes), r * max(sizes) + n)
                    sub = _subset(c, sessions)
                    true_value = float(truth[sessions].mean())
                    # Per-decision overlap: the reward of set t is weighed by the sessions
                    # whose first t actions are the candidate's (the product of ratios).
                    rho = np.cumprod(sub.ratio, axis=1)
                    through = (rho > 0).sum(axis=0)
                    positivity.append(float((chance[sessions] > 0).mean()))
                    matched.append(float((sub.ratio > 0).mean()))
                    followed.append(int((through > 0).sum()))
                    weights_ess.append(float(min(map(kish, rho.T))))
                    covered.append(support(sub))
                    for method in METHODS:
                        try:
                            e = estimate(method, sub, resamples=args.resamples, seed=r)
                        except NoOverlap as exc:
                            refused[method].append(_reason(str(exc)))
                            message.setdefault(method, str(exc))
                            if not args.unrefused:
                                continue
                            # What the method would have said with its refusal rule off
                            # (an estimate wherever its arrays hold one at all).
                            try:
                                e = estimate(
                                    method,
                                    sub,
                                    resamples=args.resamples,
                                    seed=r,
                                    min_support=0.0,
                                    min_ess=0.0,
                                )
                            except NoOverlap:
                                continue
                            unrefused[method].append(
                                (e.estimate, e.ci_low, e.ci_high, e.ess, true_value)
                            )
                            continue
                        found[method].append((e.estimate, e.ci_low, e.ci_high, e.ess, true_value))
                for method in METHODS:
                    row = {
                        "epsilon": epsilon,
                        "sessions": n,
                        "candidate": name,
                        "method": method,
                        "truth": float(truth.mean()),
                        "reps": args.reps,
                        "overlap": float(np.median(positivity)),
                        "matched": float(np.median(matched)),
                        "followed": float(np.median(followed)),
                        "weights_ess": float(np.median(weights_ess)),
                        "support": float(np.median(covered)),
                        "refused": len(refused[method]),
                        "reasons": sorted(set(refused[method]), key=refused[method].count)[::-1],
                        "message": message.get(method, ""),
                    }
                    row.update(_accuracy(found[method]))
                    row["unrefused"] = _accuracy(unrefused[method])
                    rows.append(row)
            print(f"  {name}: {time.perf_counter() - start:.1f} s", file=sys.stderr)
    return rows


def _accuracy(found: list) -> dict:
    """Bias, RMSE, coverage, mean width and ESS of (estimate, low, high, ess, truth) rows."""
    got = np.array(found).reshape(-1, 5)
    if not got.shape[0]:
        return {"estimated": 0}
    err = got[:, 0] - got[:, 4]
    inside = (got[:, 1] <= got[:, 4]) & (got[:, 4] <= got[:, 2])
    return {
        "estimated": int(got.shape[0]),
        "bias": float(err.mean()),
        "rmse": float(np.sqrt((err**2).mean())),
        "coverage": float(np.mean(inside)),
        "width": float((got[:, 2] - got[:, 1]).mean()),
        "ess": float(got[:, 3].mean()),
    }


def _figures(a: dict, reps: int) -> str:
    return f"{a['bias']:+.2f} / {a['rmse']:.2f} / {a['coverage']:.0%} ({a['estimated']}/{reps})"


def table(rows: list[dict]) -> str:
    """The Markdown table: per (epsilon, sessions, candidate) the overlap its sessions had
    (medians over the repetitions) and each method's bias / RMSE / 90% coverage where it
    gave an estimate, else its refusal (how often, the commonest reason) and, in
    brackets, what it would have given with its refusal rule off."""
    lines = [
        "| eps | sessions | candidate | truth | overlap | P's action logged | sets "
        "followed | weights' ESS | (set, state, action) logged | "
        + " | ".join(f"{m}: bias / RMSE / 90% coverage" for m in ("wis", "dr", "fqe"))
        + " |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    by_candidate: dict[tuple, dict[str, dict]] = {}
    for r in rows:
        by_candidate.setdefault((r["epsilon"], r["sessions"], r["candidate"]), {})[r["method"]] = r
    for (epsilon, n, name), methods in by_candidate.items():
        first = next(iter(methods.values()))
        cells = []
        for method in ("wis", "dr", "fqe"):
            r = methods[method]
            parts = []
            if r["estimated"]:
                parts.append(_figures(r, r["reps"]))
            if r["refused"]:
                parts.append(f"refused {r['refused']}/{r['reps']}: {r['reasons'][0]}")
                if r["unrefused"]["estimated"]:
                    parts.append(f"[rule off: {_figures(r['unrefused'], r['refused'])}]")
            cells.append("; ".join(parts))
        support = first["support"]
        logged = f"{support:.1%}" if support > 0 else "an action never logged at a set"
        lines.append(
            f"| {epsilon} | {n} | {name} | {first['truth']:.2f} | {first['overlap']:.0%} | "
            f"{first['matched']:.0%} | {first['followed']:.0f} | {first['weights_ess']:.1f} | "
            f"{logged} | " + " | ".join(cells) + " |"
        )
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reps", type=int, default=50, help="Repetitions (default 50).")
    parser.add_argument("--sizes", default="50,500", help="Logged sessions per repetition.")
    parser.add_argument("--epsilons", default="0.1,0.3", help="The behaviour's exploration.")
    parser.add_argument("--candidates", default=CANDIDATES, help="Policies to estimate.")
    parser.add_argument("--resamples", type=int, default=200, help="Bootstrap resamples.")
    parser.add_argument("--seed", type=int, default=0, help="Seed of the logs.")
    parser.add_argument(
        "--no-unrefused",
        dest="unrefused",
        action="store_false",
        help="Skip estimating refused cases with the refusal rule off.",
    )
    parser.add_argument("--rows", type=Path, help="Also write the measured rows (JSON) here.")
    args = parser.parse_args()
    rows = run(args)
    if args.rows:
        args.rows.write_text(json.dumps(rows, indent=1))
    print(table(rows))
    print(f"\n{args.reps} repetitions, {args.resamples} bootstrap resamples, seed {args.seed}")
    for r in rows:
        if r["message"]:
            print(
                f"\n- eps {r['epsilon']}, {r['sessions']} sessions, {r['candidate']} "
                f"{r['method']}: {r['message']}"
            )


if __name__ == "__main__":
    main()

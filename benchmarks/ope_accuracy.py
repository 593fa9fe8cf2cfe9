"""How well ``physio ope`` estimates a policy's value, against the simulated truth.

Logs come from the simulator under the heuristic exploring with epsilon 0.1 and 0.3 on the
paper's plan (patient and daily pattern drawn uniformly per session); every candidate is
replayed on them and estimated with each method (WIS, DR, FQE, 90% bootstrap intervals),
and compared with its true value on the same patients: the candidate simulated on the very
sessions of the logs (same seed, same episodes: the same baselines), averaged. Over the
repetitions (disjoint sessions of one large pool per epsilon) it reports bias, RMSE,
interval coverage and how often the method refused (no overlap). Prints a Markdown table;
docs/ope.md holds the one measured on the 2-core machine.

    PHYSIO_POLICY_DIR=... python benchmarks/ope_accuracy.py            # 50 repetitions
    python benchmarks/ope_accuracy.py --reps 5 --candidates fixed,heuristic

The trained candidates (rich_q, belief_q, paper_q) must be in the policy store first
(``physio train policies/rich_q.yaml`` and so on).
"""

from __future__ import annotations

import argparse
import dataclasses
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
        for name in args.candidates.split(","):
            start = time.perf_counter()
            c = candidate(bundle, logs, name, seed=args.seed)
            truth = true_returns(bundle, name, pi, ki, args.seed)
            for n in sizes:
                found: dict[str, list] = {m: [] for m in METHODS}
                refused: dict[str, str] = {}
                followers, weights_ess, covered = [], [], []
                for r in range(args.reps):
                    sessions = np.arange(r * max(sizes), r * max(sizes) + n)
                    sub = _subset(c, sessions)
                    true_value = float(truth[sessions].mean())
                    # The overlap in these sessions: how many follow the candidate through
                    # every set (what importance weights rest on), and the share of its
                    # decisions in a logged (set, state, action) (what fitted Q rests on).
                    rho = np.cumprod(sub.ratio, axis=1)
                    followers.append(int((rho[:, -1] > 0).sum()))
                    weights_ess.append(float(min(map(kish, rho.T))))
                    covered.append(support(sub))
                    for method in METHODS:
                        try:
                            e = estimate(method, sub, resamples=args.resamples, seed=r)
                        except NoOverlap as exc:
                            refused.setdefault(method, str(exc))
                            continue
                        found[method].append((e.estimate, e.ci_low, e.ci_high, e.ess, true_value))
                for method in METHODS:
                    got = np.array(found[method]).reshape(-1, 5)
                    row = {
                        "epsilon": epsilon,
                        "sessions": n,
                        "candidate": name,
                        "method": method,
                        "truth": float(truth.mean()),
                        "estimated": int(got.shape[0]),
                        "reps": args.reps,
                        "refusal": refused.get(method, ""),
                        "followers": float(np.median(followers)),
                        "weights_ess": float(np.median(weights_ess)),
                        "support": float(np.median(covered)),
                    }
                    if got.shape[0]:
                        err = got[:, 0] - got[:, 4]
                        inside = (got[:, 1] <= got[:, 4]) & (got[:, 4] <= got[:, 2])
                        row.update(
                            bias=float(err.mean()),
                            rmse=float(np.sqrt((err**2).mean())),
                            coverage=float(np.mean(inside)),
                            width=float((got[:, 2] - got[:, 1]).mean()),
                            ess=float(got[:, 3].mean()),
                        )
                    rows.append(row)
            print(f"  {name}: {time.perf_counter() - start:.1f} s", file=sys.stderr)
    return rows


def table(rows: list[dict]) -> str:
    """The Markdown table of the estimated rows, then one line per candidate and size with
    the methods that refused it in every repetition and the overlap its sessions had
    (medians over the repetitions)."""
    lines = [
        "| eps | sessions | candidate | truth | method | estimated | bias | RMSE "
        "| 90% coverage | CI width | ESS |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    refused: dict[tuple, list[dict]] = {}
    for r in rows:
        if "bias" not in r:
            refused.setdefault((r["epsilon"], r["sessions"], r["candidate"]), []).append(r)
            continue
        lines.append(
            f"| {r['epsilon']} | {r['sessions']} | {r['candidate']} | {r['truth']:.2f} | "
            f"{r['method']} | {r['estimated']}/{r['reps']} | {r['bias']:+.2f} | "
            f"{r['rmse']:.2f} | {r['coverage']:.0%} | {r['width']:.2f} | {r['ess']:.1f} |"
        )
    lines += [
        "",
        "| eps | sessions | candidate | truth | refused in every repetition | sessions "
        "following it through all sets | weights' ESS (least over the sets) | its decisions "
        "in a logged (set, state, action) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for (epsilon, n, name), group in refused.items():
        r = group[0]
        methods = ", ".join(g["method"] for g in group)
        logged = f"{r['support']:.1%}" if r["support"] > 0 else "an action never logged at a set"
        lines.append(
            f"| {epsilon} | {n} | {name} | {r['truth']:.2f} | {methods} | "
            f"{r['followers']:.0f} | {r['weights_ess']:.1f} | {logged} |"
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
    args = parser.parse_args()
    rows = run(args)
    print(table(rows))
    refusals = {(r["candidate"], r["method"]): r["refusal"] for r in rows if r["refusal"]}
    for (name, method), why in refusals.items():
        print(f"\n- {name} {method}: {why}")


if __name__ == "__main__":
    main()

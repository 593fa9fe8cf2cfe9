"""What ``physio train --from-logs`` learns from logged heuristic sessions, in true value.

Logs of 200, 1,000 and 5,000 sessions come from the simulator under the heuristic exploring
with epsilon 0.1 on the paper's plan (patient and daily pattern drawn uniformly per
session). A table of each config's state is learned from them (count-based penalty) and
simulated on a fresh evaluation cohort (100 sessions per patient and pattern, its own
seed), beside the heuristic itself and the same config trained online (Q-learning in the
simulator, from the policy store). The gate's verdict (ope on the logs) is shown too.
Prints a Markdown table; docs/ope.md holds the one measured on the 2-core machine.

    PHYSIO_POLICY_DIR=... python benchmarks/offline_learning.py
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
PLAN = ROOT / "plans" / "paper_uniform_10.yaml"


def main() -> None:
    from physio_dsl.agents.policies import BuiltinPolicy, resolve_policy
    from physio_dsl.compile.evaluation import plan_model
    from physio_dsl.compile.training import build_problem
    from physio_dsl.loader import load_plan
    from physio_dsl.ope.evaluate import NoOverlap, estimate, prepare, replay
    from physio_dsl.ope.logs import sessions_from_simulation
    from physio_dsl.ope.offline import behaviour_value, learn_table, split_sessions
    from physio_dsl.sim.simulate import cell_indices, simulate, simulate_policy

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="200,1000,5000")
    parser.add_argument("--configs", default="paper_q,rich_q")
    parser.add_argument("--penalty", type=float, default=1.0)
    parser.add_argument("--epsilon", type=float, default=0.1)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    bundle = load_plan(PLAN)
    base = plan_model(bundle)
    eval_pi, eval_ki = cell_indices(base, 100)
    eval_seed = 99
    heuristic = simulate_policy(base, BuiltinPolicy("heuristic"), eval_pi, eval_ki, eval_seed)
    print(f"heuristic (no exploration) on the evaluation cohort: {heuristic.returns.mean():.2f}")
    lines = [
        "| config | logged sessions | logged policy's value | learned: true value | gate "
        "(ope lower bound) | online Q-learning: true value | heuristic: true value |",
        "|---|---|---|---|---|---|---|",
    ]
    for name in args.configs.split(","):
        problem = build_problem(ROOT / "policies" / f"{name}.yaml")
        model = problem.model
        online = resolve_policy(name, model)
        online_value = simulate_policy(model, online, eval_pi, eval_ki, eval_seed).returns.mean()
        for n in (int(s) for s in args.sizes.split(",")):
            rng = np.random.default_rng(args.seed + n)
            pi = rng.integers(0, len(base.patient_ids), size=n).astype(np.int64)
            ki = rng.integers(0, len(base.pattern_ids), size=n).astype(np.int64)
            behaviour = dataclasses.replace(base, explore=args.epsilon)
            logs = sessions_from_simulation(simulate(behaviour, "heuristic", pi, ki, args.seed + n))
            # As physio train --from-logs: learn from one half, judge on the other.
            learning, judging = split_sessions(logs)
            policy, _ = learn_table(model, learning, args.penalty, f"{name}_offline")
            value = simulate_policy(model, policy, eval_pi, eval_ki, eval_seed).returns.mean()
            logged = behaviour_value(judging)
            actions = replay(model, policy, judging)[0]
            n_actions = model.actions.shape[0]
            try:
                e = estimate("dr", prepare(policy.name, judging, actions, n_actions))
                verdict = "pass" if e.ci_low >= logged[1] else "fail"
                gate = f"{verdict} ({e.ci_low:.2f} vs {logged[1]:.2f})"
            except NoOverlap as exc:
                gate = f"refused: {str(exc)[:60]}..."
            lines.append(
                f"| {name} | {n} | {logged[0]:.2f} | {value:.2f} | {gate} | "
                f"{online_value:.2f} | {heuristic.returns.mean():.2f} |"
            )
            print(lines[-1], flush=True)
    print("\n".join(lines))


if __name__ == "__main__":
    main()

"""What the shipped plans' safety limits cost or gain in reward, measured in one run.

For every shipped plan that declares ``safety:``, each built-in policy is evaluated twice
on the same seed and sessions: with the plan's limits and with the ``safety:`` block
removed. Prints mean episode reward both ways, the difference, and how many sets the
shield changed. Usage: ``python benchmarks/safety_effect.py [--episodes N]``.
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

from physio_dsl.loader import load_plan
from physio_dsl.report.evaluation import evaluate_policy, plan_model

PLANS = Path(__file__).resolve().parent.parent / "plans"
POLICIES = ("fixed", "random", "heuristic", "oracle", "belief")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=500, help="sessions per cell")
    args = parser.parse_args()
    print("| plan | policy | reward with limits | without | difference | sets changed |")
    print("|---|---|---|---|---|---|")
    for path in sorted(PLANS.glob("*.yaml")):
        bundle = load_plan(path)
        plan = bundle.plan
        if plan.safety is None:
            continue
        free = dataclasses.replace(bundle, plan=plan.model_copy(update={"safety": None}))
        for name in POLICIES:
            seed, sd = plan.evaluate.seed, plan.evaluate.noise_sd
            with_limits = evaluate_policy(plan_model(bundle), name, args.episodes, seed, sd)
            without = evaluate_policy(plan_model(free), name, args.episodes, seed, sd)
            sets = args.episodes * len(with_limits.cells) * plan.n_sets
            diff = with_limits.mean_episode_reward - without.mean_episode_reward
            print(
                f"| {plan.name} | {name} | {with_limits.mean_episode_reward:.3f} | "
                f"{without.mean_episode_reward:.3f} | {diff:+.3f} | "
                f"{with_limits.shield_activations} of {sets} |"
            )


if __name__ == "__main__":
    main()

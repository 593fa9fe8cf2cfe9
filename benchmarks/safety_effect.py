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
    parser.add_argument(
        "--speed", action="store_true", help="also time the kernel with and without limits"
    )
    args = parser.parse_args()
    if args.speed:
        speed()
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


def speed() -> None:
    """Set-steps/s of the batch kernel (random policy, one thread, best of 3 CPU times) on
    the paper plan without limits and with early_mobility's limits, in this one run."""
    import time

    import numba

    from physio_dsl.sim.simulate import cell_indices, simulate_returns

    numba.set_num_threads(1)
    paper = load_plan(PLANS / "paper_uniform_10.yaml")
    limits = load_plan(PLANS / "early_mobility.yaml").plan.safety
    shielded = dataclasses.replace(paper, plan=paper.plan.model_copy(update={"safety": limits}))
    rates = {}
    for name, bundle in (("no limits", paper), ("early_mobility limits", shielded)):
        model = plan_model(bundle)
        pi, ki = cell_indices(model, 3000)
        simulate_returns(model, "random", pi[:10], ki[:10])  # compile
        best = min(
            _cpu(lambda m=model, p=pi, k=ki: simulate_returns(m, "random", p, k), time.process_time)
            for _ in range(3)
        )
        rates[name] = len(pi) * model.session.n_sets / best
        print(f"{name}: {rates[name] / 1e6:.1f} M set-steps/s")
    cost = 1 / rates["early_mobility limits"] - 1 / rates["no limits"]
    print(f"shield cost: {cost * 1e9:.0f} ns a set")


def _cpu(run, clock) -> float:  # type: ignore[no-untyped-def]
    start = clock()
    run()
    return clock() - start


if __name__ == "__main__":
    main()

"""What measuring the range of motion adds to a learned policy, under the assumed ROM model.

Trains the pair of ``policies/rom/`` (paper_q_sensing's state and learner, with and without
``last_rom_band``) on ``plans/rom/patients`` with the paper-like perception error, for several
training seeds, and evaluates each on ``plans/rom/paper_uniform_10_rom.yaml`` with the
same sessions (common random numbers): prints mean episode reward with and without ROM and
the paired difference per seed, with its standard error over the sessions. The benefit
follows from the assumed decline (docs/model.md, "Range of motion"), not from patient data.
Usage: ``python benchmarks/rom_effect.py [--seeds 0 1 2] [--episodes N] [--steps N]``.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import numpy as np

from physio_dsl.agents.artifacts import artifact_specs
from physio_dsl.agents.policies import resolve_policy
from physio_dsl.agents.training import train_policy
from physio_dsl.loader import load_plan
from physio_dsl.report.evaluation import plan_model
from physio_dsl.sim.simulate import cell_indices, simulate_policy

ROOT = Path(__file__).resolve().parent.parent
PLAN = ROOT / "plans" / "rom" / "paper_uniform_10_rom.yaml"
PAIR = ("paper_q_sensing_no_rom", "paper_q_sensing_rom")


def _returns(folder: Path, episodes: int, seed: int) -> np.ndarray:
    """Each evaluation session's return of the policy in ``folder`` on the ROM plan."""
    bundle = load_plan(PLAN)
    model = plan_model(bundle, *artifact_specs(folder))
    policy = resolve_policy(str(folder), model)
    pi, ki = cell_indices(model, episodes)
    ev = bundle.plan.evaluate
    return simulate_policy(model, policy, pi, ki, seed, ev.noise_sd).returns


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2], help="training seeds")
    parser.add_argument("--episodes", type=int, default=500, help="sessions per cell")
    parser.add_argument("--steps", type=int, default=None, help="training steps (the configs')")
    args = parser.parse_args()
    eval_seed = load_plan(PLAN).plan.evaluate.seed
    print("| training seed | without ROM | with last_rom_band | paired difference (s.e.) |")
    print("|---|---|---|---|")
    diffs = []
    with tempfile.TemporaryDirectory() as tmp:
        for seed in args.seeds:
            returns = []
            for name in PAIR:
                out = Path(tmp) / f"{name}-{seed}"
                config = ROOT / "policies" / "rom" / f"{name}.yaml"
                train_policy(config, steps=args.steps, seed=seed, out=out, progress=False)
                returns.append(_returns(out, args.episodes, eval_seed))
            d = returns[1] - returns[0]
            diffs.append(d.mean())
            se = d.std(ddof=1) / np.sqrt(d.size)
            print(
                f"| {seed} | {returns[0].mean():.3f} | {returns[1].mean():.3f} | "
                f"{d.mean():+.3f} ({se:.3f}) |"
            )
    if len(diffs) > 1:
        spread = np.std(diffs, ddof=1)
        print(f"\nmean difference over {len(diffs)} seeds: {np.mean(diffs):+.3f} (sd {spread:.3f})")


if __name__ == "__main__":
    main()

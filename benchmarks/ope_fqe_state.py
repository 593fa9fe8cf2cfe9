"""Why fitted Q evaluation is biased on the heuristic: the state it regresses on.

Logs come from the simulator under the heuristic exploring with epsilon (paper plan,
patient and daily pattern uniform per session); the candidate is the heuristic run
without its exploration. Fitted Q evaluation (``ope.estimators.fqe_table``, the shipped
regression, no refusal rule) is fitted on each repetition's sessions over the declared
state ``physio ope`` uses and over that state joined with what the simulator knows and
a log may not hold (the patient, the day's hidden pattern, the last count and
instruction), and compared with the heuristic's true value on the same sessions. Where
the joined state makes the bias vanish, the declared state is not Markov for the reward
(aliasing), and the regression itself is sound. Prints a Markdown table.

    python benchmarks/ope_fqe_state.py                        # eps 0.1, 10 x 500 sessions
    python benchmarks/ope_fqe_state.py --epsilon 0.3 --candidate paper_q
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from ope_accuracy import PLAN, true_returns  # noqa: E402


def _previous(values: np.ndarray) -> np.ndarray:
    """Each set's previous set's value (0 before the first)."""
    return np.concatenate([np.zeros((values.shape[0], 1), np.int64), values[:, :-1]], axis=1)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--epsilon", type=float, default=0.1, help="The behaviour's exploration.")
    parser.add_argument("--candidate", default="heuristic", help="The policy to estimate.")
    parser.add_argument("--reps", type=int, default=10, help="Repetitions (default 10).")
    parser.add_argument("--sessions", type=int, default=500, help="Sessions per repetition.")
    parser.add_argument("--seed", type=int, default=1, help="Seed of the logs.")
    args = parser.parse_args()

    from physio_dsl.compile.evaluation import plan_model
    from physio_dsl.loader import load_plan
    from physio_dsl.ope.estimators import fqe_table
    from physio_dsl.ope.evaluate import candidate
    from physio_dsl.ope.logs import sessions_from_simulation
    from physio_dsl.sim.simulate import simulate

    bundle = load_plan(PLAN)
    base = plan_model(bundle)
    n, pool = args.sessions, args.reps * args.sessions
    rng = np.random.default_rng(args.seed)
    pi = rng.integers(0, len(base.patient_ids), size=pool).astype(np.int64)
    ki = rng.integers(0, len(base.pattern_ids), size=pool).astype(np.int64)
    behaviour = dataclasses.replace(base, explore=args.epsilon)
    logs = sessions_from_simulation(simulate(behaviour, "heuristic", pi, ki, args.seed))
    c = candidate(bundle, logs, args.candidate, seed=args.seed)
    truth = true_returns(bundle, args.candidate, pi, ki, args.seed)
    count, instructed = _previous(logs.observed), _previous(logs.instructed)
    declared = logs.state
    states = {
        "the declared state (as shipped)": declared,
        "declared + the patient": declared * 10 + pi[:, None],
        "declared + the last count": declared * 100 + count,
        "declared + the last count and instruction": (declared * 100 + count) * 100 + instructed,
        "declared + the day's pattern (simulated only)": declared * 10 + ki[:, None],
        "the patient and the day's pattern alone (simulated only)": np.broadcast_to(
            (pi * 10 + ki)[:, None], declared.shape
        ),
    }
    print(
        f"epsilon {args.epsilon}, candidate {args.candidate}: true value {truth.mean():.2f}, "
        f"logged {logs.returns().mean():.2f} per session; {args.reps} x {n} sessions, "
        f"seed {args.seed}\n"
    )
    print("| fqe over | states | bias | RMSE | fitted | decisions in an unlogged cell |")
    print("|---|---|---|---|---|---|")
    n_sets = declared.shape[1]
    for label, state in states.items():
        codes, dense = np.unique(state, return_inverse=True)
        x = np.ascontiguousarray(dense.reshape(state.shape).astype(np.int64))
        errors, unlogged = [], []
        for r in range(args.reps):
            idx = np.arange(r * n, (r + 1) * n, dtype=np.int64)
            q = np.empty((n_sets, codes.shape[0], c.n_actions))
            v = np.empty((n, n_sets))
            missing = fqe_table(idx, c.reward, x, c.a, c.b, codes.shape[0], c.n_actions, q, v)
            if missing < 0:  # an action the candidate takes was never logged at a set
                continue
            unlogged.append(missing / (n * n_sets))
            errors.append(v[:, 0].mean() - truth[idx].mean())
        e = np.array(errors)
        if not e.size:
            print(f"| {label} | {codes.shape[0]} | - | - | 0/{args.reps} | - |")
            continue
        print(
            f"| {label} | {codes.shape[0]} | {e.mean():+.2f} | {np.sqrt((e**2).mean()):.2f} | "
            f"{e.size}/{args.reps} | {np.mean(unlogged):.1%} |"
        )


if __name__ == "__main__":
    main()

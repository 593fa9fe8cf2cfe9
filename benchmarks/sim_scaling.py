"""Set-steps per second by number of numba threads: project kernel and plain numba kernel.

Both run the random policy on the paper's session (``paper_uniform_10``, 3 patients x 6
patterns), measured in one run: every thread count's repeats are interleaved round by
round (best of ``--rounds``), so a slow spell on the machine touches all of them alike.
"""

from __future__ import annotations

import argparse
import os
import time
from collections.abc import Callable

import numba
import numpy as np

from physio_dsl.bench import plain_numba
from physio_dsl.bench.kernel import shipped_plan_path
from physio_dsl.compile import compile_model
from physio_dsl.loader import load_plan
from physio_dsl.sim.simulate import cell_indices, simulate_returns

EPISODES_PER_CELL = 10_000


def main() -> None:
    """Print each kernel's steps per second for 1..all threads, the ratios and scaling."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5, help="repeats per measurement")
    parser.add_argument("--episodes-per-cell", type=int, default=EPISODES_PER_CELL)
    args = parser.parse_args()
    bundle = load_plan(shipped_plan_path())
    model = compile_model(bundle.plan, bundle.patients, bundle.patterns, bundle.reward)
    n_sets = bundle.plan.n_sets
    pi, ki = cell_indices(model, args.episodes_per_cell)
    tolerance_of = {p.id: p.tolerance for p in bundle.patients}
    tolerance = [plain_numba.TOLERANCES.index(tolerance_of[p]) for p in model.patient_ids]
    pattern = [plain_numba.PATTERNS.index(k) for k in model.pattern_ids]
    pp = np.array(tolerance, dtype=np.int64)[pi]
    kk = np.array(pattern, dtype=np.int64)[ki]
    simulate_returns(model, "random", pi[:18], ki[:18])  # JIT warm-up (or cache load)
    plain_numba.simulate_returns(pp[:18], kk[:18], 0)

    runs: dict[str, Callable[[], np.ndarray]] = {
        "project": lambda: simulate_returns(model, "random", pi, ki, seed=1),
        "plain numba": lambda: plain_numba.simulate_returns(pp, kk, 1),
    }
    all_threads = numba.config.NUMBA_NUM_THREADS
    rates: dict[tuple[str, int], float] = {}
    for _ in range(args.rounds):
        for threads in range(1, all_threads + 1):
            numba.set_num_threads(threads)
            for name, run in runs.items():
                start = time.perf_counter()
                run()
                rate = pi.shape[0] * n_sets / (time.perf_counter() - start)
                rates[name, threads] = max(rates.get((name, threads), 0.0), rate)
    numba.set_num_threads(all_threads)
    for threads in range(1, all_threads + 1):
        plain = rates["plain numba", threads]
        print(
            f"{threads} thread(s): "
            + ", ".join(f"{name} {rates[name, threads]:,.0f}" for name in runs)
            + " set-steps/s; project/plain "
            + ", ".join(
                f"{rates[name, threads] / plain:.3f}" for name in runs if name != "plain numba"
            )
        )
    for name in runs:
        scaling = rates[name, all_threads] / rates[name, 1]
        print(f"{name} scaling {all_threads}/1 threads: {scaling:.2f}x")
    if hasattr(os, "getloadavg"):
        print(f"load average (1 min) at the end: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()

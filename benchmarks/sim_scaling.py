"""Set-steps per second by number of numba threads: project kernel and plain numba kernel.

Both run the random policy on the paper's session (``paper_uniform_10``, 3 patients x 6
patterns), measured in one run with interleaved best-of-three repeats per thread count.
"""

from __future__ import annotations

import time

import numba
import numpy as np

from physio_dsl.bench import plain_numba
from physio_dsl.bench.kernel import shipped_plan_path
from physio_dsl.compile import compile_model
from physio_dsl.loader import load_plan
from physio_dsl.sim.simulate import cell_indices, simulate_returns

EPISODES_PER_CELL = 10_000


def main() -> None:
    """Print both kernels' steps per second for 1..all threads, their ratio and scaling."""
    bundle = load_plan(shipped_plan_path())
    model = compile_model(bundle.plan, bundle.patients, bundle.patterns, bundle.reward)
    n_sets = bundle.plan.n_sets
    pi, ki = cell_indices(model, EPISODES_PER_CELL)
    tolerance_of = {p.id: p.tolerance for p in bundle.patients}
    tolerance = [plain_numba.TOLERANCES.index(tolerance_of[p]) for p in model.patient_ids]
    pattern = [plain_numba.PATTERNS.index(k) for k in model.pattern_ids]
    pp = np.array(tolerance, dtype=np.int64)[pi]
    kk = np.array(pattern, dtype=np.int64)[ki]
    simulate_returns(model, "random", pi[:18], ki[:18])  # JIT warm-up (or cache load)
    plain_numba.simulate_returns(pp[:18], kk[:18], 0)
    runs = {
        "project": lambda: simulate_returns(model, "random", pi, ki, seed=1),
        "plain numba": lambda: plain_numba.simulate_returns(pp, kk, 1),
    }
    rates: dict[str, dict[int, float]] = {name: {} for name in runs}
    all_threads = numba.config.NUMBA_NUM_THREADS
    for threads in range(1, all_threads + 1):
        numba.set_num_threads(threads)
        for _ in range(3):
            for name, run in runs.items():
                start = time.perf_counter()
                run()
                rate = pi.shape[0] * n_sets / (time.perf_counter() - start)
                rates[name][threads] = max(rates[name].get(threads, 0.0), rate)
        project, plain = rates["project"][threads], rates["plain numba"][threads]
        print(
            f"{threads} thread(s): project {project:,.0f}, plain numba {plain:,.0f} "
            f"set-steps/s, project/plain {project / plain:.2f}x"
        )
    for name, by_threads in rates.items():
        scaling = by_threads[all_threads] / by_threads[1]
        print(f"{name} scaling {all_threads}/1 threads: {scaling:.2f}x")


if __name__ == "__main__":
    main()

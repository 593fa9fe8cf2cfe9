"""Kernel set-steps per second by number of numba threads, measured in one run."""

from __future__ import annotations

import time

import numba
import numpy as np
from physio_dsl.bench.kernel.kernel import shipped_plan_path

from physio_dsl.compile import compile_model
from physio_dsl.loader import load_plan
from physio_dsl.sim.simulate import simulate_returns


def main() -> None:
    """Print steps per second for 1..all threads and the scaling ratio."""
    bundle = load_plan(shipped_plan_path())
    model = compile_model(bundle.plan, bundle.patients, bundle.patterns, bundle.reward)
    n = 200_000
    patients = np.arange(n) % len(model.patient_ids)
    patterns = (np.arange(n) // len(model.patient_ids)) % len(model.pattern_ids)
    simulate_returns(model, "random", patients[:18], patterns[:18])
    rates = {}
    for threads in range(1, numba.config.NUMBA_NUM_THREADS + 1):
        numba.set_num_threads(threads)
        best = 0.0
        for _ in range(3):
            start = time.perf_counter()
            simulate_returns(model, "random", patients, patterns, seed=1)
            best = max(best, n * model.session.n_sets / (time.perf_counter() - start))
        rates[threads] = best
        print(f"{threads} thread(s): {best:,.0f} set-steps/s")
    print(f"scaling {max(rates)}/1 threads: {rates[max(rates)] / rates[1]:.2f}x")


if __name__ == "__main__":
    main()

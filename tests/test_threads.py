"""Splitting a batch over threads changes no number (every episode seeds itself)."""

from __future__ import annotations

import numba
import numpy as np

from physio_dsl.sim.simulate import cell_indices, simulate, simulate_returns


def test_returns_and_records_are_identical_on_one_and_two_threads(jit):
    pi, ki = cell_indices(jit, 120)  # 2,160 episodes: enough for two chunks
    before = numba.get_num_threads()
    try:
        runs = []
        for threads in (1, min(2, numba.config.NUMBA_NUM_THREADS)):
            numba.set_num_threads(threads)
            returns = simulate_returns(jit, "random", pi, ki, seed=4)
            full = simulate(jit, "heuristic", pi, ki, seed=4)
            runs.append((returns, full.returns, full.pe, full.state, full.reported))
    finally:
        numba.set_num_threads(before)
    for a, b in zip(runs[0], runs[1]):
        assert np.array_equal(a, b, equal_nan=True)
    # The rewards-only path and the full records agree on every episode's total.
    random_full = simulate(jit, "random", pi, ki, seed=4)
    assert np.array_equal(random_full.returns, runs[0][0])


def test_each_thread_after_the_first_gets_its_own_arrays(jit):
    from physio_dsl.compile.arrays import NO_HYPOTHESES
    from physio_dsl.sim.kernel_inputs import NO_TABLE, kernel_model, own_copy

    inputs = (kernel_model(jit), 3, NO_TABLE, NO_HYPOTHESES)
    copied = own_copy(inputs)

    def leaves(x, path=()):
        if isinstance(x, tuple):
            yield path, type(x)  # the same named tuples around the arrays
            for i, part in enumerate(x):
                yield from leaves(part, (*path, i))
        else:
            yield path, x

    pairs = list(zip(leaves(inputs), leaves(copied), strict=True))
    arrays = [(a, b) for (pa, a), (pb, b) in pairs if isinstance(a, np.ndarray)]
    assert len(arrays) > 40  # the model's arrays, the Q-table and the hypotheses
    for (pa, a), (pb, b) in pairs:
        assert pa == pb and type(a) is type(b)
        if isinstance(a, np.ndarray):
            assert a.dtype == b.dtype and np.array_equal(a, b, equal_nan=True)
            assert not np.shares_memory(a, b)
        else:
            assert a == b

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


def test_the_threads_scratch_rows_share_no_cache_line(jit):
    from physio_dsl.sim.simulate import _scratch_rows

    rows = _scratch_rows(jit, 3)
    for field in range(len(rows[0])):
        spans = []
        for row in rows:
            column = row[field]
            assert column.shape[0] == 1 and column.flags["C_CONTIGUOUS"]
            start = column.__array_interface__["data"][0]
            spans.append((start, start + column.nbytes))
        # Unused memory of the same log on both sides of every row: a cache line pair.
        whole = column.base if column.base is not None else column
        first = whole.__array_interface__["data"][0]
        spans.sort()
        assert spans[0][0] - first >= 128 and first + whole.nbytes - spans[-1][1] >= 128
        for (_, end), (start, _) in zip(spans, spans[1:]):
            assert start - end >= 128

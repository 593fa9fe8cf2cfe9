"""numba's inliner, with one copy of a callee's IR per call site, inlines as numba's own."""

from __future__ import annotations

import numpy as np
from numba import njit
from numba.core import inline_closurecall

from physio_dsl.kernels import inline_copy


def test_the_one_copy_inliner_is_installed_for_the_locked_numba():
    # A numba whose inline_ir differs from the one the rewrites were written for leaves
    # numba's own (slow, correct) copy: this fails so that the rewrite is looked at again.
    assert inline_copy.APPLIED
    assert getattr(inline_closurecall.InlineWorker.inline_ir, "_one_copy", False)
    assert inline_copy.apply()  # a second call changes nothing


@njit(inline="always")
def _clip(x, lo, hi):
    if x < lo:
        return lo
    if x > hi:
        return hi
    return x


@njit(inline="always")
def _scaled_sum(values, k):
    total = 0.0
    for i in range(values.shape[0]):
        total += _clip(values[i] * k, -1.0, 1.0)
    return total


@njit
def _twice_nested(values):
    # Two sites of a callee that inlines another, with loops and branches in each.
    return _scaled_sum(values, 0.5) - _scaled_sum(values, 2.0)


def test_nested_inlined_calls_compute_what_python_does():
    values = np.array([-3.0, -0.4, 0.0, 0.3, 0.7, 2.5])
    # By hand: clip(v / 2) sums to -1 - 0.2 + 0 + 0.15 + 0.35 + 1 = 0.3; clip(2 v) to
    # -1 - 0.8 + 0 + 0.6 + 1 + 1 = 0.8.
    assert np.isclose(_twice_nested(values), 0.3 - 0.8)

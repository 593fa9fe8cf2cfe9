"""The belief hypotheses of a cohort: every way its declared patterns can shape a day.

A hypothesis is one pattern with one value per knot (the grid midpoints of a range-valued
knot, one value for a fixed one) and, for a drop pattern, one drop set. The prior is
uniform over patterns (as sessions draw them), then uniform over each pattern's drop sets
and grid points. The kernels turn a hypothesis into its per-set mean baselines with the
model's own multiplier (``physio_dsl.kernels.belief_math.hypothesis_means``), so the curve
formula has one home. Used by the belief policy and the ``belief_capacity`` state feature.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from ..errors import PhysioError
from .arrays import CohortArrays, HypothesisArrays
from .tables import DROP

__all__ = ["MAX_HYPOTHESES", "enumerate_hypotheses"]

MAX_HYPOTHESES = 200_000


def _grid(low: float, high: float, n: int) -> list[float]:
    if high <= low:
        return [low]
    return [low + (high - low) * (i + 0.5) / n for i in range(n)]


def enumerate_hypotheses(cohort: CohortArrays, knot_grid: int) -> HypothesisArrays:
    """Every (pattern, knot values, drop set) of the cohort, with its prior."""
    n_patterns = int(cohort.pattern_kind.shape[0])
    width = int(cohort.knot_set.shape[1])
    patterns: list[int] = []
    rows: list[list[float]] = []
    drops: list[int] = []
    priors: list[float] = []
    for k in range(n_patterns):
        n = int(cohort.n_knots[k])
        grids = [
            _grid(float(cohort.knot_low[k, j]), float(cohort.knot_high[k, j]), knot_grid)
            for j in range(n)
        ]
        is_drop = int(cohort.pattern_kind[k]) == DROP
        drop_sets = (
            list(range(int(cohort.drop_low[k]), int(cohort.drop_high[k]) + 1)) if is_drop else [0]
        )
        # Counted before the product is built: per-set ranges would make it astronomical.
        count = len(drop_sets) * math.prod(len(g) for g in grids)
        if len(patterns) + count > MAX_HYPOTHESES:
            raise PhysioError(
                f"the cohort's patterns give more than {MAX_HYPOTHESES} belief hypotheses "
                f"(pattern {k + 1} alone gives {count}); use fewer range-valued knots or a "
                "smaller knot_grid"
            )
        combos = list(itertools.product(drop_sets, *grids))
        for drop_at, *values in combos:
            patterns.append(k)
            rows.append(list(values) + [0.0] * (width - len(values)))
            drops.append(int(drop_at))
            priors.append(1.0 / (n_patterns * len(combos)))
    return HypothesisArrays(
        pattern=np.array(patterns, dtype=np.int64),
        values=np.array(rows, dtype=np.float64).reshape(len(rows), width),
        drop_at=np.array(drops, dtype=np.int64),
        log_prior=np.log(np.array(priors, dtype=np.float64)),
    )

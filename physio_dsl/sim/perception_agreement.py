"""Agreement of a declared exertion-score error with the truth, in the paper's measures.

The paper scored its GPT-4 interpreter against an expert's Borg labels: 94% within +-1,
48% exact, and 0.58 higher on average (3.64 against 3.06). :func:`pe_agreement` computes
the same three figures for a declared :class:`~physio_dsl.schema.PerceptionSpec` by
drawing reported scores for whole-number true scores through the very kernel function the
simulator uses, so a declared error can be checked against the paper's figures.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..compile import compile_perception
from ..kernels.rng import STREAM_PERCEPTION, stream_state
from ..kernels.sensing import report_pe
from ..schema import PerceptionSpec

__all__ = ["PAPER_AGREEMENT", "Agreement", "pe_agreement"]


@dataclass(frozen=True)
class Agreement:
    """How reported scores compare with true ones (understood answers only)."""

    exact: float  # share reported exactly
    within_one: float  # share within +-1 Borg point
    mean_difference: float  # mean of reported - true
    understood: float  # share of answers that gave a score
    n: int  # answers drawn


# The paper's GPT-4 interpreter against the expert (section "Exercise Perception").
PAPER_AGREEMENT = Agreement(
    exact=0.48, within_one=0.94, mean_difference=3.64 - 3.06, understood=1.0, n=0
)


def pe_agreement(
    spec: PerceptionSpec | None,
    labels: Sequence[float] = (1, 2, 3, 4, 5, 6, 7, 8),
    draws_per_label: int = 20_000,
    seed: int = 0,
) -> Agreement:
    """Agreement figures of ``spec``'s exertion-score error over ``labels`` (true scores).

    The default labels are whole Borg scores far enough from the top of the scale that
    clipping to 0-10 hides none of a positive bias (the paper's expert averaged 3.06).
    """
    p = compile_perception(spec)
    diffs: list[float] = []
    n = 0
    for i, label in enumerate(labels):
        rng = np.uint64(stream_state(np.uint64(seed), np.uint64(i), np.uint64(STREAM_PERCEPTION)))
        for _ in range(draws_per_label):
            rng, heard = report_pe(
                rng, float(label), True, p.pe_bias, p.pe_sd, p.pe_round, p.unrecognised_rate
            )
            rng = np.uint64(rng)
            n += 1
            if heard == heard:
                diffs.append(float(heard) - float(label))
    d = np.asarray(diffs)
    if d.size == 0:
        return Agreement(float("nan"), float("nan"), float("nan"), 0.0, n)
    return Agreement(
        exact=float(np.mean(np.abs(d) < 1e-9)),
        within_one=float(np.mean(np.abs(d) <= 1.0 + 1e-9)),
        mean_difference=float(d.mean()),
        understood=d.size / n,
        n=n,
    )

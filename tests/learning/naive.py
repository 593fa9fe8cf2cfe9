"""Brute-force references the tests check against: Eq. 2 by hand, baselines by search.

The Q-learning twin is :mod:`physio_dsl.twins.qlearning`; these two stay here because they
are the tests' own arithmetic, independent of every module of the package.
"""

from __future__ import annotations


def eq2_reward(achieved: int, baseline: int, pe: float) -> float:
    """The paper's Eq. 2 written out by hand (w1 0.8, w2 0.2, banded alpha, clip [-1, 1])."""
    if pe < 2.0:
        alpha = 2.0
    elif pe <= 8.0:
        alpha = 3.0
    else:
        alpha = 2.0
    total = 0.8 * (achieved / max(baseline, 1)) ** 2 + 0.2 * (1.0 - (pe - 3.0) ** 2 / alpha)
    return min(max(total, -1.0), 1.0)


def naive_interval(
    instructed: int, achieved: int, asked: bool, pe: float, profile: dict, jmax: int
) -> list[int]:
    """Every baseline in 0..jmax consistent with an observation, by brute force."""
    out = []
    for j in range(jmax + 1):
        ach = 1 if j < 1 else (j if instructed >= j else instructed)
        if ach != achieved:
            continue
        if asked:
            d = instructed - j
            sat = profile["saturation"]
            if d == 0:
                score = profile["optimal"]
            elif d > 0:
                score = (
                    10.0
                    if d >= sat
                    else profile["over1"] + (10.0 - profile["over1"]) * (d - 1) / (sat - 1)
                )
            else:
                score = (
                    0.0
                    if -d >= sat
                    else profile["under1"] - profile["under1"] * (-d - 1) / (sat - 1)
                )
            if abs(score - pe) > 1e-9:
                continue
        out.append(j)
    return out

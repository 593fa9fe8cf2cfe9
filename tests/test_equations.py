"""The paper's equations, computed by hand, against the numba model functions."""

from __future__ import annotations

import numpy as np
import pytest

from physio_dsl.compile import compile_reward
from physio_dsl.compile.codegen import load_kernels, reward_program
from physio_dsl.kernels.buffers import SetFacts
from physio_dsl.kernels.model import Anchors, achieved_reps, instructed_reps, pe_score
from physio_dsl.schema import paper_reward

# Paper Table I anchors: (under 1 rep, over 1 rep)
HIGH, AVERAGE, LOW = (1.3, 4.4), (1.8, 5.5), (2.4, 6.0)


def pe(instructed, baseline, anchors):
    under, over = anchors
    return pe_score(instructed, baseline, Anchors(under, over, 5.0, 3.0, 0.0, 10.0))


@pytest.mark.parametrize(
    "instructed, baseline, achieved",
    [(6, 6, 6), (8, 6, 6), (4, 6, 4), (1, 9, 1), (5, 0, 1), (3, 0, 1), (12, 12, 12)],
)
def test_eq1_achieved_reps(instructed, baseline, achieved):
    assert achieved_reps(instructed, baseline) == achieved


@pytest.mark.parametrize(
    "goal, action, reps",
    [
        (10, 0.0, 10),
        (10, 0.1, 11),
        (10, -0.7, 3),
        (10, 0.7, 17),
        (7, 0.5, 11),  # 10.5 up
        (5, -0.3, 4),  # 3.5 rounds up although 5 * 0.7 is 3.4999... in binary
        (5, 0.1, 6),  # 5.5 up
        (1, -0.7, 1),
        (2, -0.7, 1),  # never fewer than 1
        (9, 0.3, 12),  # 11.7
    ],
)
def test_instructed_reps_round_half_up(goal, action, reps):
    assert instructed_reps(goal, action) == reps


def test_pe_is_three_at_the_baseline_for_every_profile():
    for anchors in (HIGH, AVERAGE, LOW):
        assert pe(7, 7, anchors) == 3.0


@pytest.mark.parametrize(
    "anchors, diff, expected",
    [
        (HIGH, 1, 4.4),
        (HIGH, 2, 4.4 + 5.6 / 4),
        (HIGH, 3, 4.4 + 5.6 / 2),
        (HIGH, 4, 8.6),
        (HIGH, 5, 10.0),
        (HIGH, 9, 10.0),
        (AVERAGE, 1, 5.5),
        (AVERAGE, 3, 7.75),
        (LOW, 1, 6.0),
        (LOW, 3, 8.0),
        (LOW, 4, 9.0),
        (HIGH, -1, 1.3),
        (HIGH, -3, 0.65),
        (AVERAGE, -2, 1.35),
        (LOW, -4, 0.6),
        (LOW, -5, 0.0),
        (LOW, -8, 0.0),
    ],
)
def test_pe_mapping_scales_linearly_to_the_extremes(anchors, diff, expected):
    assert pe(10 + diff, 10, anchors) == pytest.approx(expected, abs=1e-12)


def reward(achieved, baseline, pe_value):
    """The paper reward through the code generated for it."""
    spec = paper_reward()
    kernels = load_kernels(reward_program(spec).source)
    terms = np.zeros((1, 2))
    facts = SetFacts(achieved, baseline, achieved, 10, pe_value, 0.0, 1, 18, 3.0)
    total = kernels.reward_terms(compile_reward(spec), facts, terms, 0)
    return total, terms[0]


@pytest.mark.parametrize(
    "achieved, baseline, pe_value, expected",
    [
        (7, 7, 3.0, 1.0),  # optimal: 0.8 * 1 + 0.2 * 1
        (5, 7, 1.8, 0.8 * (5 / 7) ** 2 + 0.2 * (1 - 1.2**2 / 2)),  # PE < 2: alpha 2
        (5, 7, 2.4, 0.8 * (5 / 7) ** 2 + 0.2 * (1 - 0.6**2 / 3)),  # 2 <= PE < 3: alpha 3
        (7, 7, 5.8, 0.8 + 0.2 * (1 - 2.8**2 / 3)),  # 3 <= PE <= 8: alpha 3
        (7, 7, 8.0, 0.8 + 0.2 * (1 - 25 / 3)),  # PE = 8 is still alpha 3
        (7, 7, 8.6, 0.8 + 0.2 * (1 - 5.6**2 / 2)),  # PE > 8: alpha 2
        (7, 7, 10.0, 0.8 + 0.2 * (1 - 49 / 2)),  # -3.9 -> clipped to -1
        (1, 0, 10.0, -1.0),  # baseline below 1 counts as 1 in the ratio
    ],
)
def test_eq2_reward_with_banded_alpha_and_clip(achieved, baseline, pe_value, expected):
    total, _ = reward(achieved, baseline, pe_value)
    assert total == pytest.approx(max(-1.0, min(1.0, expected)), abs=1e-12)


def test_reward_terms_are_logged_unweighted():
    total, terms = reward(5, 10, 5.5)
    assert terms[0] == pytest.approx(0.25)
    assert terms[1] == pytest.approx(1 - 2.5**2 / 3)
    assert total == pytest.approx(0.8 * 0.25 + 0.2 * (1 - 2.5**2 / 3))

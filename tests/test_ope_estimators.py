"""The off-policy estimators against values computed by hand on tiny logs."""

from __future__ import annotations

import numpy as np
import pytest

from physio_dsl.ope import estimators

# Four logged sessions of two sets, two actions, two states. The candidate always takes
# action 0 (b), so its probability of a logged action is 1 where a == 0, else 0.
X = np.array([[0, 0], [0, 1], [0, 0], [0, 1]])
A = np.array([[0, 0], [1, 0], [0, 1], [0, 0]])
R = np.array([[1.0, 0.5], [0.0, 1.0], [1.0, 0.0], [0.0, 0.0]])
MU = np.array([[0.5, 0.5], [0.5, 0.5], [0.5, 0.5], [0.8, 0.8]])
B = np.zeros((4, 2), dtype=np.int64)
RATIO = (A == B) / MU
ALL = np.arange(4)


def _scratch():
    return np.empty((2, 2, 2)), np.empty((4, 2))


def test_weighted_importance_sampling_by_hand():
    # Set 1: weights (2, 0, 2, 1.25), sum 5.25, weighted rewards 2 + 2 = 4: 4 / 5.25.
    # Set 2: weights (4, 0, 0, 1.5625), sum 5.5625, weighted rewards 4 x 0.5 = 2.
    value, ess = estimators.wis(ALL, R, RATIO)
    assert value == pytest.approx(4 / 5.25 + 2 / 5.5625)
    # Kish sizes: 5.25^2 / 9.5625 at set 1, 5.5625^2 / 18.44140625 at set 2 (the least).
    assert ess == pytest.approx(5.5625**2 / 18.44140625)


def test_fitted_q_evaluation_by_hand():
    # Set 2: Q(state 0, action 0) = 0.5 (session 1), Q(state 1, action 0) = (1 + 0) / 2.
    # Every session's value before set 2 under action 0 is 0.5. Set 1: the sessions that
    # took action 0 in state 0 have 1 + 0.5, 1 + 0.5, 0 + 0.5: Q = 3.5 / 3.
    q, v = _scratch()
    assert estimators.fqe_table(ALL, R, X, A, B, 2, 2, q, v) == 0
    assert v[:, 0].mean() == pytest.approx(3.5 / 3)
    assert q[1, 1, 0] == pytest.approx(0.5) and q[0, 0, 1] == pytest.approx(0.5)


def test_doubly_robust_by_hand():
    q, v = _scratch()
    assert estimators.fqe_table(ALL, R, X, A, B, 2, 2, q, v) == 0
    value, ess = estimators.dr(ALL, R, RATIO, X, A, q, v)
    # Set 1: the fitted value 3.5/3, plus the weights (2, 0, 2, 1.25)/5.25 times the
    # surprises (1 - 3.5/3, ., 1 - 3.5/3, 0 - 3.5/3). Set 2: the fitted 0.5 under the set 1
    # weights, plus the weights (4, 0, 0, 1.5625)/5.5625 times (0.5 - 0.5, ., ., 0 - 0.5).
    fitted = 3.5 / 3
    first = fitted + (2 * (1 - fitted) * 2 + 1.25 * (0 - fitted)) / 5.25
    second = 0.5 + (1.5625 * (0 - 0.5)) / 5.5625
    assert value == pytest.approx(first + second)
    assert ess == pytest.approx(5.5625**2 / 18.44140625)


def test_no_overlap_gives_no_estimate():
    # A candidate that always takes action 1: no session takes it at both sets.
    other = np.ones((4, 2), dtype=np.int64)
    ratio = (other == A) / MU
    assert np.isnan(estimators.wis(ALL, R, ratio)[0])
    # Action 1 was logged at both sets, but never in state 1 at set 2: backed off (counted).
    q, v = _scratch()
    assert estimators.fqe_table(ALL, R, X, A, other, 2, 2, q, v) == 2
    # An action never logged at a set at all: no estimate (-1).
    three = np.full((4, 2), 2, dtype=np.int64)
    q3, v3 = np.empty((2, 2, 3)), np.empty((4, 2))
    assert estimators.fqe_table(ALL, R, X, A, three, 2, 3, q3, v3) == -1


def test_a_resample_with_repeats_counts_each_copy():
    # Session 1 twice and session 4 once: set 1 weights (2, 2, 1.25) on rewards (1, 1, 0).
    idx = np.array([0, 0, 3])
    value, _ = estimators.wis(idx, R, RATIO)
    assert value == pytest.approx(4 / 5.25 + (4 * 0.5 * 2) / (8 + 1.5625))


def test_the_pessimistic_table_by_hand():
    from physio_dsl.ope.offline import NEVER, pessimistic_q

    x = np.array([[0, 1], [0, 1], [0, 2]])
    a = np.array([[0, 0], [0, 1], [1, 0]])
    r = np.array([[1.0, 1.0], [1.0, 0.0], [0.0, 1.0]])
    q, visits = pessimistic_q(x, a, r, 3, 2, 0.5)
    # Last sets: each pair seen once, its reward less 0.5. First set: (0, 0) seen twice,
    # 1 + the best of state 1 (0.5), less 0.5 / sqrt(2); (0, 1) once, 0 + 0.5 less 0.5.
    assert q[1, 0] == pytest.approx(0.5) and q[1, 1] == pytest.approx(-0.5)
    assert q[2, 0] == pytest.approx(0.5) and q[2, 1] == NEVER
    assert q[0, 0] == pytest.approx(1.5 - 0.5 / np.sqrt(2))
    assert q[0, 1] == pytest.approx(0.0)
    assert visits[0, 0] == 2 and visits.sum() == 6


def test_dr_corrects_thin_cells_where_its_weights_hold():
    # Eight sessions of two sets, behaviour probability 0.5 everywhere; the candidate
    # always takes action 0. Sessions 7 and 8 took action 1 and reached state 1, where
    # action 0 was never logged: 2 of its 16 decisions (12.5%) lack a fitted cell, so fqe
    # is refused; sessions 1-6 follow it through both sets (weights 4 each: ESS 6), so dr
    # is estimated, and refused once 6 is below the threshold asked for.
    from physio_dsl.ope.evaluate import Candidate, NoOverlap, estimate

    a = np.array([[0, 0]] * 6 + [[1, 1]] * 2)
    c = Candidate(
        name="zero",
        reward=np.array([[1.0, 0.5]] * 6 + [[0.0, 0.0]] * 2),
        ratio=(a == 0) / 0.5,
        x=np.array([[0, 0]] * 6 + [[0, 1]] * 2),
        a=a,
        b=np.zeros((8, 2), dtype=np.int64),
        n_states=2,
        n_actions=2,
        has_propensity=True,
    )
    with pytest.raises(NoOverlap, match="only 87.5% of zero's decisions"):
        estimate("fqe", c)
    # Set 1: the fitted value 1 + 0.5 plus the followers' mean surprise 1 - 1.5; set 2:
    # the fitted 0.5 under their weights, surprise 0. In all 1.5, the followers' return.
    assert estimate("dr", c).estimate == pytest.approx(1.5)
    with pytest.raises(NoOverlap, match="effective sample size is 6.0 sessions"):
        estimate("dr", c, min_ess=7.0)


def test_on_the_logged_actions_every_estimator_is_the_mean_logged_return():
    # A candidate that takes every logged action: each fitted cell's mean, carried back
    # set by set, averages to the mean return, whatever the states (an off-by-one in the
    # sets, the last set's target or the backup would break it); the weights are all 1.
    rng = np.random.default_rng(7)
    n, n_sets, n_states, n_actions = 300, 6, 4, 3
    x = rng.integers(0, n_states, size=(n, n_sets))
    a = rng.integers(0, n_actions, size=(n, n_sets))
    r = rng.normal(size=(n, n_sets))
    ratio = np.ones((n, n_sets))
    idx = np.arange(n)
    q, v = np.empty((n_sets, n_states, n_actions)), np.empty((n, n_sets))
    assert estimators.fqe_table(idx, r, x, a, a, n_states, n_actions, q, v) == 0
    assert v[:, 0].mean() == pytest.approx(r.sum(axis=1).mean(), abs=1e-12)
    assert estimators.wis(idx, r, ratio)[0] == pytest.approx(r.sum(axis=1).mean(), abs=1e-12)
    assert estimators.dr(idx, r, ratio, x, a, q, v)[0] == pytest.approx(
        r.sum(axis=1).mean(), abs=1e-12
    )

"""The belief policy: its likelihood pieces against brute force, and what it infers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from physio_dsl.agents.belief import BeliefPolicy
from physio_dsl.agents.policies import resolve_policy
from physio_dsl.compile.hypotheses import enumerate_hypotheses
from physio_dsl.compile.training import build_problem
from physio_dsl.kernels.belief_math import baseline_cdf, consistent_interval, hypothesis_means
from physio_dsl.kernels.model import Anchors
from physio_dsl.report.evaluation import evaluate_policy
from physio_dsl.schema.policy import KNOT_GRID
from physio_dsl.sim.session import SessionCore

from .conftest import DATA
from .naive import naive_interval

PROFILE = {"under1": 2.4, "over1": 6.0, "saturation": 5.0, "optimal": 3.0}


@pytest.mark.parametrize("instructed", [1, 4, 7, 10, 13])
def test_consistent_interval_matches_brute_force(instructed) -> None:
    rng = np.random.default_rng(instructed)
    for _ in range(60):
        baseline = int(rng.integers(0, 20))
        achieved = 1 if baseline < 1 else min(instructed, baseline)
        asked = bool(rng.integers(2))
        d = instructed - baseline
        if d == 0:
            pe = 3.0
        elif d > 0:
            pe = 10.0 if d >= 5 else 6.0 + 4.0 * (d - 1) / 4
        else:
            pe = 0.0 if -d >= 5 else 2.4 - 2.4 * (-d - 1) / 4
        lo, hi = consistent_interval(
            instructed, achieved, asked, pe, 30, Anchors(2.4, 6.0, 5.0, 3.0, 0.0, 10.0)
        )
        brute = naive_interval(instructed, achieved, asked, pe, PROFILE, 30)
        assert list(range(lo, hi + 1)) == brute
        assert baseline in brute


def test_baseline_probabilities_match_rounded_gaussian() -> None:
    """P(round_half_up(mu + sd z) = j), floored at 0, by Monte Carlo."""
    mu, sd = 7.3, 0.8
    z = np.random.default_rng(0).standard_normal(400_000)
    draws = np.maximum(0, np.floor(mu + sd * z + 0.5))
    for j in range(4, 11):
        p = baseline_cdf(j + 0.5, mu, sd) - baseline_cdf(j - 0.5, mu, sd)
        assert p == pytest.approx(np.mean(draws == j), abs=3e-3)
    assert baseline_cdf(7.5, 7.0, 0.0) == 1.0 and baseline_cdf(6.5, 7.0, 0.0) == 0.0
    assert baseline_cdf(7.5, 7.3, 1.0) == pytest.approx(0.5 * math.erfc(-0.2 / math.sqrt(2)))


def test_hypotheses_cover_drop_sets_and_prior_is_uniform_per_pattern(paper) -> None:
    hyp = enumerate_hypotheses(paper.model.cohort, KNOT_GRID)
    k_drop = paper.model.pattern_ids.index("drastic_decline")
    assert int((hyp.pattern == k_drop).sum()) == 12  # drop at 4..15
    prior = np.exp(hyp.log_prior)
    per_pattern = np.bincount(hyp.pattern, weights=prior)
    np.testing.assert_allclose(per_pattern, 1.0 / 6.0)


def test_range_knots_are_discretised() -> None:
    from physio_dsl.schema import PerformancePattern

    pattern = PerformancePattern.model_validate(
        {
            "kind": "pattern",
            "id": "wobbly",
            "curve": {"kind": "constant", "value": {"low": 0.8, "high": 1.0}},
        }
    )
    problem = build_problem(None)
    from physio_dsl.compile import compile_model

    model = compile_model(problem.plan.plan, problem.patients, [pattern], problem.reward)
    hyp = enumerate_hypotheses(model.cohort, knot_grid=4)
    mu = np.empty((hyp.pattern.shape[0], model.session.n_sets))
    hypothesis_means(model.cohort, model.session.goal, hyp, mu)
    np.testing.assert_allclose(mu[:, 0], [8.25, 8.75, 9.25, 9.75])


def test_identifies_the_pattern_after_one_uncensored_set() -> None:
    """Noise-free: a set at 12 of 10 instructed reps is flat_120; the next is instructed 12."""
    problem = build_problem(
        DATA / "tiny_q.yaml", patterns=[DATA / "patterns"], patients=[DATA / "patients"]
    )
    model = problem.model
    policy = BeliefPolicy(model)
    k = model.pattern_ids.index("flat_70")
    core = SessionCore(model, 0, k, seed=0, episode=0)
    assert policy.pattern_posterior(core) == pytest.approx({"flat_120": 0.5, "flat_70": 0.5})
    core.step(int(np.flatnonzero(np.isclose(model.actions, 0.0))[0]))  # 10 reps: did 7
    post = policy.pattern_posterior(core)
    assert post["flat_70"] == pytest.approx(1.0)
    assert model.actions[policy.act(core)] == pytest.approx(-0.3)


def test_a_courses_capacity_scale_is_part_of_what_it_expects() -> None:
    """Noise-free, capacity 0.9 (a course's day): flat_70's baseline is round(7 x 0.9) = 6.
    Knowing the scale, 6 of 10 reps is flat_70 for certain and the next set asks 6 (-40%);
    expecting 7 and 12, the count would fit no pattern."""
    problem = build_problem(
        DATA / "tiny_q.yaml", patterns=[DATA / "patterns"], patients=[DATA / "patients"]
    )
    model = problem.model
    policy = BeliefPolicy(model)
    k = model.pattern_ids.index("flat_70")
    core = SessionCore(model, 0, k, seed=0, episode=0, capacity=0.9)
    assert core.noise_sd == 0.0
    core.step(int(np.flatnonzero(np.isclose(model.actions, 0.0))[0]))
    assert core.outcomes[-1].achieved_reps == 6
    assert policy.pattern_posterior(core)["flat_70"] == pytest.approx(1.0)
    assert model.actions[policy.act(core)] == pytest.approx(-0.4)


def test_belief_beats_heuristic_and_approaches_oracle(paper) -> None:
    belief = evaluate_policy(paper.model, resolve_policy("belief", paper.model), 60, seed=1)
    heuristic = evaluate_policy(paper.model, "heuristic", 60, seed=1)
    oracle = evaluate_policy(paper.model, "oracle", 60, seed=1)
    assert belief.path == "kernel"  # the batch kernel plans (test_belief_kernel.py)
    assert heuristic.mean_episode_reward + 0.5 < belief.mean_episode_reward
    assert belief.mean_episode_reward >= 14.6
    assert belief.mean_episode_reward < oracle.mean_episode_reward


def test_belief_is_a_builtin_name() -> None:
    from physio_dsl.schema.plan import BUILTIN_POLICIES

    assert "belief" in BUILTIN_POLICIES

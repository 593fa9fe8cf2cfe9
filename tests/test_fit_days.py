"""fit/days.py: a patient's parameters with each session's day latent (summed over curves).

The hand computation imports nothing of the fit: the baseline's probabilities are written
with ``math.erf``. The recovery tests simulate exploring logs of one known patient.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from physio_dsl.compile.evaluation import plan_model
from physio_dsl.fit.days import (
    day_columns,
    day_posterior,
    day_step,
    fit_days,
    plan_days,
    refit_days,
)
from physio_dsl.fit.mle import GroupParams
from physio_dsl.fit.pipeline import DEFAULT_ANCHORS
from physio_dsl.fit.reading import Session, SetRow
from physio_dsl.loader import load_plan
from physio_dsl.ope.logs import sessions_from_simulation
from physio_dsl.ope.model import fit_sessions
from physio_dsl.sim.simulate import simulate

from .conftest import PLANS

pytest.importorskip("scipy")

PLAN = PLANS / "paper_uniform_10.yaml"
MID = GroupParams(2.0, 6.5, 1.0, 0.5)  # where ope's fit starts: mid-range anchors


def phi(x: float) -> float:
    return 0.5 * (1.0 + math.erf(x / math.sqrt(2.0)))


def test_a_sessions_likelihood_is_the_prior_weighted_sum_over_its_possible_days():
    # Two sets, no PE heard, two day curves: at goal (10, 10) with prior 0.25, or at 60%
    # (6, 6) with prior 0.75. Set 1: 10 instructed, 10 counted (the baseline was 10 or
    # more: censored at the instruction); set 2: 8 instructed, 7 counted (baseline 7).
    sd = 0.8
    session = Session("k", "f", [SetRow(1, 10, 10, 10, None), SetRow(2, 10, 8, 7, None)])
    means = np.array([[10.0, 10.0], [6.0, 6.0]])
    prior = np.array([0.25, 0.75])
    dc = day_columns([session], means, np.log(prior), DEFAULT_ANCHORS)

    def day(mu: float) -> float:
        at_least_10 = 1.0 - phi((9.5 - mu) / sd)
        exactly_7 = phi((7.5 - mu) / sd) - phi((6.5 - mu) / sd)
        return at_least_10 * exactly_7

    joint = prior * np.array([day(10.0), day(6.0)])
    posterior, loglik = day_posterior(dc, GroupParams(1.0, 5.0, 1.0, sd))
    assert loglik[0] == pytest.approx(math.log(joint.sum()), rel=1e-9)
    assert posterior[0] == pytest.approx(joint / joint.sum(), rel=1e-9)


@pytest.fixture(scope="module")
def exploring():
    """600 sessions of the declared low performer (anchors 2.4 / 6.0, baseline noise 0.5)
    under the heuristic exploring with epsilon 0.1, every day of the plan drawn uniformly."""
    bundle = load_plan(PLAN)
    low = next(p for p in bundle.patients if p.id == "low_performer")
    assert low.noise_sd == 0.5
    model = plan_model(bundle, patients=[low])
    rng = np.random.default_rng(8)
    pi = np.zeros(600, dtype=np.int64)
    ki = rng.integers(0, len(model.pattern_ids), size=600).astype(np.int64)
    logs = sessions_from_simulation(
        simulate(dataclasses.replace(model, explore=0.1), "heuristic", pi, ki, 8)
    )
    means, log_prior = plan_days(plan_model(bundle))
    return day_columns(fit_sessions(bundle, logs), means, log_prior, DEFAULT_ANCHORS)


def test_the_baseline_noise_is_recovered_from_exploring_logs(exploring):
    # Fitting each session's most likely day first and the noise around it reads 0.57 on
    # these logs (0.52-0.65 on the benchmark's, docs/ope.md); with the day latent it is the
    # truth within its sampling error (about 0.01 on 600 sessions).
    found = fit_days(exploring, np.ones(exploring.n_sessions), DEFAULT_ANCHORS, MID)
    assert found.params.noise_sd == pytest.approx(0.5, abs=0.03)
    assert found.params.under_1rep == pytest.approx(2.4, abs=0.05)
    assert found.params.over_1rep == pytest.approx(6.0, abs=0.05)
    # Each session's posterior is a distribution over the plan's 17 day curves.
    assert found.posterior.shape == (600, 17)
    assert found.posterior.sum(axis=1) == pytest.approx(np.ones(600))


def test_a_refit_is_one_em_step_that_lands_where_em_converges(exploring):
    ones = np.ones(exploring.n_sessions)
    full = fit_days(exploring, ones, DEFAULT_ANCHORS, MID)
    step = day_step(exploring, full.posterior)
    rng = np.random.default_rng(2)
    for _ in range(3):
        w = rng.multinomial(600, np.full(600, 1 / 600)).astype(float)
        one = refit_days(step, w, DEFAULT_ANCHORS, full.params)
        converged = fit_days(exploring, w, DEFAULT_ANCHORS, full.params, full.posterior)
        assert one.noise_sd == pytest.approx(converged.params.noise_sd, abs=0.002)
        assert one.over_1rep == pytest.approx(converged.params.over_1rep, abs=0.01)
        assert one.noise_sd != full.params.noise_sd  # a resample does move it
    # On the logs' own weights the step changes nothing: the fit is a fixed point.
    same = refit_days(step, ones, DEFAULT_ANCHORS, full.params)
    assert same.noise_sd == pytest.approx(full.params.noise_sd, abs=1e-3)

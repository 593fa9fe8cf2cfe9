"""The belief policy in the batch kernel: the same sessions as stepping it set by set.

The stepped path rebuilds the posterior from scratch before every set (``belief_values``
through :class:`SessionCore`); the batch kernel keeps it set by set. Both must give the
same decisions and so the same per-set records, bit for bit.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from physio_dsl.agents.belief import BeliefPolicy
from physio_dsl.compile.evaluation import plan_model
from physio_dsl.errors import PhysioError
from physio_dsl.loader import load_plan
from physio_dsl.loader.shipped import content_root
from physio_dsl.sim.session import SessionCore
from physio_dsl.sim.simulate import cell_indices, simulate, simulate_policy

PLANS = content_root() / "plans"


class SteppedBelief:
    """The belief policy asked set by set from Python (what the TUI and the robot do)."""

    name = "belief"
    kernel_name = None
    q_table = None

    def __init__(self, inner: BeliefPolicy) -> None:
        self.inner = inner

    def act(self, core: SessionCore) -> int:
        return self.inner.act(core)


def _same(a, b) -> None:
    for name, x, y in zip(type(a.log)._fields, a.log, b.log, strict=True):
        assert np.array_equal(x, y, equal_nan=True), name
    assert np.array_equal(a.returns, b.returns)


@pytest.mark.parametrize(
    "plan",
    [
        "paper_uniform_10.yaml",  # no limits, perfect perception
        # Each compiles its own kernel module (a minute on a loaded machine).
        pytest.param("strengthening.yaml", marks=pytest.mark.slow),  # safety limits
        pytest.param(  # rep misses and extra counts, PE bias, spread and rounding
            "perception/paper_uniform_10_pessimistic_sensing.yaml", marks=pytest.mark.slow
        ),
    ],
)
def test_batch_kernel_plays_the_stepped_belief_sessions(plan: str) -> None:
    model = plan_model(load_plan(Path(PLANS / plan)))
    pi, ki = cell_indices(model, 1)
    policy = BeliefPolicy(model)
    batch = simulate_policy(model, policy, pi, ki, seed=11, noise_sd=0.5)
    stepped = simulate_policy(model, SteppedBelief(BeliefPolicy(model)), pi, ki, 11, 0.5)
    _same(batch, stepped)
    # It plans: not the heuristic's sessions.
    heuristic = simulate(model, "heuristic", pi, ki, seed=11, noise_sd=0.5)
    assert not np.array_equal(batch.log.instructed, heuristic.log.instructed)


def test_a_course_day_capacity_reaches_the_planner() -> None:
    model = plan_model(load_plan(Path(PLANS / "paper_uniform_10.yaml")))
    pi, ki = cell_indices(model, 1)
    capacity = np.linspace(0.7, 1.2, pi.shape[0])
    policy = BeliefPolicy(model)
    batch = simulate_policy(model, policy, pi, ki, 3, None, 40, capacity)
    stepped = simulate_policy(
        model, SteppedBelief(BeliefPolicy(model)), pi, ki, 3, None, 40, capacity
    )
    _same(batch, stepped)


def test_the_belief_code_needs_its_hypotheses() -> None:
    model = plan_model(load_plan(Path(PLANS / "paper_uniform_10.yaml")))
    pi, ki = cell_indices(model, 1)
    with pytest.raises(PhysioError, match="needs its hypotheses"):
        simulate(model, "belief", pi, ki)

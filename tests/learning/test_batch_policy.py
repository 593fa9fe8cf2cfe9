"""Policies that act on a batch of states: played set by set in batch, the stepped sessions.

``simulate_policy`` plays a policy with ``act_states`` (a neural network) through the
kernels' set-synchronous path (``batch_begin``, ``batch_states``, ``batch_play``); a policy
with only ``act`` is stepped through one :class:`SessionCore` per session. For the same
seeds both must give the same actions and per-set records, bit for bit.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from physio_dsl.compile.evaluation import plan_model
from physio_dsl.errors import PhysioError
from physio_dsl.loader import load_plan
from physio_dsl.loader.shipped import content_root
from physio_dsl.sim.session import SessionCore
from physio_dsl.sim.simulate import cell_indices, evaluation_path, simulate_policy

PLANS = content_root() / "plans"


class StateRule:
    """A made-up policy of the state code alone, given a whole batch of states at once."""

    name = "state_rule"
    kernel_name = None
    q_table = None

    def __init__(self, n_actions: int) -> None:
        self.n_actions = n_actions
        self.calls: list[int] = []  # batch size of every call

    def act_states(self, states: np.ndarray) -> np.ndarray:
        self.calls.append(int(states.shape[0]))
        return (states * 7 + 3) % self.n_actions


class Stepped:
    """Any batch policy asked one session at a time, from its SessionCore."""

    kernel_name = None
    q_table = None

    def __init__(self, inner) -> None:
        self.inner = inner
        self.name = inner.name

    def act(self, core: SessionCore) -> int:
        return int(self.inner.act_states(np.array([core.state()], dtype=np.int64))[0])


def _same(a, b) -> None:
    for name, x, y in zip(type(a.log)._fields, a.log, b.log, strict=True):
        assert np.array_equal(x, y, equal_nan=True), name
    assert np.array_equal(a.returns, b.returns)


@pytest.mark.parametrize(
    "plan",
    [
        "paper_uniform_10.yaml",
        # Each compiles its own kernel module (a minute on a loaded machine).
        pytest.param("strengthening.yaml", marks=pytest.mark.slow),  # safety limits, pain
        pytest.param(  # rep misses and extra counts, PE bias, spread and rounding
            "perception/paper_uniform_10_pessimistic_sensing.yaml", marks=pytest.mark.slow
        ),
    ],
)
def test_batch_path_plays_the_stepped_sessions(plan: str) -> None:
    model = plan_model(load_plan(Path(PLANS / plan)))
    pi, ki = cell_indices(model, 2)
    policy = StateRule(int(model.actions.shape[0]))
    batch = simulate_policy(model, policy, pi, ki, seed=9, episode_offset=5)
    stepped = simulate_policy(model, Stepped(StateRule(policy.n_actions)), pi, ki, 9, None, 5)
    _same(batch, stepped)
    # One call per set, each on the whole batch; and the rule really varies its actions.
    assert policy.calls == [pi.shape[0]] * model.session.n_sets
    assert len(np.unique(batch.log.action)) > 3
    assert evaluation_path(policy) == "batch"
    assert evaluation_path(Stepped(policy)) == "stepped"


def test_batch_path_with_capacity_and_noise(paper_model) -> None:
    pi, ki = cell_indices(paper_model, 2)
    n = pi.shape[0]
    capacity = np.linspace(0.7, 1.2, n)
    carried = np.where(np.arange(n) % 2 == 0, np.nan, 4.0)
    policy = StateRule(int(paper_model.actions.shape[0]))
    batch = simulate_policy(paper_model, policy, pi, ki, 2, 0.9, 11, capacity, carried)
    stepped = simulate_policy(paper_model, Stepped(policy), pi, ki, 2, 0.9, 11, capacity, carried)
    _same(batch, stepped)


def test_batch_path_refuses_actions_out_of_range(paper_model) -> None:
    class Wild(StateRule):
        def act_states(self, states: np.ndarray) -> np.ndarray:
            return np.full(states.shape[0], self.n_actions)

    pi, ki = cell_indices(paper_model, 1)
    with pytest.raises(PhysioError, match="outside 0..14"):
        simulate_policy(paper_model, Wild(15), pi, ki)


@pytest.mark.slow
def test_ppo_batch_actions_equal_stepped(paper) -> None:
    from stable_baselines3 import PPO

    from physio_dsl.agents.ppo import PPOPolicy
    from physio_dsl.env.vector import make_vec_env

    env = make_vec_env(paper, 1, seed=0, observation="one_hot")
    agent = PPO("MlpPolicy", env, seed=3, device="cpu", verbose=0)
    policy = PPOPolicy("untrained", agent, paper.model, "one_hot")
    pi, ki = cell_indices(paper.model, 3)
    batch = simulate_policy(paper.model, policy, pi, ki, seed=4)
    # Stepped, every set of every session asks the network itself (a forward pass of one
    # row), not the table of actions the batch path reads.
    stepped = simulate_policy(paper.model, SteppedNetwork(policy), pi, ki, seed=4)
    _same(batch, stepped)
    assert len(np.unique(batch.log.action)) > 1  # the network's choices differ by state
    assert evaluation_path(policy) == "batch"


class SteppedNetwork(Stepped):
    """A PPO policy's network asked one stepped session at a time (one forward pass each)."""

    def act(self, core: SessionCore) -> int:
        return int(self.inner.network_actions(np.array([core.state()], dtype=np.int64))[0])


@pytest.mark.slow
def test_ppo_table_is_the_network_in_every_state(paper, monkeypatch) -> None:
    from stable_baselines3 import PPO

    import physio_dsl.agents.ppo as ppo
    from physio_dsl.env.vector import make_vec_env

    env = make_vec_env(paper, 1, seed=0, observation="one_hot")
    agent = PPO("MlpPolicy", env, seed=5, device="cpu", verbose=0)
    policy = ppo.PPOPolicy("untrained", agent, paper.model, "one_hot")
    every = np.arange(paper.model.state.n_states, dtype=np.int64)
    # The network's own choice in each state, by SB3 on one observation at a time.
    one_by_one = [
        int(agent.predict(policy._obs(every[i : i + 1]), deterministic=True)[0][0]) for i in every
    ]
    rng = np.random.default_rng(1)
    states = rng.integers(0, every.size, 5000)
    assert policy.act_states(states).tolist() == [one_by_one[s] for s in states]
    assert policy.act_states(every).tolist() == one_by_one
    assert len(set(one_by_one)) > 1
    # A state space larger than the table's limit: one forward pass per call instead.
    monkeypatch.setattr(ppo, "TABLE_STATES", 10)
    big = ppo.PPOPolicy("untrained", agent, paper.model, "one_hot")
    calls: list[int] = []
    forward = big.network_actions

    def counted(codes: np.ndarray) -> np.ndarray:
        calls.append(int(codes.shape[0]))
        return forward(codes)

    monkeypatch.setattr(big, "network_actions", counted)
    assert big.act_states(states).tolist() == [one_by_one[s] for s in states]
    assert calls == [states.size]

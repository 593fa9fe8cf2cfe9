"""Tabular Q-learning: against a pure-Python twin, a known answer, determinism and speed."""

from __future__ import annotations

import numpy as np
import pytest

from physio_dsl.agents.qlearning import train_q_learning
from physio_dsl.compile.training import build_problem
from physio_dsl.kernels.schedules import epsilon_at, step_size
from physio_dsl.schema import PolicyConfig
from physio_dsl.schema.policy import QLearningSettings
from physio_dsl.sim.simulate import cell_indices, simulate_returns
from physio_dsl.twins.model import state_code
from physio_dsl.twins.qlearning import q_learning

from .naive import eq2_reward


def test_epsilon_decays_linearly_then_stays() -> None:
    assert epsilon_at(0, 1.0, 0.1, 100.0) == 1.0
    assert epsilon_at(50, 1.0, 0.1, 100.0) == pytest.approx(0.55)
    assert epsilon_at(100, 1.0, 0.1, 100.0) == pytest.approx(0.1)
    assert epsilon_at(10_000, 1.0, 0.1, 100.0) == pytest.approx(0.1)


def test_step_size_constant_or_floored_inverse_visits() -> None:
    assert step_size(0.3, 7, 0.0) == 0.3
    assert step_size(-1.0, 4, 0.0) == 0.25
    assert step_size(-1.0, 1000, 0.05) == 0.05


@pytest.mark.parametrize(
    ("lr", "floor", "gamma"), [(None, 0.0, 0.9), (None, 0.05, 0.5), (0.2, 0.0, 0.95)]
)
def test_kernel_matches_python_twin(paper, lr, floor, gamma) -> None:
    settings = QLearningSettings(
        steps=3000,
        gamma=gamma,
        learning_rate="inverse_visits" if lr is None else lr,
        min_learning_rate=floor,
        epsilon={"start": 1.0, "end": 0.1, "decay_fraction": 0.6},
    )
    fast = train_q_learning(paper.model, settings, seed=11)
    slow = q_learning(
        paper.plan.plan,
        paper.patients,
        paper.patterns,
        paper.reward,
        steps=3000,
        gamma=gamma,
        learning_rate=lr,
        min_learning_rate=floor,
        eps_start=1.0,
        eps_end=0.1,
        decay_fraction=0.6,
        seed=11,
        state=paper.config.state,
        actions=paper.config.actions,
        noise_sd=paper.config.train.noise_sd,
    )
    assert np.count_nonzero(fast.q_table) > 500
    np.testing.assert_allclose(fast.q_table, slow, rtol=0, atol=1e-12)


def _tiny_first_set_rewards(actions) -> list[float]:
    """Eq. 2 of each action on the tiny plan's first set (goal 10, baseline always 7)."""
    expected = []
    for a in actions:
        ins = max(1, int(np.floor(10 * (1 + a) + 0.5 + 1e-9)))
        ach = 7 if ins >= 7 else ins
        d = ins - 7
        if d == 0:
            pe = 3.0
        elif d > 0:
            pe = 10.0 if d >= 5 else 5.5 + 4.5 * (d - 1) / 4
        else:
            pe = 0.0 if -d >= 5 else 1.8 - 1.8 * (-d - 1) / 4
        expected.append(eq2_reward(ach, 7, pe))
    return expected


def test_known_answer_tiny_plan(tiny) -> None:
    """gamma 0 and noise 0: Q of the first state is exactly each action's Eq. 2 reward."""
    model = tiny.model
    result = train_q_learning(model, tiny.config.algorithm, seed=3)
    q0 = result.q_table[int(result.visits[:, 0].argmax())]  # the one first-set state
    expected = _tiny_first_set_rewards(model.actions)
    np.testing.assert_allclose(q0, expected, atol=1e-12)
    best = int(np.argmax(expected))
    assert model.actions[best] == pytest.approx(-0.3)
    pi, ki = cell_indices(model, 10)
    returns = simulate_returns(model, "table", pi, ki, q_table=result.q_table)
    np.testing.assert_allclose(returns, 2.0)  # both sets at 7 reps: reward 1 each


def test_twin_alone_knows_the_answer_on_the_tiny_plan(tiny) -> None:
    """The twin checked without the kernel: the same known answer from its own table."""
    cfg, algo = tiny.config, tiny.config.algorithm
    q = q_learning(
        tiny.plan.plan,
        tiny.patients,
        tiny.patterns,
        tiny.reward,
        steps=algo.steps,
        gamma=algo.gamma,
        learning_rate=None,
        min_learning_rate=algo.min_learning_rate,
        eps_start=algo.epsilon.start,
        eps_end=algo.epsilon.end,
        decay_fraction=algo.epsilon.decay_fraction,
        seed=3,
        state=cfg.state,
        actions=cfg.actions,
        noise_sd=cfg.train.noise_sd,
    )
    assert (len(q), len(q[0])) == (tiny.model.state.n_states, tiny.model.actions.shape[0])
    tolerance = tiny.patients[0].tolerance
    first = state_code(cfg.state, tiny.plan.plan, 0, tolerance, [0, 0], [0, 0], None)
    expected = _tiny_first_set_rewards(tiny.model.actions)
    np.testing.assert_allclose(q[first], expected, atol=1e-12)


def test_same_seed_same_table_other_seed_differs(paper) -> None:
    settings = QLearningSettings(steps=200_000)
    a = train_q_learning(paper.model, settings, seed=5)
    b = train_q_learning(paper.model, settings, seed=5)
    c = train_q_learning(paper.model, settings, seed=6)
    assert np.array_equal(a.q_table, b.q_table)
    assert np.array_equal(a.episode_returns, b.episode_returns)
    assert not np.array_equal(a.q_table, c.q_table)


def test_one_million_steps_well_under_a_second(paper) -> None:
    result = train_q_learning(paper.model, QLearningSettings(), seed=0)
    assert result.steps == 1_000_000
    assert result.seconds < 1.0
    assert result.episode_returns.size == 1_000_000 // 18


def test_paper_q_learns_far_better_than_fixed(paper, repo) -> None:
    problem = build_problem(repo / "policies" / "paper_q.yaml")
    result = train_q_learning(problem.model, problem.config.algorithm, seed=0)
    pi, ki = cell_indices(problem.model, 200)
    learned = simulate_returns(problem.model, "table", pi, ki, q_table=result.q_table).mean()
    fixed = simulate_returns(problem.model, "fixed", pi, ki).mean()
    assert learned > 12.5
    assert learned > fixed + 5.0


def test_richer_state_beats_paper_state(repo) -> None:
    """The documented claim of docs/learning.md: rich_q beats paper_q by at least 1.0."""
    scores = {}
    for name in ("paper_q", "rich_q"):
        problem = build_problem(repo / "policies" / f"{name}.yaml")
        result = train_q_learning(problem.model, problem.config.algorithm, seed=0)
        pi, ki = cell_indices(problem.model, 500)
        scores[name] = simulate_returns(
            problem.model, "table", pi, ki, q_table=result.q_table
        ).mean()
    assert scores["rich_q"] >= scores["paper_q"] + 1.0


def test_q_table_shape_follows_declared_state() -> None:
    cfg = PolicyConfig.model_validate(
        {
            "kind": "policy",
            "name": "x",
            "state": {"features": [{"kind": "set"}, {"kind": "last_capped"}]},
            "actions": {"values": [-0.2, 0.0, 0.2]},
        }
    )
    problem = build_problem(cfg)
    result = train_q_learning(problem.model, QLearningSettings(), seed=0, steps=500)
    assert result.q_table.shape == (36, 3)

"""Learned policies train with the safety shield on: the gymnasium env (PPO's) and the
Q-learning kernel both play sets through the shielded step."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from physio_dsl.agents.qlearning import QLearningSettings, train_q_learning
from physio_dsl.compile import NO_SAFETY
from physio_dsl.compile.training import build_problem
from physio_dsl.env.session_env import PhysioSessionEnv
from physio_dsl.sim.simulate import cell_indices, simulate

ROOT = Path(__file__).resolve().parents[2]
PLAN = ROOT / "plans" / "early_mobility.yaml"  # min_reps 2, max_reps 10, +25% at most


def test_the_env_instructs_within_the_limits_whatever_the_agent_asks():
    env = PhysioSessionEnv(plan=PLAN)
    rng = np.random.default_rng(0)
    shielded = 0
    for episode in range(30):
        env.reset(seed=episode)
        done = False
        while not done:
            # Adversarial: mostly the largest adjustment (+70%), sometimes the smallest.
            action = env.n_actions - 1 if rng.random() < 0.8 else 0
            _, _, done, _, info = env.step(action)
            if info["instructed_reps"] > 0:
                assert 2 <= info["instructed_reps"] <= 10, info
            shielded += info["shield"] is not None
            assert info["requested_reps"] >= info["instructed_reps"] or info["shield"]
    assert shielded > 100  # the limits did bind


def test_q_learning_trains_on_shielded_sets():
    problem = build_problem(None, plan=PLAN)
    model = problem.model
    result = train_q_learning(model, QLearningSettings(steps=200_000), seed=0)
    # The learned table, played by the kernel, never leaves the limits either.
    pi, ki = cell_indices(model, 50)
    sim = simulate(model, "table", pi, ki, seed=1, q_table=result.q_table)
    played = sim.instructed[sim.instructed > 0]
    assert played.min() >= 2 and played.max() <= 10
    # Training itself is shielded: without the limits the same seed learns another table.
    free = dataclasses.replace(model, safety=NO_SAFETY)
    unshielded = train_q_learning(free, QLearningSettings(steps=200_000), seed=0)
    assert not np.array_equal(result.q_table, unshielded.q_table)

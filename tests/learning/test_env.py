"""The gymnasium environment: checkers, registration, determinism, same model as the kernel."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import physio_dsl.env
from physio_dsl.env import ENV_ID, PhysioSessionEnv, make_vec_env
from physio_dsl.sim.simulate import simulate

from .conftest import DATA


def test_make_with_no_arguments_gives_the_paper_setup() -> None:
    env = gym.make(ENV_ID)
    assert env.observation_space == gym.spaces.Discrete(648)
    assert env.action_space == gym.spaces.Discrete(15)
    assert env.unwrapped.model.pattern_ids[0] == "struggling_day"
    env.close()


@pytest.mark.parametrize("observation", ["discrete", "one_hot", "scaled"])
def test_both_env_checkers_pass(observation) -> None:
    env = gym.make(ENV_ID, observation=observation, render_mode="ansi")
    # The checkers report many problems as warnings, not errors: none may be raised.
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
        sb3_check_env(PhysioSessionEnv(problem=env.unwrapped.problem, observation=observation))
    assert [str(w.message) for w in caught] == []


def test_observation_widths() -> None:
    assert PhysioSessionEnv(observation="one_hot").observation_space.shape == (18 + 3 + 12,)
    assert PhysioSessionEnv(observation="scaled").observation_space.shape == (3,)


def test_ppo_config_picks_its_observation(repo) -> None:
    env = PhysioSessionEnv(policy_config=repo / "policies" / "paper_ppo.yaml")
    assert env.observation_space.shape == (33,)


def _rollout(env, seed, n_episodes=3):
    trace = []
    obs, info = env.reset(seed=seed)
    for _ in range(n_episodes):
        done = False
        trace.append((info["patient"], info["pattern"], info["episode"]))
        while not done:
            obs, reward, done, truncated, info = env.step(int(obs) % 15 if np.isscalar(obs) else 7)
            trace.append(reward)
        obs, info = env.reset()
    return trace


def test_same_seed_same_rollout_other_seed_differs() -> None:
    env = PhysioSessionEnv()
    assert _rollout(env, 4) == _rollout(env, 4)
    assert _rollout(env, 4) != _rollout(env, 5)


def test_resets_draw_every_cell_uniformly() -> None:
    env = PhysioSessionEnv()
    env.reset(seed=0)
    counts = np.zeros((3, 6))
    for _ in range(1800):
        env.reset()
        counts[env.core.patient, env.core.pattern] += 1
    # 100 expected per cell; a chi-square of 17 d.o.f. above 40.8 has p < 0.001.
    chi2 = ((counts - 100.0) ** 2 / 100.0).sum()
    assert counts.min() > 0 and chi2 < 40.8


def test_steps_reproduce_the_batch_kernel(paper) -> None:
    """Same (patient, pattern, episode) and actions: the env's rewards are the kernel's."""
    env = PhysioSessionEnv(problem=paper)
    for p, k, episode in [(0, 1, 17), (2, 5, 3)]:
        env.reset(seed=0, options={"patient": p, "pattern": k, "episode": episode})
        sim = simulate(
            paper.model, "heuristic", np.array([p]), np.array([k]), seed=0, episode_offset=episode
        )
        rewards = []
        for s in range(18):
            _, r, terminated, truncated, info = env.step(int(sim.action[0, s]))
            rewards.append(r)
            assert info["baseline_reps"] == sim.baseline[0, s]
            assert terminated == (s == 17) and not truncated
        np.testing.assert_array_equal(rewards, sim.reward[0])


def test_render_ansi_and_episode_end() -> None:
    env = PhysioSessionEnv(render_mode="ansi")
    env.reset(seed=1)
    assert "session of 18 sets" in env.render()
    total, done, n = 0.0, False, 0
    while not done:
        _, r, done, _, _ = env.step(7)
        total += r
        n += 1
    assert n == 18
    text = env.render()
    assert text.startswith("set 18/18") and f"total {total:.3f}" in text
    with pytest.raises(physio_dsl.errors.PhysioError):
        env.step(7)


def test_kwargs_select_plan_and_cohort() -> None:
    env = gym.make(
        ENV_ID,
        plan=DATA / "tiny_plan.yaml",
        patients=[DATA / "patients"],
        patterns=[DATA / "patterns" / "flat_120.yaml"],
    )
    obs, info = env.reset(seed=0)
    assert info["pattern"] == "flat_120" and info["patient"] == "steady"
    _, _, done, _, step_info = env.step(7)
    assert step_info["baseline_reps"] == 12 and not done
    env.close()


def test_vectorised_env_for_ppo(paper) -> None:
    vec = make_vec_env(paper, n_envs=3, seed=2, observation="one_hot")
    obs = vec.reset()
    assert obs.shape == (3, 33)
    obs, rewards, dones, infos = vec.step(np.array([7, 7, 7]))
    assert rewards.shape == (3,) and not dones.any()
    vec.close()


def test_observations_decode_to_the_cores_features(paper) -> None:
    """The encoder's mixed-radix decoding agrees with SessionCore's own feature codes."""
    from physio_dsl.env.observation import ObservationEncoder
    from physio_dsl.sim.session import SessionCore

    enc = ObservationEncoder(paper.model, "one_hot")
    scaled = ObservationEncoder(paper.model, "scaled")
    core = SessionCore(paper.model, 1, 4, seed=0, episode=9)
    while not core.done:
        expected = list(core.features().values())
        code = core.state()
        assert enc.features(np.array([code]))[0].tolist() == expected
        hot = enc.encode(code)
        assert hot.sum() == 3 and np.flatnonzero(hot).tolist() == [
            expected[0],
            18 + expected[1],
            21 + expected[2],
        ]
        np.testing.assert_allclose(scaled.encode(code), np.array(expected) / [17, 2, 11])
        core.step(9)


def test_every_policy_kind_meets_the_protocol(paper) -> None:
    from physio_dsl.agents.belief import BeliefPolicy
    from physio_dsl.agents.policies import Policy
    from physio_dsl.agents.tabular import TablePolicy

    table = TablePolicy("t", np.zeros((648, 15)))
    assert isinstance(table, Policy) and isinstance(BeliefPolicy(paper.model), Policy)

"""KernelVecEnv: N sessions stepped by the batch kernels, the N single environments' sessions.

The reference is SB3's own DummyVecEnv over Monitor-wrapped PhysioSessionEnv (each a
SessionCore stepped from Python), seeded the same way: every observation, reward, done
flag, terminal observation and episode record must match.
"""

from __future__ import annotations

import numpy as np
import pytest

from physio_dsl.env.batch_env import KernelVecEnv
from physio_dsl.env.vector import make_vec_env


def _rollout(vec, actions: np.ndarray):
    out = [vec.reset().copy()]
    for a in actions:
        obs, rewards, dones, infos = vec.step(a)
        finished = [
            (info["terminal_observation"].tolist(), info["episode"]["r"], info["episode"]["l"])
            if done
            else None
            for done, info in zip(dones, infos, strict=True)
        ]
        out.append((obs.copy(), rewards.copy(), dones.copy(), finished))
    return out


@pytest.mark.parametrize("observation", ["one_hot", "scaled"])
def test_kernel_vec_env_plays_the_single_envs_sessions(paper, observation) -> None:
    n_envs, n_sets = 3, int(paper.model.session.n_sets)
    rng = np.random.default_rng(5)
    actions = rng.integers(0, 15, size=(2 * n_sets + 4, n_envs))  # two sessions and a bit
    reference = make_vec_env(paper, n_envs, seed=2, observation=observation)
    batch = KernelVecEnv(paper, n_envs, seed=2, observation=observation)
    expected = _rollout(reference, actions)
    got = _rollout(batch, actions)
    np.testing.assert_array_equal(got[0], expected[0])
    for (o1, r1, d1, f1), (o2, r2, d2, f2) in zip(got[1:], expected[1:], strict=True):
        np.testing.assert_array_equal(o1, o2)
        np.testing.assert_array_equal(r1, r2)
        assert r1.dtype == r2.dtype
        np.testing.assert_array_equal(d1, d2)
        assert f1 == f2
    assert batch.reset_infos == [
        {k: v for k, v in info.items() if k in ("patient", "tolerance", "pattern", "episode")}
        for info in reference.reset_infos
    ]
    assert sum(d.sum() for _, _, d, _ in got[1:]) == 2 * n_envs  # sessions ended together


def test_kernel_vec_env_passes_sb3_checks(paper) -> None:
    from stable_baselines3.common.vec_env import VecCheckNan

    vec = VecCheckNan(KernelVecEnv(paper, 4, 0, "one_hot"), raise_exception=True)
    obs = vec.reset()
    assert obs.shape == (4, 33) and obs.dtype == np.float32
    assert all(vec.observation_space.contains(o) for o in obs)
    for _ in range(2 * int(paper.model.session.n_sets)):
        chosen = np.array([vec.action_space.sample() for _ in range(4)])
        obs, rewards, dones, infos = vec.step(chosen)
        assert all(vec.observation_space.contains(o) for o in obs)
        assert rewards.dtype == np.float32 and np.all(np.abs(rewards) <= 1.0)
    with pytest.raises(ValueError, match="one action in 0..14"):
        vec.step(np.array([0, 1, 2, 15]))


@pytest.mark.slow
def test_sb3_evaluation_reads_the_same_episodes_on_either_env(paper) -> None:
    import warnings

    from stable_baselines3 import PPO
    from stable_baselines3.common.evaluation import evaluate_policy

    agent = PPO("MlpPolicy", KernelVecEnv(paper, 1, 0, "one_hot"), seed=2, device="cpu")
    reference = evaluate_policy(
        agent,
        make_vec_env(paper, 1, seed=4, observation="one_hot"),
        12,
        return_episode_rewards=True,
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no "not wrapped with a Monitor wrapper" warning
        kernel = evaluate_policy(
            agent, KernelVecEnv(paper, 1, 4, "one_hot"), 12, return_episode_rewards=True
        )
    assert kernel == reference
    assert len(set(reference[0])) > 1  # twelve different sessions


@pytest.mark.slow
def test_ppo_learns_the_same_network_on_either_env(paper) -> None:
    from stable_baselines3 import PPO

    def train(env):
        agent = PPO("MlpPolicy", env, n_steps=64, batch_size=32, n_epochs=2, seed=7, device="cpu")
        agent.learn(total_timesteps=256)
        return agent.policy.state_dict()

    a = train(make_vec_env(paper, 2, seed=7, observation="one_hot"))
    b = train(KernelVecEnv(paper, 2, seed=7, observation="one_hot"))
    assert all(np.array_equal(a[k].numpy(), b[k].numpy()) for k in a)


@pytest.mark.slow
def test_bench_figures_of_policy_paths_and_ppo_training() -> None:
    from physio_dsl.bench.policy_paths import bench_policy_paths, bench_ppo_training

    paths = bench_policy_paths(stepped_sessions=1, batch_sessions=2)
    assert set(paths) == {
        "belief_stepped_sets_per_s",
        "belief_kernel_sets_per_s",
        "ppo_stepped_sets_per_s",
        "ppo_batch_sets_per_s",
    }
    assert all(v > 0 for v in paths.values())
    training = bench_ppo_training(n_envs=4, steps=1024)
    assert training["n_envs"] == 4 and training["ppo_trivial_4_envs_steps_per_s"] > 0
    assert training["kernel_n_over_ceiling"] == pytest.approx(
        training["ppo_kernel_4_envs_steps_per_s"] / training["ppo_trivial_4_envs_steps_per_s"]
    )

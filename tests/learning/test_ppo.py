"""PPO through SB3: a short training run, its artifact, determinism (slow tests)."""

from __future__ import annotations

import numpy as np
import pytest

from physio_dsl.agents.artifacts import load_policy, read_meta
from physio_dsl.agents.training import train_policy
from physio_dsl.errors import PhysioError
from physio_dsl.report.evaluation import evaluate_policy

from .conftest import DATA

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def ppo_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("ppo") / "tiny_ppo"
    outcome = train_policy(DATA / "tiny_ppo.yaml", out=out, progress=False, log=lambda m: None)
    return outcome


def _actions(policy, model):
    from physio_dsl.sim.session import SessionCore

    cores = [SessionCore(model, 0, 0, seed=0, episode=e) for e in range(4)]
    return policy.act_batch(cores)


def test_artifact_round_trip_and_eval(ppo_run) -> None:
    meta = read_meta(ppo_run.path)
    assert meta["algorithm"] == "ppo" and meta["observation"] == "one_hot"
    assert (ppo_run.path / "ppo_model.zip").is_file()
    model = ppo_run.problem.model
    loaded = load_policy(ppo_run.path, model)
    assert loaded.kernel_name is None
    np.testing.assert_array_equal(_actions(loaded, model), _actions(ppo_run.policy, model))
    result = evaluate_policy(model, loaded, 5)
    assert result.path == "batch" and np.isfinite(result.mean_episode_reward)
    probs = loaded.action_values(
        __import__("physio_dsl.sim.session", fromlist=["SessionCore"]).SessionCore(model, 0, 0)
    )
    assert probs.shape == (15,) and probs.sum() == pytest.approx(1.0, abs=1e-5)


def test_same_seed_same_network(ppo_run, tmp_path) -> None:
    again = train_policy(
        DATA / "tiny_ppo.yaml", out=tmp_path / "again", progress=False, log=lambda m: None
    )
    a = ppo_run.policy.agent.policy.state_dict()
    b = again.policy.agent.policy.state_dict()
    assert all(np.array_equal(a[k].numpy(), b[k].numpy()) for k in a)


def test_corrupt_zip_refused(ppo_run, tmp_path) -> None:
    import shutil

    copy = tmp_path / "copy"
    shutil.copytree(ppo_run.path, copy)
    data = (copy / "ppo_model.zip").read_bytes()
    (copy / "ppo_model.zip").write_bytes(data[: len(data) // 3])
    with pytest.raises(PhysioError, match="cannot load the PPO model"):
        load_policy(copy, ppo_run.problem.model)


def test_ppo_learns_the_tiny_plan(ppo_run) -> None:
    """Noise-free, 70% patient: after 2048 steps PPO beats always-at-goal by a wide margin."""
    model = ppo_run.problem.model
    learned = evaluate_policy(model, ppo_run.policy, 10).mean_episode_reward
    fixed = evaluate_policy(model, "fixed", 10).mean_episode_reward
    assert learned > fixed + 0.5


def test_auto_picks_ppo_for_a_large_state_and_evaluates_while_training(tmp_path) -> None:
    from physio_dsl.schema import PolicyConfig

    cfg = PolicyConfig.model_validate(
        {
            "kind": "policy",
            "name": "auto_big",
            "algorithm": {
                "kind": "auto",
                "tabular_max_states": 10,
                "ppo": {"steps": 512, "n_steps": 128, "n_epochs": 1, "net_arch": [16]},
            },
            "train": {"plan": str(DATA / "tiny_plan.yaml")},
        }
    )
    messages: list[str] = []
    outcome = train_policy(
        cfg, out=tmp_path / "auto_big", progress=False, eval_freq=256, log=messages.append
    )
    assert outcome.meta["algorithm"] == "ppo"
    assert "> tabular_max_states 10" in outcome.meta["algorithm_reason"]
    assert any("PPO" in m for m in messages)
    assert outcome.meta["steps"] == 512

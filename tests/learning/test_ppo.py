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


def _network_actions(agent, policy, model) -> list[int]:
    """The network's choice in every state code, asked of SB3 one observation at a time."""
    every = np.arange(model.state.n_states, dtype=np.int64)
    return [
        int(agent.predict(policy._obs(every[i : i + 1]), deterministic=True)[0][0]) for i in every
    ]


def test_stored_action_table_is_the_network_and_loads_without_torch(ppo_run) -> None:
    import subprocess
    import sys

    from physio_dsl.agents.action_table import TabulatedNetwork

    assert (ppo_run.path / "ppo_actions.json").is_file()
    model = ppo_run.problem.model
    loaded = load_policy(ppo_run.path, model)
    assert isinstance(loaded, TabulatedNetwork)
    every = np.arange(model.state.n_states, dtype=np.int64)
    expected = _network_actions(ppo_run.policy.agent, ppo_run.policy, model)
    assert loaded.act_states(every).tolist() == expected
    code = (
        "import sys\n"
        "from physio_dsl.agents.artifacts import load_policy\n"
        "from physio_dsl.compile.training import build_problem\n"
        f"problem = build_problem({str(DATA / 'tiny_ppo.yaml')!r})\n"
        f"policy = load_policy({str(ppo_run.path)!r}, problem.model)\n"
        "print(type(policy).__name__, 'torch' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["TabulatedNetwork", "False"]


def _perturbed_network(folder) -> None:
    """Replace the folder's network by another one (its weights moved), as a retrain would."""
    import torch
    from stable_baselines3 import PPO

    agent = PPO.load(folder / "ppo_model.zip", device="cpu")
    generator = torch.Generator().manual_seed(0)
    with torch.no_grad():
        for weights in agent.policy.parameters():
            weights.add_(torch.randn(weights.shape, generator=generator) * 0.5)
    agent.save(folder / "ppo_model.zip")


def _truncated(folder) -> None:
    text = (folder / "ppo_actions.json").read_text()
    (folder / "ppo_actions.json").write_text(text[: len(text) // 2])


def _one_action_changed(folder) -> None:
    import json

    data = json.loads((folder / "ppo_actions.json").read_text())
    data["actions"][0] = (data["actions"][0] + 1) % 15
    (folder / "ppo_actions.json").write_text(json.dumps(data))


@pytest.mark.parametrize(
    ("damage", "reason"),
    [
        (_perturbed_network, "stale: its network_sha256 is not this network's"),
        (_truncated, "unreadable"),
        (_one_action_changed, "corrupt: its actions do not match their checksum"),
    ],
)
def test_stale_or_corrupt_action_table_is_refused_and_rebuilt(
    ppo_run, tmp_path, capsys, damage, reason
) -> None:
    import shutil

    from stable_baselines3 import PPO

    from physio_dsl.agents.action_table import TabulatedNetwork
    from physio_dsl.agents.ppo import PPOPolicy

    copy = tmp_path / "copy"
    shutil.copytree(ppo_run.path, copy)
    damage(copy)
    model = ppo_run.problem.model
    capsys.readouterr()
    loaded = load_policy(copy, model)
    message = capsys.readouterr().err
    assert str(copy / "ppo_actions.json") in message and reason in message
    assert "computing it again from the network" in message
    assert isinstance(loaded, PPOPolicy)  # the network itself, not the refused table
    agent = PPO.load(copy / "ppo_model.zip", device="cpu")
    expected = _network_actions(agent, ppo_run.policy, model)
    every = np.arange(model.state.n_states, dtype=np.int64)
    assert loaded.act_states(every).tolist() == expected
    # The table was stored again, from this network: the next load reads it, silently.
    again = load_policy(copy, model)
    assert capsys.readouterr().err == ""
    assert isinstance(again, TabulatedNetwork)
    assert again.act_states(every).tolist() == expected

"""Evaluation: both paths agree, the JSON has the paper's measures, seeds reproduce."""

from __future__ import annotations

import numpy as np
import pytest

from physio_dsl.agents.policies import BuiltinPolicy
from physio_dsl.loader import load_plan
from physio_dsl.report.evaluation import evaluate_policy


class _Stepped(BuiltinPolicy):
    """A built-in forced onto the stepped path (no kernel name)."""

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self.kernel_name = None


@pytest.mark.parametrize("name", ["heuristic", "random", "oracle"])
def test_stepped_path_equals_kernel_path(paper, name) -> None:
    fast = evaluate_policy(paper.model, name, 20, seed=7)
    slow = evaluate_policy(paper.model, _Stepped(name), 20, seed=7)
    assert (fast.path, slow.path) == ("kernel", "stepped")
    np.testing.assert_array_equal(fast.returns, slow.returns)
    assert fast.to_json()["cells"] == slow.to_json()["cells"]


def test_json_has_cells_and_tolerances(repo) -> None:
    bundle = load_plan(repo / "plans" / "paper_uniform_10.yaml")
    data = evaluate_policy(bundle, "heuristic", 30, seed=0).to_json()
    assert len(data["cells"]) == 18
    assert [g["tolerance"] for g in data["tolerances"]] == ["low", "average", "high"]
    for item in data["cells"] + data["tolerances"]:
        assert {"mean_episode_reward", "mean_instructed_minus_baseline", "mean_pe"} <= set(item)
    cell_means = [c["mean_episode_reward"] for c in data["cells"]]
    assert data["mean_episode_reward"] == pytest.approx(np.mean(cell_means))
    assert data["noise_sd"] == [0.5, 0.5, 0.5]


def test_same_seed_same_numbers(paper) -> None:
    a = evaluate_policy(paper.model, "random", 25, seed=3).to_json()
    b = evaluate_policy(paper.model, "random", 25, seed=3).to_json()
    c = evaluate_policy(paper.model, "random", 25, seed=4).to_json()
    a.pop("seconds"), b.pop("seconds"), c.pop("seconds")
    assert a == b
    assert a["mean_episode_reward"] != c["mean_episode_reward"]


def test_fixed_is_far_below_and_oracle_is_perfect(paper) -> None:
    fixed = evaluate_policy(paper.model, "fixed", 50).mean_episode_reward
    oracle = evaluate_policy(paper.model, "oracle", 50).mean_episode_reward
    assert oracle == pytest.approx(18.0)
    assert fixed < 8.0


def test_instructed_minus_baseline_is_measured(paper) -> None:
    """The oracle instructs the baseline exactly (reward 1 each set), so the gap is 0."""
    oracle = evaluate_policy(paper.model, "oracle", 10)
    assert all(c.mean_instructed_minus_baseline == 0.0 for c in oracle.cells)
    assert all(c.mean_pe == 3.0 for c in oracle.cells)

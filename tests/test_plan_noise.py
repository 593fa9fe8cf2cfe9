"""A plan's ``evaluate.noise_sd`` reaches every evaluation path alike: ``physio run`` and
``physio eval`` compile the same model (``compile.evaluation.plan_model``) and agree."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from physio_dsl.cli import main

from .test_runtime_script import plan_variant


def test_run_and_eval_agree_under_a_declared_noise(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], jit
) -> None:
    import yaml

    from .test_runtime_script import PLAN

    evaluate = yaml.safe_load(PLAN.read_text())["evaluate"]
    evaluate |= {"noise_sd": 1.5, "episodes": 4, "seed": 3}
    plan = plan_variant(tmp_path, "noisy", evaluate=evaluate)
    assert main(["eval", str(plan), "--policy", "heuristic", "--json"]) == 0
    shown = json.loads(capsys.readouterr().out)
    assert shown["noise_sd"] == [1.5, 1.5, 1.5]
    out = tmp_path / "reports"
    assert main(["run", str(plan), "--out", str(out), "--jobs", "1"]) == 0
    summary = json.loads((out / "paper_uniform_10" / "summary.json").read_text())
    (heuristic,) = [p for p in summary["policies"] if p["name"] == "heuristic"]
    assert heuristic["mean_episode_reward"] == shown["mean_episode_reward"]
    # Without the declaration each patient keeps its own noise (0.5 in the shipped cohort).
    assert main(["eval", str(PLAN), "--policy", "heuristic", "--json", "--episodes", "4"]) == 0
    plain = json.loads(capsys.readouterr().out)
    assert plain["noise_sd"] == [0.5, 0.5, 0.5]

"""``physio sweep``: a tiny sweep end to end, its outputs, reproducibility and resuming."""

from __future__ import annotations

import csv
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("optuna", reason="physio sweep needs the research extra (optuna)")

from physio_dsl.cli import main  # noqa: E402
from physio_dsl.loader import load_plan, load_policy_config  # noqa: E402
from physio_dsl.loader.sweep import load_sweep  # noqa: E402
from physio_dsl.research.backend import LocalBackend  # noqa: E402
from physio_dsl.research.outputs import table_csv  # noqa: E402
from physio_dsl.research.sweep import run_sweep  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent


def tiny_sweep(folder: Path, trials: int = 3, parallel: int = 2) -> Path:
    """A sweep of a few short trainings (20k steps, 10 sessions per cell, 2 seeds)."""
    base = os.path.relpath(ROOT / "policies" / "paper_q.yaml", folder)
    plan = os.path.relpath(ROOT / "plans" / "paper_uniform_10.yaml", folder)
    path = folder / "tiny.yaml"
    path.write_text(
        f"""kind: sweep
name: tiny
base: {base}
plan: {plan}
space:
  - {{path: algorithm.gamma, type: float, low: 0.3, high: 0.95}}
  - {{path: algorithm.min_learning_rate, type: float, low: 0.01, high: 0.3, log: true}}
  - {{path: 'state.features[2].window', type: int, low: 1, high: 3}}
  - {{path: 'reward.terms[0].weight', type: categorical, choices: [0.7, 0.8]}}
objective: {{measure: mean_episode_reward, episodes: 10, seed: 3}}
trials: {trials}
seeds: [0, 1]
steps: 20000
parallel: {parallel}
sampler: {{kind: tpe, seed: 5, startup_trials: 2}}
pruning: {{kind: median, startup_trials: 2, fractions: [0.5]}}
""",
        encoding="utf-8",
    )
    return path


def _rows(path: Path) -> list[dict[str, str]]:
    with path.open(encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def test_a_three_trial_sweep_end_to_end(tmp_path, jit):
    sweep = tiny_sweep(tmp_path)
    out = tmp_path / "out"
    result = run_sweep(load_sweep(sweep), out, LocalBackend(), log=lambda m: None)
    names = {p.name for p in out.iterdir()}
    assert {
        "sweep.db",
        "trials.csv",
        "trials.parquet",
        "optimisation_history.png",
        "param_importances.png",
        "best_policy.yaml",
    } <= names
    rows = _rows(out / "trials.csv")
    assert [r["trial"] for r in rows] == ["0", "1", "2"]
    assert all(r["state"] == "complete" and r["seeds"] == "0 1" for r in rows)
    # The objective is the mean over the seeds, and Eq. 2 is recorded (the plan's reward).
    for r in rows:
        mean = (float(r["objective_seed_0"]) + float(r["objective_seed_1"])) / 2
        assert float(r["objective_mean"]) == pytest.approx(mean)
        assert r["eq2_reward_mean"] == r["objective_mean"]
    import pyarrow.parquet as pq

    table = pq.read_table(out / "trials.parquet").to_pylist()
    assert [t["objective_mean"] for t in table] == [float(r["objective_mean"]) for r in rows]
    assert (out / "optimisation_history.png").read_bytes()[:4] == b"\x89PNG"

    # The best config is a policy file physio train accepts; trained with its header's first
    # seed and evaluated as the sweep did, it gives the recorded score.
    best = result.best
    assert best is not None
    assert float(best["objective_mean"]) == max(float(r["objective_mean"]) for r in rows)
    text = (out / "best_policy.yaml").read_text(encoding="utf-8")
    assert f"mean_episode_reward: {best['objective_mean']:.4f}" in text
    bundle = load_policy_config(out / "best_policy.yaml")
    assert bundle.config.train.seed == 0 and bundle.config.name == "tiny_best"
    assert bundle.config.state.features[2].window == best["state.features[2].window"]  # type: ignore[union-attr]
    from physio_dsl.agents.training import train_policy
    from physio_dsl.compile.evaluation import plan_model
    from physio_dsl.report.evaluation import evaluate_policy

    trained = train_policy(out / "best_policy.yaml", out=tmp_path / "policy", log=lambda m: None)
    plan = load_plan(ROOT / "plans" / "paper_uniform_10.yaml")
    model = plan_model(plan, bundle.config.state, bundle.config.actions)
    ev = evaluate_policy(model, str(trained.path), episodes_per_cell=10, seed=3)
    assert ev.mean_episode_reward == best["objective_seed_0"]


def test_the_same_sweep_gives_the_same_trials(tmp_path, jit):
    sweep = load_sweep(tiny_sweep(tmp_path, trials=4))
    a = run_sweep(sweep, tmp_path / "a", LocalBackend(), log=lambda m: None)
    b = run_sweep(sweep, tmp_path / "b", LocalBackend(), log=lambda m: None)
    assert (tmp_path / "a" / "trials.csv").read_bytes() == (
        tmp_path / "b" / "trials.csv"
    ).read_bytes()
    assert table_csv(a.rows) == table_csv(b.rows)  # NaN-safe (pruned trials have NaN)
    # Run again on a finished folder: nothing is redone.
    again = run_sweep(sweep, tmp_path / "a", LocalBackend(), log=lambda m: None)
    assert again.ran == 0 and table_csv(again.rows) == table_csv(a.rows)


def _physio(*args: str) -> list[str]:
    return [sys.executable, "-m", "physio_dsl", *args]


def test_resume_after_sigkill_gives_the_uninterrupted_table(tmp_path, jit):
    sweep = tiny_sweep(tmp_path, trials=6)
    whole = tmp_path / "whole"
    run_sweep(load_sweep(sweep), whole, LocalBackend(), log=lambda m: None)

    broken = tmp_path / "broken"
    proc = subprocess.Popen(
        _physio("sweep", str(sweep), "--out", str(broken)),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert proc.stderr is not None
    seen = []
    for line in proc.stderr:
        seen.append(line)
        if line.startswith("trial 2:"):  # mid-sweep: trial 3 of the same batch is running
            proc.send_signal(signal.SIGKILL)
            break
    proc.wait()
    assert proc.returncode == -signal.SIGKILL, "".join(seen)
    assert not (broken / "trials.csv").exists()

    done = subprocess.run(
        _physio("sweep", str(sweep), "--out", str(broken)),
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert "already finished" in done.stderr
    assert (broken / "trials.csv").read_bytes() == (whole / "trials.csv").read_bytes()


def test_another_sweep_in_the_same_folder_is_refused(tmp_path, jit, capsys):
    out = tmp_path / "out"
    run_sweep(load_sweep(tiny_sweep(tmp_path, trials=1)), out, LocalBackend(), log=lambda m: None)
    other = tiny_sweep(tmp_path, trials=1, parallel=1)  # parallel changes the trials
    assert main(["sweep", str(other), "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert "holds another sweep" in err and "Traceback" not in err


def test_sweep_cli_errors_are_one_line(tmp_path, capsys):
    assert main(["sweep", str(tmp_path / "missing.yaml")]) == 1
    err = capsys.readouterr().err
    assert "missing.yaml:1:1: -: file not found" in err and "Traceback" not in err
    assert main(["sweep", str(tiny_sweep(tmp_path)), "--backend", "spark"]) == 1
    assert "unknown backend 'spark'" in capsys.readouterr().err


def test_whole_lists_can_be_searched_as_categorical_choices(tmp_path, jit):
    base = os.path.relpath(ROOT / "policies" / "paper_q.yaml", tmp_path)
    plan = os.path.relpath(ROOT / "plans" / "paper_uniform_10.yaml", tmp_path)
    path = tmp_path / "features.yaml"
    path.write_text(
        f"""kind: sweep
name: features
base: {base}
plan: {plan}
space:
  - path: state.features
    type: categorical
    choices:
      - [{{kind: set}}, {{kind: tolerance}}, {{kind: avg_reps}}]
      - [{{kind: set}}, {{kind: tolerance}}, {{kind: avg_reps, window: 1}}, {{kind: last_capped}}]
objective: {{episodes: 5}}
trials: 2
steps: 20000
sampler: {{kind: random, seed: 1}}
pruning: {{kind: none}}
""",
        encoding="utf-8",
    )
    out = tmp_path / "out"
    result = run_sweep(load_sweep(path), out, LocalBackend(), log=lambda m: None)
    assert all(r["state"] == "complete" for r in result.rows)
    assert all(r["state.features"].startswith('[{"kind": "set"}') for r in result.rows)
    best = load_policy_config(out / "best_policy.yaml").config
    assert [f.kind for f in best.state.features][:3] == ["set", "tolerance", "avg_reps"]


def test_a_structured_choice_must_give_a_valid_config(tmp_path):
    from physio_dsl.errors import InvalidDocument

    base = os.path.relpath(ROOT / "policies" / "paper_q.yaml", tmp_path)
    plan = os.path.relpath(ROOT / "plans" / "paper_uniform_10.yaml", tmp_path)
    path = tmp_path / "bad.yaml"
    path.write_text(
        f"kind: sweep\nname: bad\nbase: {base}\nplan: {plan}\nspace:\n"
        "  - path: state.features\n    type: categorical\n"
        "    choices: [[{kind: set}, {kind: set}]]\n",
        encoding="utf-8",
    )
    with pytest.raises(InvalidDocument) as info:
        load_sweep(path)
    (problem,) = info.value.problems
    assert problem.line == 6 and "each feature may appear once" in problem.message

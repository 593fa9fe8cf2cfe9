"""``physio run --sessions N``: streamed cohorts per plan and policy, a summary per plan."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

from physio_dsl.cli import main

ROOT = Path(__file__).resolve().parent.parent
PLAN = ROOT / "tests" / "data" / "valid" / "run_plan.yaml"
SESSIONS = 50
SETS = 18
POLICIES = ["fixed", "heuristic", "oracle", "tiny_q"]
MEASURES = (
    "mean_episode_reward",
    "sd_episode_reward",
    "mean_instructed_minus_baseline",
    "mean_pe",
    "shield_activations",
    "shield_rules",
    "tolerances",
    "cells",
    "sessions",
    "episodes_per_cell",
    "noise_sd",
)


@pytest.fixture(scope="module")
def streamed(tmp_path_factory, jit):
    out = tmp_path_factory.mktemp("sessions")
    args = ["run", str(PLAN), "--out", str(out), "--sessions", str(SESSIONS), "--logs", "parquet"]
    assert main(args) == 0
    return out / "run_test_plan"


def _eval_json(policy: str, capsys, *extra: str) -> dict:
    capsys.readouterr()
    args = ["eval", str(PLAN), "--policy", policy, "--sessions", str(SESSIONS), "--json", *extra]
    assert main(args) == 0
    return json.loads(capsys.readouterr().out)


def test_the_summary_is_written_and_valid(streamed):
    summary = json.loads((streamed / "summary.json").read_text())
    assert summary["kind"] == "sessions" and summary["complete"] is True
    assert summary["sessions"] == SESSIONS and summary["seed"] == 3
    assert [p["name"] for p in summary["policies"]] == POLICIES
    learned = summary["policies"][3]
    assert learned["kind"] == "learned" and (streamed / learned["artifact"] / "meta.json").is_file()
    for p in summary["policies"]:
        assert sum(c["episodes"] for c in p["cells"]) == SESSIONS
        assert p["peak_rss_mb"]["driver"] > 0 and p["peak_rss_mb"]["worker"] > 0
        assert p["logs"] == f"{p['name']}.parquet"
    assert summary["peak_rss_mb"]["driver"] >= max(
        p["peak_rss_mb"]["driver"] for p in summary["policies"]
    )
    text = (streamed / "summary.md").read_text()
    assert "50 sessions per policy" in text and "## Per tolerance" in text
    for name in POLICIES:
        assert f"#### {name}" in text
    # A summary, not the per-set report: no figures, no report.md.
    assert not (streamed / "figures").exists() and not (streamed / "report.md").exists()


def test_run_gives_the_numbers_of_eval(streamed, capsys):
    summary = json.loads((streamed / "summary.json").read_text())
    by_name = {p["name"]: p for p in summary["policies"]}
    for name in ("fixed", "heuristic"):
        data = _eval_json(name, capsys)
        for key in MEASURES:
            assert by_name[name][key] == data[key], (name, key)
    # The learned policy, as eval finds it: the trained folder run used.
    artifact = str((streamed / by_name["tiny_q"]["artifact"]).resolve())
    data = _eval_json(artifact, capsys)
    for key in MEASURES:
        assert by_name["tiny_q"][key] == data[key], key


def test_run_gives_the_numbers_of_the_simulator(streamed):
    """Independent of the cohort code: session e in cell e mod cells, seeded as episode e."""
    from physio_dsl.agents.policies import resolve_policy
    from physio_dsl.compile.evaluation import plan_model
    from physio_dsl.loader import load_plan
    from physio_dsl.sim.simulate import cell_indices, simulate_policy

    summary = json.loads((streamed / "summary.json").read_text())
    model = plan_model(load_plan(PLAN))
    cp, ck = cell_indices(model, 1)
    e = np.arange(SESSIONS) % len(cp)
    sim = simulate_policy(model, resolve_policy("heuristic", model), cp[e], ck[e], seed=3)
    heuristic = summary["policies"][1]
    assert heuristic["mean_episode_reward"] == pytest.approx(float(sim.returns.mean()), abs=1e-12)


def test_logs_are_one_parquet_per_policy(streamed):
    import pyarrow.parquet as pq

    for name in POLICIES:
        file = pq.ParquetFile(streamed / f"{name}.parquet")
        assert file.metadata.num_rows == SESSIONS * SETS
        assert file.metadata.num_row_groups == 1  # one per chunk of 16,384 sessions
        episodes = file.read(columns=["episode"]).column("episode").to_numpy()
        assert sorted(set(episodes.tolist())) == list(range(SESSIONS))
    assert not list(streamed.glob(".*.tmp"))


def test_without_logs_only_the_summary_is_kept(jit, tmp_path):
    assert main(["run", str(PLAN), "--out", str(tmp_path), "--sessions", "20"]) == 0
    folder = tmp_path / "run_test_plan"
    assert sorted(p.name for p in folder.iterdir()) == ["summary.json", "summary.md"]
    assert json.loads((folder / "summary.json").read_text())["logs"] == []


def test_a_failed_policy_leaves_the_ones_before_it(jit, tmp_path, monkeypatch, capsys):
    import physio_dsl.research.plan_cohorts as cohort
    from physio_dsl.errors import PhysioError

    real = cohort.evaluate_cohort

    def fail_on_oracle(recipe, *args, **kwargs):
        if recipe.policy == "oracle":
            raise PhysioError("disk full")
        return real(recipe, *args, **kwargs)

    monkeypatch.setattr(cohort, "evaluate_cohort", fail_on_oracle)
    assert main(["run", str(PLAN), "--out", str(tmp_path), "--sessions", "20"]) == 1
    assert "disk full" in capsys.readouterr().err
    summary = json.loads((tmp_path / "run_test_plan" / "summary.json").read_text())
    assert summary["complete"] is False
    assert [p["name"] for p in summary["policies"]] == ["fixed", "heuristic"]
    assert "**Incomplete**" in (tmp_path / "run_test_plan" / "summary.md").read_text()


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--sessions", "10", "--logs", "csv"], "with --sessions, --logs takes parquet only"),
        (["--sessions", "10", "--logs", "parquet,jsonl"], "got 'parquet,jsonl'"),
        (["--sessions", "10", "--episodes", "5"], "give either --episodes"),
        (["--sessions", "10", "--jobs", "2"], "--jobs does not apply with --sessions"),
        (["--sessions", "10", "--backend", "spark"], "unknown --backend 'spark'"),
    ],
)
def test_options_that_do_not_go_together(tmp_path, capsys, extra, message):
    assert main(["run", str(PLAN), "--out", str(tmp_path), *extra]) == 1
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1
    assert not (tmp_path / "run_test_plan").exists()


@pytest.mark.parametrize("command", ["run", "eval"])
@pytest.mark.parametrize("sessions", ["0", "-5", "10000000001"])
def test_both_commands_bound_sessions_alike(tmp_path, capsys, command, sessions):
    # One declaration of --sessions: out of range is a usage error (exit 2), as for --episodes.
    args = [command, str(PLAN), "--sessions", sessions]
    assert main([*args, *(["--out", str(tmp_path)] if command == "run" else [])]) == 2
    err = capsys.readouterr().err
    assert "Invalid value for '--sessions'" in err and "Traceback" not in err
    assert not (tmp_path / "run_test_plan").exists()


@pytest.mark.slow
def test_ray_gives_the_local_numbers(streamed, tmp_path, monkeypatch):
    pytest.importorskip("ray", reason="--backend ray needs the research extra (ray)")
    import ray

    if ray.is_initialized():
        pytest.skip("a Ray connection is already open in this process")
    monkeypatch.delenv("RAY_ADDRESS", raising=False)  # a local instance on 127.0.0.1
    args = ["run", str(PLAN), "--out", str(tmp_path), "--sessions", str(SESSIONS)]
    assert main([*args, "--backend", "ray"]) == 0
    assert not ray.is_initialized()
    remote = json.loads((tmp_path / "run_test_plan" / "summary.json").read_text())
    local = json.loads((streamed / "summary.json").read_text())
    assert remote["backend"] == "ray" and os.environ.get("RAY_ADDRESS") is None
    for a, b in zip(local["policies"], remote["policies"], strict=True):
        for key in MEASURES:
            assert a[key] == b[key], (a["name"], key)

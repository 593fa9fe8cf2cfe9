"""``physio run``: report folders complete and readable, failures isolated, reproducible."""

from __future__ import annotations

import gzip
import json
from pathlib import Path

import pandas as pd
import pytest

from physio_dsl.atomic import write_lines_atomic
from physio_dsl.cli import main

ROOT = Path(__file__).resolve().parent.parent
PLAN = ROOT / "tests" / "data" / "valid" / "run_plan.yaml"
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def report(tmp_path_factory, jit):
    out = tmp_path_factory.mktemp("reports")
    logs = ["--logs", "csv,jsonl,parquet"]
    assert main(["run", str(PLAN), "--out", str(out), "--jobs", "1", *logs]) == 0
    return out / "run_test_plan"


def test_every_report_file_is_present_and_readable(report):
    summary = json.loads((report / "summary.json").read_text())
    assert summary["schema_version"] == 1
    assert [p["name"] for p in summary["policies"]] == ["fixed", "heuristic", "oracle", "tiny_q"]
    learned = summary["policies"][3]
    assert learned["kind"] == "learned" and learned["algorithm"] == "q_learning"
    assert (report / learned["artifact"] / "meta.json").is_file()
    rows = 4 * (2 * 2) * 6 * 18  # policies x cells x episodes x sets
    csv_bytes = (report / "sets.csv").read_bytes()
    assert csv_bytes.startswith(b"\xef\xbb\xbf")
    csv = pd.read_csv(report / "sets.csv", encoding="utf-8-sig")
    assert len(csv) == rows
    assert "pe_score (Borg CR10, 0-10)" in csv.columns
    parquet = pd.read_parquet(report / "sets.parquet")
    with gzip.open(report / "sets.jsonl.gz", "rt", encoding="utf-8") as fh:
        jsonl = pd.read_json(fh, lines=True)
    assert len(parquet) == len(jsonl) == rows
    assert list(parquet.columns) == list(jsonl.columns)
    assert (parquet["instructed_reps"].to_numpy() == csv["instructed_reps (reps)"].to_numpy()).all()
    dictionary = json.loads((report / "data_dictionary.json").read_text())
    assert [c["name"] for c in dictionary] == list(parquet.columns)
    for figure in summary["figures"]:
        assert (report / figure["file"]).read_bytes().startswith(PNG)
    assert (report / "figures" / "reward_by_cell.png").read_bytes().startswith(PNG)
    text = (report / "report.md").read_text()
    assert "Baseline noise" in text and "figures/reward_by_cell.png" in text


def test_the_report_names_exercises_by_their_titles(report):
    # run_plan.yaml's blocks are the shipped catalogue's abduction, flexion and rotation,
    # titled there "Shoulder abduction", "Shoulder flexion", "Shoulder external rotation".
    summary = json.loads((report / "summary.json").read_text())
    assert summary["plan"]["blocks"] == ["abduction", "flexion", "rotation"]
    text = (report / "report.md").read_text()
    titles = "Shoulder abduction, Shoulder flexion, Shoulder external rotation"
    assert f"blocks {titles}, " in text


def test_a_default_report_is_light(report, tmp_path):
    # Parquet only, one figure per policy (its patterns as panels) plus the reward overview.
    assert main(["run", str(PLAN), "--out", str(tmp_path), "--jobs", "1"]) == 0
    light = tmp_path / "run_test_plan"
    assert sorted(p.name for p in light.iterdir()) == [
        "data_dictionary.json",
        "data_dictionary.md",
        "figures",
        "report.md",
        "sets.parquet",
        "summary.json",
    ]
    summary = json.loads((light / "summary.json").read_text())
    assert summary["logs"] == ["parquet"]
    figures = sorted(p.name for p in (light / "figures").iterdir())
    assert figures == [
        "fixed.png",
        "heuristic.png",
        "oracle.png",
        "reward_by_cell.png",
        "tiny_q.png",
    ]
    assert [f["file"] for f in summary["figures"]] == [
        "figures/fixed.png",
        "figures/heuristic.png",
        "figures/oracle.png",
        "figures/tiny_q.png",
    ]
    assert "`sets.parquet`: one row per simulated set" in (light / "report.md").read_text()
    # The same rows as the full report's Parquet.
    assert pd.read_parquet(light / "sets.parquet").equals(pd.read_parquet(report / "sets.parquet"))


def test_logs_of_an_earlier_run_are_not_left_behind(report, tmp_path):
    full = ["--logs", "csv,jsonl,parquet"]
    assert main(["run", str(PLAN), "--out", str(tmp_path), "--jobs", "1", *full]) == 0
    assert (tmp_path / "run_test_plan" / "sets.csv").is_file()
    assert main(["run", str(PLAN), "--out", str(tmp_path), "--jobs", "1", "--logs", "jsonl"]) == 0
    names = {p.name for p in (tmp_path / "run_test_plan").iterdir()}
    assert "sets.jsonl.gz" in names and not names & {"sets.csv", "sets.parquet"}


def test_logs_option_and_check_mode(tmp_path, capsys):
    assert main(["run", str(PLAN), "--logs", "csv,xml"]) == 1
    assert "--logs takes a comma-separated list of parquet, csv, jsonl, got 'csv,xml'" in (
        capsys.readouterr().err
    )
    assert main(["run", str(PLAN), "--check", "--out", str(tmp_path / "none")]) == 0
    assert f"ok: {PLAN}" in capsys.readouterr().err
    assert not (tmp_path / "none").exists()  # nothing simulated, nothing written
    broken = tmp_path / "broken.yaml"
    broken.write_text(PLAN.read_text().replace("sets_per_block:", "sets_per_blok:"))
    assert main(["run", str(PLAN), str(broken), "--check"]) == 1
    err = capsys.readouterr().err
    assert f"ok: {PLAN}" in err
    assert "broken.yaml:" in err and "sets_per_blok: unknown field 'sets_per_blok'" in err


def test_summary_agrees_with_the_logs(report):
    summary = json.loads((report / "summary.json").read_text())
    logs = pd.read_parquet(report / "sets.parquet")
    for policy in summary["policies"]:
        mine = logs[logs["policy"] == policy["name"]]
        per_episode = mine.groupby(["patient", "pattern", "episode"])["reward"].sum()
        assert policy["mean_episode_reward"] == pytest.approx(per_episode.mean(), abs=1e-9)
        diff = (mine["instructed_reps"] - mine["baseline_reps"]).mean()
        assert policy["mean_instructed_minus_baseline"] == pytest.approx(diff, abs=1e-9)
        for cell in policy["cells"]:
            sel = mine[(mine["patient"] == cell["patient"]) & (mine["pattern"] == cell["pattern"])]
            assert cell["mean_pe"] == pytest.approx(sel["pe_score"].mean(), abs=1e-9)


def test_same_seed_gives_the_same_summary_numbers(report, tmp_path):
    assert main(["run", str(PLAN), "--out", str(tmp_path), "--jobs", "1"]) == 0
    again = json.loads((tmp_path / "run_test_plan" / "summary.json").read_text())
    first = json.loads((report / "summary.json").read_text())
    assert again["policies"] == first["policies"]


def test_cached_policies_are_reused_and_force_retrains(report, capsys):
    out = report.parent
    assert main(["run", str(PLAN), "--out", str(out), "--jobs", "1"]) == 0
    assert "tiny_q: reusing" in capsys.readouterr().err
    assert main(["run", str(PLAN), "--out", str(out), "--jobs", "1", "--force"]) == 0
    assert "tiny_q: reusing" not in capsys.readouterr().err


def test_a_broken_plan_fails_alone(jit, tmp_path, capsys):
    broken = ROOT / "tests" / "data" / "invalid" / "zero_reps.yaml"
    code = main(
        ["run", str(broken), str(PLAN), "--out", str(tmp_path), "--episodes", "2", "--jobs", "2"]
    )
    assert code == 1
    err = capsys.readouterr().err
    assert "zero_reps.yaml:18:12: goal_reps: must be at least 1, got 0" in err
    assert json.loads((tmp_path / "run_test_plan" / "summary.json").read_text())["policies"]


def test_an_interrupted_write_keeps_the_old_file(tmp_path):
    target = tmp_path / "summary.json"
    target.write_text("old\n")

    def lines():
        yield "new first line\n"
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        write_lines_atomic(target, lines())
    assert target.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["summary.json"]


def test_run_and_eval_report_the_same_numbers(report):
    from physio_dsl.loader import load_plan
    from physio_dsl.report.evaluation import evaluate_policy

    summary = json.loads((report / "summary.json").read_text())
    bundle = load_plan(PLAN)
    for policy in summary["policies"]:
        name = policy["name"] if policy["kind"] == "builtin" else report / policy["artifact"]
        ev = evaluate_policy(bundle, str(name), 6, seed=bundle.plan.evaluate.seed).to_json()
        assert ev["mean_episode_reward"] == policy["mean_episode_reward"]
        assert [c["mean_pe"] for c in ev["cells"]] == [c["mean_pe"] for c in policy["cells"]]


def test_a_plans_size_is_the_sets_it_evaluates() -> None:
    from physio_dsl.loader import load_plan
    from physio_dsl.report.batch import RunOptions, _sets_evaluated

    paper = load_plan(ROOT / "plans" / "paper_uniform_10.yaml")
    gentle = load_plan(ROOT / "plans" / "gentle_mobility.yaml")
    # 8 policies x 3 patients x 6 patterns x 500 episodes x 18 sets; the gentle plan:
    # 3 policies x 2 patients x 3 patterns x 200 episodes x 12 sets.
    assert _sets_evaluated(paper, RunOptions()) == 8 * 3 * 6 * 500 * 18
    assert _sets_evaluated(gentle, RunOptions()) == 3 * 2 * 3 * 200 * 12
    assert _sets_evaluated(paper, RunOptions(episodes=2)) == 8 * 3 * 6 * 2 * 18

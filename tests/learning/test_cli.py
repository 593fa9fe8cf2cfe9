"""``physio train`` and ``physio eval`` from the command line: output, exit codes, no tracebacks."""

from __future__ import annotations

import json

from physio_dsl.cli import main

from .conftest import DATA


def test_train_then_eval_json(tmp_path, capsys, repo) -> None:
    out = tmp_path / "tiny"
    code = main(
        [
            "train",
            str(DATA / "tiny_q.yaml"),
            "--steps",
            "4000",
            "--seed",
            "2",
            "--out",
            str(out),
            "--json",
        ]
    )
    captured = capsys.readouterr()
    assert code == 0, captured.err
    meta = json.loads(captured.out)
    assert meta["seed"] == 2 and meta["steps"] == 4000
    assert meta["command"] == [
        "physio",
        "train",
        str(DATA / "tiny_q.yaml"),
        "--steps",
        "4000",
        "--seed",
        "2",
        "--out",
        str(out),
    ]
    assert "tabular Q-learning" in captured.err
    code = main(
        [
            "eval",
            str(DATA / "tiny_plan.yaml"),
            "--policy",
            str(out),
            "--episodes",
            "5",
            "--json",
        ]
    )
    captured = capsys.readouterr()
    assert code == 0, captured.err
    data = json.loads(captured.out)
    assert data["mean_episode_reward"] == 2.0  # the known answer: 7 reps twice
    assert data["cells"][0]["mean_instructed_minus_baseline"] == 0.0
    assert "mean episode reward" in captured.err


def test_eval_builtin_on_paper_plan(capsys, repo) -> None:
    code = main(
        [
            "eval",
            str(repo / "plans" / "paper_uniform_10.yaml"),
            "--policy",
            "fixed",
            "--episodes",
            "10",
            "--seed",
            "1",
            "--json",
        ]
    )
    captured = capsys.readouterr()
    assert code == 0
    data = json.loads(captured.out)
    assert data["episodes_per_cell"] == 10 and len(data["cells"]) == 18
    assert data["seed"] == 1


def test_refusals_exit_1_without_traceback(tmp_path, capsys, repo) -> None:
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / "meta.json").write_text("{oops")
    plan = str(repo / "plans" / "paper_uniform_10.yaml")
    for argv in (
        ["eval", plan, "--policy", str(bad)],
        ["eval", plan, "--policy", "no_such_policy"],
        ["train", str(tmp_path / "missing.yaml")],
    ):
        code = main(argv)
        err = capsys.readouterr().err
        assert code == 1, argv
        assert "Traceback" not in err and "internal error" not in err
        assert err.strip()


def test_mismatched_artifact_refused_on_other_plan(tmp_path, capsys, repo) -> None:
    out = tmp_path / "tiny"
    assert main(["train", str(DATA / "tiny_q.yaml"), "--steps", "500", "--out", str(out)]) == 0
    capsys.readouterr()
    code = main(["eval", str(repo / "plans" / "paper_uniform_10.yaml"), "--policy", str(out)])
    err = capsys.readouterr().err
    assert code == 1 and "different state/action spec" in err and "Traceback" not in err

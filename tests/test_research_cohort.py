"""Evaluations in chunks on the local backend: ``physio eval --sessions N`` and friends."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from physio_dsl.cli import main
from physio_dsl.research.backend import LocalBackend
from physio_dsl.research.cohort import EvalRecipe, evaluate_chunked, evaluate_cohort

ROOT = Path(__file__).resolve().parent.parent
PLAN = ROOT / "plans" / "paper_uniform_10.yaml"


def _json(capsys) -> dict:
    out = capsys.readouterr().out
    return json.loads(out)


def test_a_streamed_cohort_is_spread_over_the_cells(jit, paper_model, capsys):
    from physio_dsl.agents.policies import resolve_policy
    from physio_dsl.compile.evaluation import plan_model
    from physio_dsl.loader import load_plan
    from physio_dsl.sim.simulate import cell_indices, simulate_policy

    assert main(["eval", str(PLAN), "--policy", "heuristic", "--sessions", "40", "--json"]) == 0
    data = _json(capsys)
    assert data["sessions"] == 40 and len(data["cells"]) == 18
    assert [c["episodes"] for c in data["cells"]] == [3, 3, 3, 3] + [2] * 14
    assert "peak_rss_mb" in data and data["backend"] == "local"
    # Session e is in cell e mod 18, seeded as episode e of the evaluation seed.
    model = plan_model(load_plan(PLAN))
    cp, ck = cell_indices(model, 1)
    e = np.arange(40) % 18
    sim = simulate_policy(model, resolve_policy("heuristic", model), cp[e], ck[e], seed=0)
    assert data["mean_episode_reward"] == pytest.approx(float(sim.returns.mean()), abs=1e-12)


def test_the_chunk_size_does_not_change_the_numbers(jit):
    recipe = EvalRecipe(str(PLAN), "heuristic", perception=True, seed=2, noise_sd=None)
    a = evaluate_cohort(recipe, 100, LocalBackend(), chunk=100).data
    b = evaluate_cohort(recipe, 100, LocalBackend(), chunk=7).data
    assert b["mean_episode_reward"] == pytest.approx(a["mean_episode_reward"], abs=1e-12)
    assert b["mean_pe"] == pytest.approx(a["mean_pe"], abs=1e-12)
    assert [c["episodes"] for c in a["cells"]] == [c["episodes"] for c in b["cells"]]


def test_logs_are_streamed_to_parquet(jit, tmp_path, capsys):
    import pyarrow.parquet as pq

    logs = tmp_path / "sets.parquet"
    args = ["eval", str(PLAN), "--policy", "fixed", "--sessions", "20", "--logs", str(logs)]
    assert main(args) == 0
    table = pq.read_table(logs)
    assert table.num_rows == 20 * 18
    assert sorted(set(table.column("episode").to_pylist())) == list(range(20))
    assert "wrote" in capsys.readouterr().err


def test_chunked_evaluation_equals_evaluate_policy(jit, paper_bundle):
    from physio_dsl.report.evaluation import evaluate_policy

    recipe = EvalRecipe(str(PLAN), "heuristic", perception=True, seed=5, noise_sd=None)
    local = evaluate_policy(paper_bundle, "heuristic", episodes_per_cell=4, seed=5).to_json()
    chunked, _ = evaluate_chunked(recipe, 4, LocalBackend(), chunks=5)
    data = chunked.to_json()
    for d in (local, data):
        d.pop("seconds")
        d.pop("plan")
    assert data == local


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--logs", "x.parquet"], "--logs needs --sessions"),
        (["--sessions", "5", "--logs", "x.csv"], "give a .parquet file"),
        (["--sessions", "5", "--episodes", "2"], "either --episodes"),
        (["--backend", "spark"], "unknown --backend 'spark'"),
    ],
)
def test_eval_option_errors_are_one_line(capsys, extra, message):
    assert main(["eval", str(PLAN), "--policy", "fixed", *extra]) == 1
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def tiny_plan(folder: Path) -> Path:
    """The paper plan with fixed and heuristic only, 3 sessions per cell."""
    plan = folder / "tiny.yaml"
    text = PLAN.read_text(encoding="utf-8")
    text = text.replace("../patients", str(ROOT / "patients")).replace(
        "  episodes: 500", "  episodes: 3"
    )
    drop = ("../policies/", "- oracle", "- belief")
    keep = [line for line in text.splitlines() if not any(d in line for d in drop)]
    plan.write_text("\n".join(keep) + "\n", encoding="utf-8")
    return plan


def same_reports(tmp_path: Path, pool: object) -> None:
    """``run_batch`` with ``pool`` writes the report it writes without."""
    from physio_dsl.report.batch import run_batch

    plan = tiny_plan(tmp_path)
    quiet = {"log": lambda m: None}
    a = run_batch([plan], tmp_path / "a", 1, **quiet)
    b = run_batch([plan], tmp_path / "b", 1, pool=pool, **quiet)
    assert a.ok and b.ok
    rewards = [
        [p["mean_episode_reward"] for p in r.outcomes[0].summary["policies"]] for r in (a, b)
    ]
    assert rewards[0] == rewards[1]
    name = a.outcomes[0].name
    assert (tmp_path / "a" / name / "sets.parquet").read_bytes() == (
        tmp_path / "b" / name / "sets.parquet"
    ).read_bytes()


@pytest.mark.slow  # two physio run reports with figures: 10-20 s here
def test_run_with_a_pool_writes_the_same_report(jit, tmp_path):
    same_reports(tmp_path, LocalBackend())

"""``physio sim``: JSONL records satisfy the paper's equations; the same seed, the same bytes."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from physio_dsl.cli import main

ROOT = Path(__file__).resolve().parent.parent
PLAN = str(ROOT / "plans" / "paper_uniform_10.yaml")
REQUIRED = [
    "episode",
    "set",
    "phase",
    "exercise",
    "mode",
    "tolerance",
    "pattern",
    "goal_reps",
    "action",
    "instructed_reps",
    "baseline_reps",
    "achieved_reps",
    "pe_score",
    "reward",
]
TABLE_I = {"low": (2.4, 6.0), "average": (1.8, 5.5), "high": (1.3, 4.4)}


def _sim(tmp_path: Path, *args: str) -> list[dict]:
    out = tmp_path / "out.jsonl"
    assert main(["sim", PLAN, *args, "--out", str(out)]) == 0
    return [json.loads(line) for line in out.read_text().splitlines()]


def _half_up(x: float) -> int:
    from decimal import ROUND_HALF_UP, Decimal

    return int(Decimal(str(x)).quantize(Decimal(1), rounding=ROUND_HALF_UP))


def _expected_pe(instructed: int, baseline: int, tolerance: str) -> float:
    under, over = TABLE_I[tolerance]
    d = instructed - baseline
    if d == 0:
        return 3.0
    if d >= 5:
        return 10.0
    if d <= -5:
        return 0.0
    if d > 0:
        return over + (10 - over) * (d - 1) / 4
    return under - under * (-d - 1) / 4


def _expected_reward(achieved: int, baseline: int, pe: float) -> float:
    alpha = 2.0 if pe < 2 else (3.0 if pe <= 8 else 2.0)
    r = 0.8 * (achieved / max(baseline, 1)) ** 2 + 0.2 * (1 - (pe - 3) ** 2 / alpha)
    return max(-1.0, min(1.0, r))


@pytest.mark.parametrize("policy", ["fixed", "random", "heuristic", "oracle"])
def test_every_record_satisfies_eq1_the_pe_mapping_and_eq2(jit, tmp_path, policy):
    records = _sim(tmp_path, "--policy", policy, "--episodes", "4", "--seed", "11")
    assert len(records) == 4 * 3 * 6 * 18
    for rec in records:
        assert all(key in rec for key in REQUIRED)
        ins, base, ach = rec["instructed_reps"], rec["baseline_reps"], rec["achieved_reps"]
        assert ins == max(1, _half_up(rec["goal_reps"] * (1 + rec["action"])))
        assert ach == (1 if base < 1 else (base if ins >= base else ins))
        assert rec["pe_score"] == pytest.approx(_expected_pe(ins, base, rec["tolerance"]), abs=1e-9)
        assert rec["reward"] == pytest.approx(
            _expected_reward(ach, base, rec["pe_score"]), abs=1e-9
        )
        assert rec["robot_action"] == (
            f"instruct-{rec['mode']}-{rec['exercise']}-set-{rec['set_in_block']}-reps-{ins}"
        )
    if policy == "oracle":
        assert all(rec["reward"] == pytest.approx(1.0) for rec in records)


def test_session_structure_in_the_records(jit, tmp_path):
    records = _sim(tmp_path, "--patient", "high_performer", "--pattern", "linear", "--seed", "2")
    assert [r["set"] for r in records] == list(range(1, 19))
    assert [r["mode"] for r in records] == ["assistive"] * 9 + ["active"] * 9
    assert [r["exercise"] for r in records[:9]] == ["abduction"] * 3 + ["flexion"] * 3 + [
        "rotation"
    ] * 3
    assert [r["pe_asked"] for r in records] == [False, False, True] * 6


def test_records_follow_the_one_column_definition(jit, tmp_path):
    """Key order and JSON types are those of physio_dsl.sim.records (the data dictionary)."""
    from physio_dsl.sim.records import columns_for

    records = _sim(tmp_path, "--episodes", "1", "--seed", "5")
    columns = columns_for(("reps", "feedback"))
    json_types = {"integer": int, "number": float, "boolean": bool, "string": str}
    for rec in records:
        assert list(rec) == [c.name for c in columns]
        for c in columns:
            if rec[c.name] is None:
                assert c.nullable
            else:
                assert type(rec[c.name]) is json_types[c.type], c.name


def test_struggling_day_baselines_sit_near_seven(jit, tmp_path):
    records = _sim(tmp_path, "--pattern", "struggling_day", "--episodes", "200", "--seed", "4")
    mean = sum(r["baseline_reps"] for r in records) / len(records)
    assert 6.9 < mean < 7.1  # 10 goal reps x 0.7, noise sd 0.5 averages out


def test_same_seed_gives_identical_bytes_and_another_seed_does_not(jit, tmp_path):
    args = ["sim", PLAN, "--policy", "random", "--episodes", "3", "--seed", "9"]
    a, b, c = tmp_path / "a.jsonl", tmp_path / "b.jsonl", tmp_path / "c.jsonl"
    assert main([*args, "--out", str(a)]) == 0
    assert main([*args, "--out", str(b)]) == 0
    assert (
        main(
            ["sim", PLAN, "--policy", "random", "--episodes", "3", "--seed", "10", "--out", str(c)]
        )
        == 0
    )
    assert a.read_bytes() == b.read_bytes()
    assert a.read_bytes() != c.read_bytes()


def test_results_do_not_depend_on_the_number_of_threads(jit, tmp_path):
    outputs = []
    for threads in ("1", "2"):
        out = tmp_path / f"t{threads}.jsonl"
        env = {**os.environ, "NUMBA_NUM_THREADS": threads}
        subprocess.run(
            [
                sys.executable,
                "-m",
                "physio_dsl",
                "sim",
                PLAN,
                "--policy",
                "heuristic",
                "--episodes",
                "50",
                "--seed",
                "5",
                "--out",
                str(out),
            ],
            check=True,
            env=env,
            capture_output=True,
        )
        outputs.append(out.read_bytes())
    assert outputs[0] == outputs[1]


def test_bad_choices_are_clear_errors(jit, tmp_path, capsys):
    assert main(["sim", PLAN, "--policy", "clever"]) == 1
    assert "neither a built-in policy" in capsys.readouterr().err
    assert main(["sim", PLAN, "--pattern", "rainy_day"]) == 1
    assert "no pattern 'rainy_day' in the plan's cohort" in capsys.readouterr().err
    assert main(["sim", str(tmp_path / "none.yaml")]) == 1
    assert "file not found" in capsys.readouterr().err
    assert main(["sim", PLAN, "--episodes", "0"]) == 2


def test_an_existing_output_survives_a_failed_run(jit, tmp_path, capsys):
    out = tmp_path / "keep.jsonl"
    out.write_text("precious\n")
    assert main(["sim", PLAN, "--policy", "clever", "--out", str(out)]) == 1
    assert out.read_text() == "precious\n"


def test_a_policy_trained_on_a_richer_state_runs_on_its_own_state(jit, tmp_path):
    from physio_dsl.agents.training import train_policy

    config = ROOT / "tests" / "data" / "valid" / "tiny_rich_q.yaml"
    outcome = train_policy(config, out=tmp_path / "tiny", progress=False, log=lambda m: None)
    records = _sim(tmp_path, "--policy", str(outcome.path), "--episodes", "1", "--seed", "3")
    assert {r["policy"] for r in records} == {"tiny_rich_q"}
    # 18 sets x 3 tolerances x 12 bins x 2 (capped): the richer state's codes, not the paper's
    assert max(r["state"] for r in records) < 18 * 3 * 12 * 2
    table = outcome.policy.q_table
    assert table is not None and table.shape == (18 * 3 * 12 * 2, 15)

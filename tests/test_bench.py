"""The bench's plain baselines: hand-computed equations, the simulator's statistics, figures."""

from __future__ import annotations

import ast
import math
import random
import warnings
from pathlib import Path

import numpy as np
import pytest

from physio_dsl.bench import plain_env, plain_numba
from physio_dsl.bench.plain_env import (
    PlainPhysioEnv,
    achieved_reps,
    avg_bin,
    baseline_reps,
    instructed_reps,
    multipliers,
    observation,
    pe_score,
    reward,
)

ROOT = Path(__file__).resolve().parent.parent
EPISODES_PER_CELL = 20_000


@pytest.mark.parametrize("module", [plain_env, plain_numba])
def test_plain_baselines_import_nothing_from_the_project(module):
    tree = ast.parse(Path(module.__file__).read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            assert node.level == 0 and not (node.module or "").startswith("physio_dsl")
        elif isinstance(node, ast.Import):
            assert not any(a.name.startswith("physio_dsl") for a in node.names)


def test_plain_env_passes_gymnasiums_checker():
    from gymnasium.utils.env_checker import check_env

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "no render modes to test" is not a failure
        check_env(PlainPhysioEnv())


def test_equations_by_hand():
    assert [instructed_reps(i) for i in range(15)] == list(range(3, 18))
    assert baseline_reps(1.0, 0.5) == 11  # half up (Python's round() would give 10)
    assert baseline_reps(1.0, -0.5) == 10
    assert baseline_reps(0.7, -0.49) == 7
    assert baseline_reps(0.6, -7.0) == 0
    # Eq. 1
    assert achieved_reps(5, 0) == 1
    assert achieved_reps(12, 10) == 10
    assert achieved_reps(8, 10) == 8
    # PE: high 1.3 / 4.4, average 1.8 / 5.5, low 2.4 / 6.0
    assert pe_score(10, 10, 1.3, 4.4) == 3.0
    assert pe_score(11, 10, 1.3, 4.4) == 4.4
    assert pe_score(12, 10, 1.8, 5.5) == pytest.approx(5.5 + 4.5 / 4)
    assert pe_score(14, 10, 2.4, 6.0) == pytest.approx(9.0)
    assert pe_score(15, 10, 2.4, 6.0) == 10.0
    assert pe_score(9, 10, 2.4, 6.0) == 2.4
    assert pe_score(7, 10, 2.4, 6.0) == pytest.approx(1.2)
    assert pe_score(5, 10, 2.4, 6.0) == 0.0
    # Eq. 2: alpha 2 below PE 2, 3 for 2..8, 2 above; clipped to [-1, 1]
    assert reward(10, 10, 3.0) == pytest.approx(1.0)
    assert reward(8, 10, 1.2) == pytest.approx(0.512 - 0.124)
    assert reward(10, 12, 0.975) == pytest.approx(0.8 * 100 / 144 - 0.2100625)
    assert reward(10, 10, 2.0) == pytest.approx(0.8 + 0.2 * (2 / 3))
    assert reward(10, 10, 8.0) == pytest.approx(0.8 + 0.2 * (1 - 25 / 3))
    assert reward(10, 10, 8.5) == -1.0
    assert reward(1, 0, 3.0) == pytest.approx(1.0)  # a baseline of 0 counts as 1
    # The paper's state: running average over the last 2 sets, % of goal, 12 bins from 30%
    assert avg_bin([]) == 7
    assert avg_bin([10]) == 7
    assert avg_bin([3]) == 0
    assert avg_bin([2]) == 0
    assert avg_bin([7, 8]) == 4
    assert avg_bin([14, 15]) == 11
    assert avg_bin([15, 16]) == 11
    assert avg_bin([10, 3, 4]) == 0
    assert observation(1, 2, [10]) == (1 * 3 + 2) * 12 + 7


def test_patterns_by_hand():
    rng = random.Random(0)
    slow = multipliers("slow_decline", rng)
    assert slow[0] == 1.0 and slow[-1] == pytest.approx(0.7) and len(slow) == 18
    rise = multipliers("linear_increase", rng)
    assert rise[0] == pytest.approx(0.9) and rise[-1] == pytest.approx(1.2)
    drops = set()
    for _ in range(500):
        m = multipliers("drastic_decline", rng)
        drop = m.index(0.6) + 1
        assert m[: drop - 1] == [1.0] * (drop - 1) and m[drop - 1 :] == [0.6] * (19 - drop)
        drops.add(drop)
    assert drops == set(range(4, 16))


def test_plain_env_episodes_by_hand():
    env = PlainPhysioEnv(noise_sd=0.0)
    obs, info = env.reset(seed=0, options={"patient": "high", "pattern": "good_day"})
    assert obs == 2 * 12 + 7 and info == {"patient": "high", "pattern": "good_day"}
    per_set = 0.8 * (10 / 12) ** 2 + 0.2 * (1 - (0.975 - 3) ** 2 / 2)  # base 12, ask 10
    total = 0.0
    for s in range(18):
        obs, r, terminated, truncated, info = env.step(7)  # 0%: 10 reps
        assert r == pytest.approx(per_set)
        assert info["achieved_reps"] == 10
        assert ("pe" in info) == ((s + 1) % 3 == 0)
        assert terminated == (s == 17) and not truncated
        total += r
    assert info["pe"] == pytest.approx(0.975)
    assert total == pytest.approx(18 * per_set)
    env.reset(options={"patient": "low", "pattern": "struggling_day"})
    obs, r, *_ = env.step(0)  # -70%: 3 reps asked, 7 possible, PE 2.4 - 2.4 * 3 / 4
    assert obs == (1 * 3 + 0) * 12 + 0
    assert r == pytest.approx(0.8 * 9 / 49 + 0.2 * (1 - (0.6 - 3) ** 2 / 2))


def test_plain_numba_is_deterministic_and_thread_independent():
    import numba

    p = np.arange(360) % 3
    k = (np.arange(360) // 3) % 6
    first = plain_numba.simulate_returns(p, k, 7)
    numba.set_num_threads(1)
    try:
        single = plain_numba.simulate_returns(p, k, 7)
    finally:
        numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    np.testing.assert_array_equal(first, single)
    assert not np.array_equal(first, plain_numba.simulate_returns(p, k, 8))
    assert np.all(first <= 18.0) and np.all(first >= -18.0)


def _project_returns(model, policy, episodes_per_cell, seed):
    from physio_dsl.sim.simulate import cell_indices, simulate_returns

    pi, ki = cell_indices(model, episodes_per_cell)
    return pi, ki, simulate_returns(model, policy, pi, ki, seed=seed)


def _cells(bundle, model, pi, ki):
    """Tolerance and pattern id of every episode of ``cell_indices``."""
    tolerance_of = {p.id: p.tolerance for p in bundle.patients}
    tolerance = [tolerance_of[p] for p in model.patient_ids]
    return [tolerance[p] for p in pi], [model.pattern_ids[k] for k in ki]


@pytest.mark.parametrize("policy, action", [("random", -1), ("fixed", 7)])
def test_plain_numba_matches_the_simulator_in_every_cell(jit, paper_bundle, policy, action):
    model = jit
    pi, ki, project = _project_returns(model, policy, EPISODES_PER_CELL, seed=11)
    tol, pat = _cells(paper_bundle, model, pi, ki)
    p = np.array([plain_numba.TOLERANCES.index(t) for t in tol])
    k = np.array([plain_numba.PATTERNS.index(x) for x in pat])
    plain = plain_numba.simulate_returns(p, k, 12, action)
    n = EPISODES_PER_CELL
    for c in range(len(project) // n):
        a, b = project[c * n : (c + 1) * n], plain[c * n : (c + 1) * n]
        se = math.sqrt(a.var() / n + b.var() / n)
        assert abs(a.mean() - b.mean()) < 4.5 * se + 1e-12, (tol[c * n], pat[c * n])


@pytest.mark.parametrize("policy, action", [("random", None), ("fixed", 7)])
def test_plain_env_matches_the_simulator(jit, paper_bundle, policy, action):
    model = jit
    per_cell = 1_200  # 21,600 sessions
    pi, ki, project = _project_returns(model, policy, per_cell, seed=13)
    tol, pat = _cells(paper_bundle, model, pi, ki)
    env = PlainPhysioEnv()
    env.reset(seed=14)
    pick = random.Random(15).randrange
    plain = np.empty(len(tol))
    for e in range(len(tol)):
        env.reset(options={"patient": tol[e], "pattern": pat[e]})
        total, done = 0.0, False
        while not done:
            _, r, done, _, _ = env.step(pick(15) if action is None else action)
            total += r
        plain[e] = total
    cells = len(project) // per_cell
    a = project.reshape(cells, per_cell)
    b = plain.reshape(cells, per_cell)
    se = math.sqrt((a.var(axis=1).sum() + b.var(axis=1).sum()) / per_cell) / cells
    assert abs(a.mean() - b.mean()) < 4.0 * se
    # each cell too, looser: 18 cells of 1,200 sessions
    cell_se = np.sqrt((a.var(axis=1) + b.var(axis=1)) / per_cell)
    assert np.all(np.abs(a.mean(axis=1) - b.mean(axis=1)) < 5.0 * cell_se + 1e-12)


def test_bench_sim_reports_every_figure_and_consistent_ratios(jit):
    from physio_dsl.bench.kernel import bench_sim, shipped_plan_path

    figures = bench_sim(shipped_plan_path(), seconds=0.1)
    rates = [
        "project_1_thread",
        "project_all_cores",
        "plain_numba_1_thread",
        "plain_numba_all_cores",
        "plain_python_env",
        "correctness_twin",
    ]
    for name in rates:
        assert figures[f"{name}_steps_per_s"] > 0
    rate = {name: figures[f"{name}_steps_per_s"] for name in rates}
    assert figures["ratio_vs_plain_python_env"] == pytest.approx(
        rate["project_all_cores"] / rate["plain_python_env"]
    )
    assert figures["ratio_vs_plain_numba_1_thread"] == pytest.approx(
        rate["project_1_thread"] / rate["plain_numba_1_thread"]
    )
    assert figures["ratio_vs_correctness_twin"] == pytest.approx(
        rate["project_all_cores"] / rate["correctness_twin"]
    )
    assert figures["rounds"] >= 5


def test_bench_sim_on_another_plan_leaves_the_plain_baselines_out(jit):
    from physio_dsl.bench.kernel import bench_sim

    figures = bench_sim(ROOT / "plans" / "strengthening.yaml", seconds=0.1)
    assert "plain_python_env_steps_per_s" not in figures
    assert "ratio_vs_plain_numba_1_thread" not in figures
    assert figures["ratio_vs_correctness_twin"] > 0


@pytest.mark.slow
def test_physio_bench_json_prints_every_section(jit, capsys):
    import json

    from physio_dsl.cli import main

    assert main(["bench", "--json", "--no-train", "--seconds", "0.1"]) == 0
    figures = json.loads(capsys.readouterr().out)
    assert set(figures) == {"sim", "jit"}
    assert figures["sim"]["ratio_vs_plain_python_env"] > 0
    assert figures["jit"]["cold_s"] > figures["jit"]["cached_s"] > 0

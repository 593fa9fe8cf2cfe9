"""Policy folders: round trips, spec mismatches and damaged files refused in words."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

from physio_dsl.agents.artifacts import load_policy, read_meta
from physio_dsl.agents.choice import choose_algorithm
from physio_dsl.agents.training import train_policy
from physio_dsl.compile.training import build_problem
from physio_dsl.errors import PhysioError
from physio_dsl.loader import load_policy_config
from physio_dsl.report.evaluation import evaluate_policy
from physio_dsl.schema import PolicyConfig
from physio_dsl.sim.session import SessionCore
from physio_dsl.sim.simulate import cell_indices, simulate_returns

from .conftest import DATA


@pytest.fixture(scope="module")
def trained(tmp_path_factory, repo) -> Path:
    out = tmp_path_factory.mktemp("policies") / "paper_q"
    train_policy(
        repo / "policies" / "paper_q.yaml",
        steps=50_000,
        out=out,
        log=lambda m: None,
        command=["physio", "train", "policies/paper_q.yaml"],
    )
    return out


def _copy(src: Path, tmp_path: Path) -> Path:
    dst = tmp_path / "copy"
    shutil.copytree(src, dst)
    return dst


def test_folder_contents_and_meta(trained) -> None:
    assert sorted(p.name for p in trained.iterdir()) == [
        "config.resolved.yaml",
        "meta.json",
        "q_table.npz",
    ]
    meta = read_meta(trained)
    assert meta["algorithm"] == "q_learning" and meta["steps"] == 50_000
    assert meta["seed"] == 0 and meta["command"][:2] == ["physio", "train"]
    assert len(meta["config_hash"]) == 64
    assert {"numpy", "numba", "python"} <= set(meta["versions"])
    assert meta["training_seconds"] > 0 and meta["final_training_reward"] > 5
    assert meta["algorithm_reason"].startswith("configured")
    assert not list(trained.parent.glob(".paper_q.*"))  # no temporary folder left behind


def test_resolved_config_is_a_valid_config_where_it_lies(trained) -> None:
    bundle = load_policy_config(trained / "config.resolved.yaml")
    assert bundle.config.algorithm.kind == "q_learning"
    assert bundle.config.algorithm.steps == 50_000
    assert bundle.train_plan is not None and bundle.train_plan.name == "paper_uniform_10.yaml"
    assert len(bundle.patients) == 3 and len(bundle.patterns) == 6


def test_round_trip_gives_the_same_policy(trained, paper) -> None:
    again = train_policy(
        load_policy_config(trained / "config.resolved.yaml"),
        out=trained.parent / "again",
        log=lambda m: None,
    )
    loaded = load_policy(trained, paper.model)
    assert loaded.kernel_name == "table"
    # deterministic per seed (NaN rows: the states never visited, the same in both)
    assert np.array_equal(loaded.q_table, again.policy.q_table, equal_nan=True)
    assert again.meta["config_hash"] == read_meta(trained)["config_hash"]
    pi, ki = cell_indices(paper.model, 20)
    a = simulate_returns(paper.model, "table", pi, ki, q_table=loaded.q_table)
    b = simulate_returns(paper.model, "table", pi, ki, q_table=again.policy.q_table)
    assert np.array_equal(a, b)


def test_mismatched_state_is_refused(trained, repo) -> None:
    rich = build_problem(repo / "policies" / "rich_q.yaml")
    with pytest.raises(PhysioError, match="different state/action spec.*state features"):
        load_policy(trained, rich.model)


def test_mismatched_actions_are_refused(trained) -> None:
    cfg = PolicyConfig.model_validate(
        {"kind": "policy", "name": "x", "actions": {"min": -0.5, "max": 0.5, "step": 0.1}}
    )
    with pytest.raises(PhysioError, match="action grid"):
        load_policy(trained, build_problem(cfg).model)


def test_other_plan_length_is_refused(trained) -> None:
    tiny = build_problem(DATA / "tiny_q.yaml")  # 2 sets: the set feature has 2 codes
    with pytest.raises(PhysioError, match="feature sizes"):
        load_policy(trained, tiny.model)


@pytest.mark.parametrize(
    ("damage", "message"),
    [
        (lambda d: (d / "meta.json").unlink(), "meta.json is missing"),
        (lambda d: (d / "meta.json").write_text("{not json"), "not valid JSON"),
        (lambda d: (d / "meta.json").write_text("[1, 2]"), "expected a JSON object"),
        (lambda d: _edit_meta(d, spec=None), "malformed field 'spec'"),
        (lambda d: _edit_meta(d, format="physio-policy/99"), "unsupported artifact format"),
        (lambda d: _edit_meta(d, algorithm="sarsa"), "unknown algorithm"),
        (lambda d: (d / "q_table.npz").unlink(), "q_table.npz: missing"),
        (lambda d: _truncate(d / "q_table.npz"), "corrupt or truncated"),
        (lambda d: (d / "q_table.npz").write_bytes(b"garbage"), "corrupt or truncated"),
        (lambda d: np.savez(d / "q_table.npz", q_table=np.zeros((3, 3))), "shape"),
        (lambda d: np.savez(d / "q_table.npz", other=np.zeros((648, 15))), "no 'q_table'"),
        (lambda d: np.savez(d / "q_table.npz", q_table=np.full((648, 15), np.nan)), "non-finite"),
        (lambda d: np.savez(d / "q_table.npz", q_table=np.array([object()] * 2)), "corrupt"),
        (
            lambda d: np.savez(
                d / "q_table.npz", q_table=np.zeros((648, 15)), state_visits=np.zeros(648)
            ),
            r"expected state_visits as 648 counts >= 0 \(int64\), got float64 \(648,\)",
        ),
        (
            lambda d: np.savez(
                d / "q_table.npz",
                q_table=np.zeros((648, 15)),
                state_visits=np.full(648, -1, dtype=np.int64),
            ),
            "expected state_visits as 648 counts",
        ),
    ],
)
def test_damaged_artifacts_are_refused_cleanly(trained, paper, tmp_path, damage, message) -> None:
    copy = _copy(trained, tmp_path)
    damage(copy)
    with pytest.raises(PhysioError, match=message):
        load_policy(copy, paper.model)


def test_not_a_folder(paper, tmp_path) -> None:
    with pytest.raises(PhysioError, match="not a policy folder"):
        load_policy(tmp_path / "nothing", paper.model)


def _edit_meta(folder: Path, **changes: object) -> None:
    meta = json.loads((folder / "meta.json").read_text())
    meta.update(changes)
    (folder / "meta.json").write_text(json.dumps(meta))


def _truncate(path: Path) -> None:
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])


def test_rewrite_replaces_atomically(trained, tmp_path) -> None:
    copy = _copy(trained, tmp_path)
    (copy / "stale.txt").write_text("old")
    train_policy(DATA / "tiny_q.yaml", out=copy, log=lambda m: None)
    assert not (copy / "stale.txt").exists()
    assert read_meta(copy)["name"] == "tiny_q"


def test_auto_chooses_by_size_and_records_why(tmp_path) -> None:
    small = choose_algorithm(
        PolicyConfig.model_validate({"kind": "policy", "name": "a"}).algorithm, 648
    )
    assert small.kind == "q_learning" and "648 codes <= tabular_max_states 20,000" in small.reason
    cfg = PolicyConfig.model_validate(
        {"kind": "policy", "name": "big", "algorithm": {"kind": "auto", "tabular_max_states": 100}}
    )
    big = choose_algorithm(cfg.algorithm, 648)
    assert big.kind == "ppo" and "> tabular_max_states 100" in big.reason
    messages: list[str] = []
    small_cfg = PolicyConfig.model_validate(
        {
            "kind": "policy",
            "name": "auto_small",
            "algorithm": {"kind": "auto", "q_learning": {"steps": 2000}},
            "train": {"plan": str(DATA / "tiny_plan.yaml")},
        }
    )
    outcome = train_policy(small_cfg, out=tmp_path / "auto", log=messages.append)
    assert outcome.meta["algorithm"] == "q_learning"
    assert outcome.meta["algorithm_configured"] == "auto"
    assert "auto: the state space has" in outcome.meta["algorithm_reason"]
    assert any("tabular Q-learning" in m and "auto:" in m for m in messages)
    config = yaml.safe_load((tmp_path / "auto" / "config.resolved.yaml").read_text())
    assert config["algorithm"]["kind"] == "q_learning"


def test_evaluate_a_loaded_table(trained, paper) -> None:
    result = evaluate_policy(paper.model, str(trained), 20)
    assert result.path == "kernel" and result.policy == "paper_q"


def test_visits_are_saved_and_unvisited_states_are_marked(trained, paper, tmp_path) -> None:
    with np.load(trained / "q_table.npz") as data:
        q, visits = data["q_table"], data["state_visits"]
    # One visit per training set-step; a state never visited keeps the initial zeros.
    assert visits.dtype == np.int64 and visits.shape == (648,) and visits.sum() == 50_000
    unvisited = visits == 0
    assert 0 < unvisited.sum() < 648
    assert (q[unvisited] == 0.0).all() and (q[~unvisited] != 0.0).any(axis=1).all()
    loaded = load_policy(trained, paper.model)
    assert np.isnan(loaded.q_table[unvisited]).all()
    assert np.array_equal(loaded.q_table[~unvisited], q[~unvisited])
    # A table saved without counts (before they were recorded): all-zero rows are unvisited.
    old = _copy(trained, tmp_path)
    np.savez(old / "q_table.npz", q_table=q)
    assert np.array_equal(load_policy(old, paper.model).q_table, loaded.q_table, equal_nan=True)


def test_a_table_that_visited_nothing_acts_as_the_heuristic(paper) -> None:
    from physio_dsl.agents.policies import BuiltinPolicy
    from physio_dsl.agents.tabular import TablePolicy
    from physio_dsl.sim.simulate import simulate_policy

    n_states, n_actions = paper.model.state.n_states, paper.model.actions.shape[0]
    blank = TablePolicy("blank", np.zeros((n_states, n_actions)), np.zeros(n_states, bool))
    assert blank.action_values(SessionCore(paper.model, 0, 0)) is None  # no values to show
    pi, ki = cell_indices(paper.model, 5)
    table = simulate_policy(paper.model, blank, pi, ki, seed=4)
    rule = simulate_policy(paper.model, BuiltinPolicy("heuristic"), pi, ki, seed=4)
    assert np.array_equal(table.action, rule.action)
    assert np.array_equal(table.returns, rule.returns)
    # Without the visited flags the same zeros are a table like any other: the first action.
    raw = simulate_policy(paper.model, TablePolicy("raw", np.zeros((n_states, n_actions))), pi, ki)
    assert (raw.action == 0).all()

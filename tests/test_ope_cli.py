"""physio ope on simulated and live logs, and physio train --from-logs with its gate."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from physio_dsl.cli import main

from .conftest import PLANS

PLAN = PLANS / "paper_uniform_10.yaml"
EPSILON = 0.1


@pytest.fixture(scope="module")
def explored_logs(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("ope") / "logs.jsonl"
    args = ["sim", str(PLAN), "--episodes", "5", "--seed", "2", "--explore", str(EPSILON)]
    assert main([*args, "--out", str(out)]) == 0
    return out


def _sessions(path: Path) -> list[list[dict]]:
    rows = [json.loads(line) for line in path.read_text().splitlines()]
    by: dict[int, list[dict]] = {}
    for r in rows:
        by.setdefault(r["episode"], []).append(r)
    return [sorted(v, key=lambda r: r["set"]) for _, v in sorted(by.items())]


def test_wis_of_the_logged_rule_matches_a_hand_computation(explored_logs, capsys):
    assert main(["ope", str(explored_logs), "--policy", "heuristic", "--json"]) == 0
    out = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    wis = next(r for r in out if r["method"] == "wis")
    assert set(wis) == {"policy", "method", "estimate", "ci_low", "ci_high", "sessions", "ess"}
    # By hand: the heuristic took its own action exactly where the logged probability is
    # the rule's own, 0.9 + 0.1/15 (the paper plan has no limits: all 15 allowed), so its
    # ratio there is 1 / that, elsewhere 0; per set, the weighted mean reward.
    own = 1 - EPSILON + EPSILON / 15
    sessions = _sessions(explored_logs)
    ratio = np.array(
        [[1 / own if abs(r["propensity"] - own) < 1e-9 else 0.0 for r in s] for s in sessions]
    )
    reward = np.array([[r["reward"] for r in s] for s in sessions])
    rho = np.cumprod(ratio, axis=1)
    expected = sum((rho[:, t] * reward[:, t]).sum() / rho[:, t].sum() for t in range(18))
    assert wis["estimate"] == pytest.approx(expected, rel=1e-12)
    assert wis["sessions"] == 90
    assert wis["ci_low"] <= wis["estimate"] <= wis["ci_high"]
    kish = min(rho[:, t].sum() ** 2 / (rho[:, t] ** 2).sum() for t in range(18))
    assert wis["ess"] == pytest.approx(kish)


def test_no_overlap_is_refused_with_a_reason(explored_logs, capsys):
    # The oracle's actions leave the heuristic's within a few sets: no logged session
    # follows it through the session.
    code = main(["ope", str(explored_logs), "--policy", "oracle", "--method", "wis"])
    err = capsys.readouterr().err
    assert code == 1
    assert "oracle wis: refused: no overlap: no logged session takes oracle's actions" in err
    assert "Traceback" not in err


def test_logs_without_propensity_support_fqe_only(tmp_path, capsys):
    logs = tmp_path / "plain.jsonl"
    assert main(["sim", str(PLAN), "--episodes", "2", "--seed", "2", "--out", str(logs)]) == 0
    capsys.readouterr()
    main(["ope", str(logs), "--policy", "heuristic", "--json"])
    captured = capsys.readouterr()
    rows = {r["method"]: r for r in map(json.loads, captured.out.splitlines())}
    assert "needs the behaviour policy's probability" in rows["wis"]["refused"]
    assert "needs the behaviour policy's probability" in rows["dr"]["refused"]
    assert "wis: no propensity logged" in captured.err and "fqe: applies" in captured.err


def test_a_live_log_is_read_and_told_what_applies(tmp_path, capsys):
    from physio_dsl.runtime.session import open_live_session

    from .test_runtime_script import drive

    log = tmp_path / "live"
    drive(open_live_session(PLAN, "P001", "average_performer", "heuristic", log))
    capsys.readouterr()
    assert main(["ope", str(log), "--policy", "fixed"]) == 1
    err = capsys.readouterr().err
    assert "1 logged session(s)" in err
    assert "fqe: no rewards logged (a live session)" in err
    assert "these logs record no rewards" in err and "Traceback" not in err


def test_unreadable_logs_are_positioned(tmp_path, capsys):
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"set": 1}\nnot json\n')
    assert main(["ope", str(bad), "--policy", "fixed"]) == 1
    err = capsys.readouterr().err
    assert "bad.jsonl:1: a logged set needs action_index" in err


def test_the_gate_refuses_a_table_ope_cannot_vouch_for(explored_logs, tmp_path, capsys):
    # 90 logged sessions are too few for the learned table's decisions to have been
    # logged in their set and state: ope refuses, so the table is not saved...
    out = tmp_path / "offline"
    args = ["train", str(PLANS.parent / "policies" / "paper_q.yaml")]
    args += ["--from-logs", str(explored_logs), "--out", str(out)]
    assert main(args) == 1
    err = capsys.readouterr().err
    assert "not saved: " in err and "--force saves it anyway" in err
    assert "dr refused (" in err
    assert not out.exists()
    # ... unless forced, and then its meta says so.
    assert main([*args, "--force"]) == 0
    meta = json.loads((out / "meta.json").read_text())
    assert meta["gate"]["passed"] is False and meta["gate"]["forced"] is True
    assert meta["logged_sessions"] == 90

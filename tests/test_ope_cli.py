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
    assert "oracle wis: refused: no overlap in these sessions: though the logs explore" in err
    assert "no logged session of 90 takes oracle's actions through set" in err
    # Where nothing weighs, the one estimator that does not need followers is named.
    assert "no estimate from the logged rewards; --method model gives oracle's value" in err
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


def test_which_estimator_to_read_is_said(explored_logs, tmp_path, capsys):
    # With propensities: fqe applies but is a model over the declared state; read dr/wis.
    main(["ope", str(explored_logs), "--policy", "heuristic", "--method", "wis"])
    err = capsys.readouterr().err
    assert "fqe: applies (a model over the declared state" in err
    assert "read dr or wis, which weigh the logged rewards" in err
    # Without them fqe is all there is, and it says so.
    logs = tmp_path / "plain.jsonl"
    assert main(["sim", str(PLAN), "--episodes", "2", "--seed", "2", "--out", str(logs)]) == 0
    capsys.readouterr()
    main(["ope", str(logs), "--policy", "heuristic", "--method", "fqe"])
    err = capsys.readouterr().err
    assert "hidden capacity; the only method here)" in err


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


# --- live logs: the plan's reward over what was counted and heard ---------------------

OPE_DATA = Path(__file__).resolve().parent / "data" / "ope"
TWO_SETS = OPE_DATA / "two_sets.yaml"
HAND_LIVE = sorted((OPE_DATA / "live").iterdir())


def _counted_reward(row: dict) -> float:
    # tests/data/ope/counted.yaml by hand: counted / goal, plus 0.2 (1 - (PE - 3)^2 / alpha)
    # with alpha 2 below PE 2, 3 up to PE 8, else 2; the sum clipped to [-1, 1].
    pe = row["reported_pe"]
    alpha = 2.0 if pe < 2 else 3.0 if pe <= 8 else 2.0
    total = row["observed_reps"] / row["goal_reps"] + 0.2 * (1 - (pe - 3) ** 2 / alpha)
    return min(max(total, -1.0), 1.0)


def test_a_hand_written_live_log_is_estimated_by_its_plans_reward(capsys):
    # Seven live sessions of P201 (no reward, no simulated field), two sets each; fixed
    # takes adjustment 0 (index 7) everywhere, so its ratio is 1 / propensity where the
    # logged index is 7, else 0. Per set, the weighted mean of the rewards by hand.
    code = main(["ope", str(TWO_SETS), *map(str, HAND_LIVE), "--policy", "fixed", "--json"])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    assert "rewards computed by the plan's reward 'counted'" in captured.err
    rows = {r["method"]: r for r in map(json.loads, captured.out.splitlines())}
    sessions = [
        [json.loads(line) for line in (folder / "session.jsonl").read_text().splitlines()]
        for folder in HAND_LIVE
    ]
    assert not any("reward" in r or "baseline_reps" in r for s in sessions for r in s)
    reward = np.array([[_counted_reward(r) for r in s] for s in sessions])
    ratio = np.array([[(r["action_index"] == 7) / r["propensity"] for r in s] for s in sessions])
    rho = np.cumprod(ratio, axis=1)
    expected = sum((rho[:, t] * reward[:, t]).sum() / rho[:, t].sum() for t in range(2))
    assert rows["wis"]["estimate"] == pytest.approx(expected, rel=1e-12)
    assert rows["wis"]["sessions"] == 7 and rows["wis"]["ess"] == pytest.approx(5.0)
    # Set 2 is followed only by the five sessions that took index 7 twice (equal weights),
    # so dr's correction there leaves the weighted mean, as wis.
    assert rows["dr"]["estimate"] == pytest.approx(expected, rel=1e-9)


def test_progress_and_fit_read_the_same_live_log(tmp_path):
    out = tmp_path / "progress"
    assert main(["progress", *map(str, HAND_LIVE), "--out", str(out)]) == 0
    patient = json.loads((out / "progress.json").read_text())["patients"][0]
    assert patient["patient"] == "P201" and len(patient["sessions"]) == 7
    counted = [
        sum(json.loads(x)["observed_reps"] for x in (f / "session.jsonl").read_text().split())
        for f in HAND_LIVE
    ]
    assert [s["counted"] for s in patient["sessions"]] == counted
    fitted = tmp_path / "fit"
    assert main(["fit", *map(str, HAND_LIVE), "--out", str(fitted), "--by", "patient"]) == 0
    doc = json.loads((fitted / "fit.json").read_text())
    assert doc["sessions_total"] == 7


def test_live_rewards_are_the_simulators_where_the_log_holds_what_it_needs(tmp_path):
    # The same plan simulated with perfect perception: the count is the reps achieved and
    # the heard score the PE, so the reward computed from a copy of the log without its
    # simulated fields is the simulator's (the compiled reward) set for set.
    from physio_dsl.loader import load_plan
    from physio_dsl.ope.logs import read_logged_sessions
    from physio_dsl.ope.rewards import plan_rewards

    logs = tmp_path / "sim.jsonl"
    args = ["sim", str(TWO_SETS), "--episodes", "4", "--seed", "5", "--explore", "0.2"]
    assert main([*args, "--out", str(logs)]) == 0
    simulated = ("reward", "reward_counted", "reward_feedback", "baseline_reps", "pe_score")
    rows = [json.loads(line) for line in logs.read_text().splitlines()]
    live = tmp_path / "live.jsonl"
    live.write_text(
        "".join(json.dumps({k: v for k, v in r.items() if k not in simulated}) + "\n" for r in rows)
    )
    bundle = load_plan(TWO_SETS)
    read = read_logged_sessions([live], 2)
    assert not read.has_reward
    computed = plan_rewards(bundle, read)
    assert computed.has_reward
    by_set = {(r["episode"], r["set"]): r["reward"] for r in rows}
    expected = [[by_set[(int(e), s + 1)] for s in range(2)] for e in read.episode]
    np.testing.assert_allclose(computed.reward, expected, rtol=1e-12)


def test_a_live_log_of_the_paper_plan_names_the_missing_field(tmp_path, capsys):
    from physio_dsl.runtime.session import open_live_session

    from .test_runtime_script import drive

    log = tmp_path / "live"
    drive(open_live_session(PLAN, "P001", "average_performer", "heuristic", log))
    capsys.readouterr()
    assert main(["ope", str(log), "--policy", "fixed", "--method", "fqe"]) == 1
    err = capsys.readouterr().err
    assert "the plan's reward 'paper_eq2' term 'reps' needs baseline_reps" in err
    assert f"{log / 'session.jsonl'}:1" in err and "Traceback" not in err


# --- bad input: a message naming the file (and line), exit 1, no traceback ------------


@pytest.mark.parametrize(
    ("name", "text", "policy", "message"),
    [
        ("missing", None, "fixed", "missing.jsonl: no such log file or folder"),
        ("corrupt", 'FIRST\n{"set": 2, "oops\n', "fixed", "corrupt.jsonl:2:12: -: not valid JSON"),
        ("empty", "", "fixed", "empty.jsonl: no logged set in these logs (empty)"),
        ("unknown", "ALL", "no_such_policy", "'no_such_policy' is neither a built-in policy"),
    ],
)
@pytest.mark.parametrize("method", [[], ["--method", "model", "--resamples", "20"]])
def test_bad_input_is_a_message(
    explored_logs, tmp_path, capsys, name, text, policy, message, method
):
    path = tmp_path / f"{name}.jsonl"
    if text is not None:
        whole = explored_logs.read_text()
        path.write_text(whole if text == "ALL" else text.replace("FIRST", whole.splitlines()[0]))
    capsys.readouterr()
    assert main(["ope", str(path), "--policy", policy, *method]) == 1
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_a_log_of_another_plan_is_refused(tmp_path, capsys):
    # The strengthening plan has 18 sets too, but 12 goal reps where the paper's has 10.
    logs = tmp_path / "strengthening.jsonl"
    args = ["sim", str(PLANS / "strengthening.yaml"), "--episodes", "1", "--seed", "1"]
    assert main([*args, "--out", str(logs)]) == 0
    capsys.readouterr()
    assert main(["ope", str(logs), "--policy", "fixed"]) == 1
    err = capsys.readouterr().err
    assert f"{logs}:1: set 1's goal is 12 reps in this log but 10 in" in err
    assert "a log of another plan?" in err and "Traceback" not in err


def test_the_gate_refuses_a_lower_bound_below_the_logged_policys(
    explored_logs, tmp_path, capsys, monkeypatch
):
    # ope vouches for the table, but with a lower bound below the logged policy's own:
    # not saved unless forced. (The estimate is pinned so that only the comparison is
    # tested; the estimators are tested above and in test_ope_estimators.py.)
    from physio_dsl.ope import offline
    from physio_dsl.ope.evaluate import Estimate

    returns = [sum(r["reward"] for r in s) for s in _sessions(explored_logs)]
    low = min(returns) - 1.0  # below any bootstrap bound of the logged returns

    def pinned(method, c, **_):
        return Estimate(c.name, method, low + 0.5, low, low + 1.0, c.reward.shape[0], 9.0)

    monkeypatch.setattr(offline, "estimate", pinned)
    out = tmp_path / "offline"
    args = ["train", str(PLANS.parent / "policies" / "paper_q.yaml")]
    args += ["--from-logs", str(explored_logs), "--out", str(out)]
    assert main(args) == 1
    err = capsys.readouterr().err
    assert f"not saved: its lower bound {low:.3f} is below the logged policy's" in err
    assert not out.exists() and "Traceback" not in err
    assert main([*args, "--force"]) == 0
    gate = json.loads((out / "meta.json").read_text())["gate"]
    assert gate["passed"] is False and gate["forced"] is True
    assert gate["ci_low"] == pytest.approx(low) and gate["behaviour_ci_low"] > low


def test_train_from_live_logs_uses_the_configs_reward_over_what_was_logged(tmp_path, capsys):
    # The hand-written live logs, rewarded by the config's counted.yaml: the gate's
    # logged policy is the judged half (every other session from the second), whose mean
    # return is computed by hand from the files.
    out = tmp_path / "offline"
    args = ["train", str(OPE_DATA / "two_sets_q.yaml"), "--out", str(out), "--force"]
    for folder in HAND_LIVE:
        args += ["--from-logs", str(folder)]
    assert main(args) == 0, capsys.readouterr().err
    meta = json.loads((out / "meta.json").read_text())
    assert meta["logged_sessions"] == 7 and meta["learned_from_sessions"] == 4
    judged = HAND_LIVE[1::2]
    returns = [
        sum(map(_counted_reward, map(json.loads, (f / "session.jsonl").read_text().split())))
        for f in judged
    ]
    assert meta["gate"]["behaviour"] == pytest.approx(sum(returns) / len(returns), rel=1e-12)


def test_the_refusal_counts_the_sessions_that_follow_the_candidate(explored_logs, capsys):
    # fixed takes adjustment 0 (index 7) at every set of the paper plan (no limits): the
    # sessions following it through set t are those logged with index 7 at sets 1..t.
    code = main(["ope", str(explored_logs), "--policy", "fixed", "--method", "wis"])
    err = capsys.readouterr().err
    assert code == 1
    own = np.array([[r["action_index"] == 7 for r in s] for s in _sessions(explored_logs)])
    follows = np.cumprod(own, axis=1).sum(axis=0)
    last = int(np.argmax(follows == 0)) + 1
    counts = ", ".join(str(int(k)) for k in follows[:last])
    assert f"no logged session of 90 takes fixed's actions through set {last} (of 18)" in err
    assert f"through sets {', '.join(map(str, range(1, last + 1)))}: {counts};" in err
    assert "had a logged probability of at least 0.0067" in err


def test_the_candidates_overlap_with_the_logs_is_printed(explored_logs, capsys):
    # fixed's action is index 7 at every set: by hand, the share of logged sets with it,
    # and the last set through which some session has had it at every set so far.
    main(["ope", str(explored_logs), "--policy", "fixed", "--method", "wis"])
    err = capsys.readouterr().err
    own = np.array([[r["action_index"] == 7 for r in s] for s in _sessions(explored_logs)])
    through = int((np.cumprod(own, axis=1).sum(axis=0) > 0).sum())
    assert (
        f"fixed's overlap with the logs: its action is the logged one at {own.mean():.0%} "
        f"of {own.size} decisions; some session follows it through set {through} of 18 "
        "(0 of 90 through every set)" in err
    )


def test_the_resamples_help_says_the_defaults_the_estimators_use() -> None:
    from physio_dsl.cli.ope import RESAMPLES_HELP
    from physio_dsl.ope.evaluate import RESAMPLES
    from physio_dsl.ope.model import MODEL_RESAMPLES

    assert f"default: {RESAMPLES}; model: {MODEL_RESAMPLES} refits" in RESAMPLES_HELP

"""Exploration within the safety limits, and the logged probability of every action."""

from __future__ import annotations

import dataclasses
import json

import pytest

from physio_dsl.cli import main
from physio_dsl.compile import compile_model
from physio_dsl.loader import load_plan
from physio_dsl.schema import paper_reward
from physio_dsl.sim.simulate import cell_indices, simulate
from physio_dsl.twins.exploration import action_probabilities
from physio_dsl.twins.model import instructed_reps
from physio_dsl.twins.safety import shield_set

from .conftest import PLANS

PAIN = {-1: None, 0: "none", 1: "mentioned", 2: "strong"}


def test_probabilities_by_hand():
    # 15 actions, all allowed, epsilon 0.1: the rule's own 0.9 + 0.1/15, the others 0.1/15.
    probs = action_probabilities([True] * 15, 7, 0.1)
    assert probs[7] == pytest.approx(0.9 + 0.1 / 15)
    assert probs[0] == pytest.approx(0.1 / 15)
    assert sum(probs) == pytest.approx(1.0)
    # Only actions 2, 3, 4 allowed and the rule asks for 9 (the shield will change it):
    # 9 keeps 0.7, each allowed one gets 0.3 / 3, the rest nothing.
    allowed = [b in (2, 3, 4) for b in range(10)]
    probs = action_probabilities(allowed, 9, 0.3)
    assert probs[9] == pytest.approx(0.7)
    assert probs[3] == pytest.approx(0.1)
    assert probs[0] == 0.0
    # The random policy: (1 - eps)/n for every action, plus eps/k for the allowed ones.
    probs = action_probabilities(allowed, 0, 0.3, uniform=True)
    assert probs[0] == pytest.approx(0.07)
    assert probs[2] == pytest.approx(0.07 + 0.1)
    # Nothing allowed: nothing to explore.
    assert action_probabilities([False] * 4, 1, 0.5) == [0.0, 1.0, 0.0, 0.0]


def _heuristic(grid, current, goal, ins, seen, heard):
    # The heuristic rule as the policy catalogue states it (docs/policies).
    def nearest(fraction):
        best = 0
        for i, a in enumerate(grid):
            if abs(a - fraction) < abs(grid[best] - fraction) - 1e-12:
                best = i
        return best

    if seen < ins:
        return nearest(seen / goal - 1.0)
    if heard is not None and heard >= 6.0:
        return max(current - 1, 0)
    if heard is not None and heard <= 2.0:
        return min(current + 1, len(grid) - 1)
    return current


@pytest.mark.parametrize("policy", ["heuristic", "fixed", "random"])
def test_logged_propensity_equals_the_twin(policy):
    bundle = load_plan(PLANS / "strengthening.yaml")
    plan = bundle.plan
    base = compile_model(plan, bundle.patients, bundle.patterns, paper_reward())
    epsilon = 0.3
    model = dataclasses.replace(base, explore=epsilon)
    pi, ki = cell_indices(model, 2)
    result = simulate(model, policy, pi, ki, seed=5)
    grid = [float(a) for a in model.actions]
    goals = plan.goal_per_set()
    zero = min(range(len(grid)), key=lambda i: (abs(grid[i]), i))
    explored = 0
    for e in range(result.n_episodes):
        chosen = zero
        for s in range(model.session.n_sets):
            ins = [int(v) for v in result.instructed[e, :s]]
            seen = [int(v) for v in result.observed[e, :s]]
            heard = [None if v != v else float(v) for v in result.reported[e, :s]]
            pains = [PAIN[int(v)] for v in result.pain[e, :s]]
            allowed = []
            for a in grid:
                asked = instructed_reps(goals[s], a)
                reps = shield_set(plan.safety, plan, s, asked, ins, seen, heard, pains)[0]
                allowed.append(reps == asked)
            taken = int(result.action[e, s])
            probs = action_probabilities(allowed, chosen, epsilon, uniform=policy == "random")
            where = (policy, e, s)
            assert result.propensity[e, s] == pytest.approx(probs[taken], rel=1e-12), where
            assert probs[taken] > 0.0, where
            if policy != "random" and taken != chosen:
                explored += 1
            if policy == "heuristic":  # the rule goes on from the action taken
                got_heard = result.reported[e, s]
                chosen = _heuristic(
                    grid,
                    taken,
                    goals[s],
                    int(result.instructed[e, s]),
                    int(result.observed[e, s]),
                    None if got_heard != got_heard else float(got_heard),
                )
    if policy != "random":
        assert explored > 0


def test_no_exploration_draws_nothing(jit):
    # Exploration off: the same sessions as before, and the records have no propensity.
    model = jit
    pi, ki = cell_indices(model, 3)
    plain = simulate(model, "heuristic", pi, ki, seed=4)
    assert "propensity" not in next(plain.records())
    explored = simulate(dataclasses.replace(model, explore=0.2), "heuristic", pi, ki, seed=4)
    rec = next(explored.records())
    assert set(rec) - set(next(plain.records())) == {"propensity"}
    # The patients are the same (their own stream), the actions are not all the same.
    assert (explored.baseline == plain.baseline).all()
    assert (explored.action != plain.action).any()


def test_sim_explore_option_logs_propensity(tmp_path, jit):
    out = tmp_path / "x.jsonl"
    args = ["sim", str(PLANS / "paper_uniform_10.yaml"), "--episodes", "2", "--seed", "1"]
    assert main([*args, "--explore", "0.5", "--out", str(out)]) == 0
    rows = [json.loads(line) for line in out.read_text().splitlines()]
    assert all(0.0 < r["propensity"] <= 1.0 for r in rows)
    own = 0.5 + 0.5 / 15
    assert {round(r["propensity"], 9) for r in rows} <= {round(own, 9), round(0.5 / 15, 9)}


@pytest.mark.parametrize(
    ("explore", "message"),
    [
        ("{epsilon: 0}", "explore.epsilon: must be more than 0.0, got 0"),
        ("{epsilon: 1.5}", "explore.epsilon: must be at most 1.0, got 1.5"),
        ("{eps: 0.1}", "explore.eps: unknown field 'eps'; did you mean 'epsilon'?"),
    ],
)
def test_plan_explore_errors_are_positioned(tmp_path, capsys, explore, message):
    text = (PLANS / "paper_uniform_10.yaml").read_text()
    text = text.replace("evaluate:\n", f"explore: {explore}\nevaluate:\n", 1)
    text = text.replace("../patients", str(PLANS.parent / "patients"))
    path = tmp_path / "plan.yaml"
    path.write_text(text)
    assert main(["validate", str(path)]) == 1
    err = capsys.readouterr().err
    line = text.splitlines().index(f"explore: {explore}") + 1
    assert f"plan.yaml:{line}:" in err
    assert message in err


def test_a_live_session_explores_and_logs_each_probability(tmp_path):
    from physio_dsl.runtime.session import open_live_session

    from .test_runtime_script import PLAN, drive

    log = tmp_path / "live"
    args = (PLAN, "P001", "average_performer", "heuristic", log)
    drive(open_live_session(*args, explore=0.3))
    rows = [json.loads(line) for line in (log / "session.jsonl").read_text().splitlines()]
    # The paper plan has no limits: all 15 actions are allowed, so the rule's own action
    # has 0.7 + 0.3 / 15 = 0.72 and any other 0.3 / 15 = 0.02; a person's set has none.
    policy_sets = [r["propensity"] for r in rows if r["source"] == "policy"]
    assert {round(p, 12) for p in policy_sets} == {0.72, 0.02}
    assert all(r["propensity"] is None for r in rows if r["source"] == "wizard")
    assert json.loads((log / "session.json").read_text())["explore"] == 0.3
    # Resumed on the same log, the replay draws the same exploration and adds nothing.
    before = (log / "session.jsonl").read_bytes()
    session = open_live_session(*args, explore=0.3)
    assert session.resumed and (log / "session.jsonl").read_bytes() == before

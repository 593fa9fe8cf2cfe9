"""Perception in the loop: declared rep-count and exertion-score errors feed the policies."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.stats import binom, norm

from physio_dsl.agents.qlearning import train_q_learning
from physio_dsl.cli import main
from physio_dsl.compile import compile_model
from physio_dsl.compile.training import build_problem
from physio_dsl.kernels.belief_math import counted_likelihood, heard_likelihood
from physio_dsl.kernels.rng import stream_state
from physio_dsl.kernels.sensing import observe_reps, report_pe
from physio_dsl.loader import load_plan
from physio_dsl.schema import PerceptionSpec, PolicyConfig
from physio_dsl.schema.policy import QLearningSettings
from physio_dsl.sim.perception_agreement import PAPER_AGREEMENT, pe_agreement
from physio_dsl.sim.simulate import cell_indices, simulate, simulate_policy
from physio_dsl.twins.qlearning import q_learning

ROOT = Path(__file__).resolve().parent.parent
PAPER_SENSING = ROOT / "plans" / "perception" / "paper_uniform_10_paper_sensing.yaml"
PESSIMISTIC = ROOT / "plans" / "perception" / "paper_uniform_10_pessimistic_sensing.yaml"
POLICIES = ("fixed", "random", "heuristic", "oracle")


def _model(bundle, perception):
    b = bundle
    return compile_model(b.plan, b.patients, b.patterns, b.reward, perception=perception)


@pytest.mark.parametrize("spec", [None, PerceptionSpec(pe={"round": False})])
def test_perfect_perception_sees_the_truth_and_changes_nothing(jit, paper_bundle, spec):
    plain = _model(paper_bundle, None)
    model = _model(paper_bundle, spec)
    pi, ki = cell_indices(model, 20)
    for policy in POLICIES:
        a = simulate(plain, policy, pi, ki, seed=7)
        b = simulate(model, policy, pi, ki, seed=7)
        for name in ("action", "instructed", "achieved", "pe", "reward", "state", "observed"):
            assert np.array_equal(getattr(a, name), getattr(b, name)), (policy, name)
        assert np.array_equal(b.observed, b.achieved)
        asked = b.asked == 1
        assert np.array_equal(b.reported[asked], b.pe[asked])
        assert np.isnan(b.reported[~asked]).all()


def test_patients_are_the_same_with_and_without_perception_error(jit, paper_bundle):
    """Perception draws from its own stream: baselines (and a blind policy) are unchanged."""
    noisy = _model(paper_bundle, PerceptionSpec.model_validate(_pessimistic()))
    plain = _model(paper_bundle, None)
    pi, ki = cell_indices(plain, 30)
    for policy in POLICIES:
        a, b = simulate(plain, policy, pi, ki, seed=2), simulate(noisy, policy, pi, ki, seed=2)
        assert np.array_equal(a.baseline, b.baseline)
    fixed_a, fixed_b = simulate(plain, "fixed", pi, ki, 2), simulate(noisy, "fixed", pi, ki, 2)
    assert np.array_equal(fixed_a.returns, fixed_b.returns)  # reward uses the true reps and PE
    heuristic = simulate(noisy, "heuristic", pi, ki, seed=2)
    assert not np.array_equal(heuristic.observed, heuristic.achieved)
    assert not np.array_equal(heuristic.action, simulate(plain, "heuristic", pi, ki, 2).action)


def _pessimistic() -> dict:
    return load_plan(PESSIMISTIC).plan.evaluate.perception.model_dump()


def test_observed_reps_match_the_declared_miss_and_extra_rates(jit, paper_bundle):
    spec = PerceptionSpec(reps={"miss_rate": 0.15})
    model = _model(paper_bundle, spec)
    pi, ki = cell_indices(model, 300)
    r = simulate(model, "heuristic", pi, ki, seed=3)
    assert (r.observed <= r.achieved).all()
    n = r.achieved.sum()
    missed = (r.achieved - r.observed).sum() / n
    assert abs(missed - 0.15) < 4 * math.sqrt(0.15 * 0.85 / n)
    # Per-set counts follow Binomial(achieved, 0.85): the mean and variance at 10 reps.
    ten = r.achieved == 10
    assert abs(r.observed[ten].mean() - 8.5) < 0.05
    assert abs(r.observed[ten].var() - 10 * 0.15 * 0.85) < 0.1

    model = _model(paper_bundle, PerceptionSpec(reps={"extra_rate": 0.3}))
    r = simulate(model, "fixed", pi, ki, seed=3)
    extra = r.observed - r.achieved
    assert set(np.unique(extra)) == {0, 1}
    assert abs(extra.mean() - 0.3) < 4 * math.sqrt(0.3 * 0.7 / extra.size)


def test_reported_pe_matches_the_declared_bias_spread_and_unrecognised_rate(jit, paper_bundle):
    spec = PerceptionSpec(pe={"bias": 0.5, "sd": 0.8, "round": False, "unrecognised_rate": 0.2})
    model = _model(paper_bundle, spec)
    pi, ki = cell_indices(model, 400)
    r = simulate(model, "fixed", pi, ki, seed=4)
    asked = r.asked == 1
    heard = ~np.isnan(r.reported)
    assert not (heard & ~asked).any()  # nothing is heard when the robot did not ask
    n = asked.sum()
    assert abs(1 - heard.sum() / n - 0.2) < 4 * math.sqrt(0.2 * 0.8 / n)
    # Away from the ends of the scale clipping does not bite: the error is N(0.5, 0.8).
    mid = heard & (r.pe >= 3.0) & (r.pe <= 7.0)
    err = r.reported[mid] - r.pe[mid]
    assert mid.sum() > 2000
    assert abs(err.mean() - 0.5) < 4 * 0.8 / math.sqrt(mid.sum())
    assert abs(err.std() - 0.8) < 0.03
    assert ((r.reported[heard] >= 0) & (r.reported[heard] <= 10)).all()

    rounded = simulate(_model(paper_bundle, PerceptionSpec(pe={"sd": 1.0})), "fixed", pi, ki, 4)
    values = rounded.reported[~np.isnan(rounded.reported)]
    assert np.array_equal(values, np.round(values))


def test_paper_like_error_reproduces_the_papers_agreement_figures():
    """The shipped paper-like error, against the paper's GPT-4 figures and a closed form."""
    spec = load_plan(PAPER_SENSING).plan.evaluate.perception
    assert spec is not None
    got = pe_agreement(spec, draws_per_label=10_000)
    b, sd = spec.pe.bias, spec.pe.sd
    # Round half up: the score is off by k when the error lies in [k - 0.5, k + 0.5).
    exact = norm.cdf((0.5 - b) / sd) - norm.cdf((-0.5 - b) / sd)
    within = norm.cdf((1.5 - b) / sd) - norm.cdf((-1.5 - b) / sd)
    assert got.exact == pytest.approx(exact, abs=0.01)
    assert got.within_one == pytest.approx(within, abs=0.01)
    assert got.mean_difference == pytest.approx(b, abs=0.02)
    # The paper: 94% within +-1 and a mean 0.58 higher. Its 48% exact is out of reach of
    # any rounded Gaussian error with that mean (at most about 42%): docs/perception.md.
    assert got.within_one == pytest.approx(PAPER_AGREEMENT.within_one, abs=0.01)
    assert got.mean_difference == pytest.approx(PAPER_AGREEMENT.mean_difference, abs=0.02)
    assert 0.39 < got.exact < PAPER_AGREEMENT.exact
    # The same error in the policy trained with it.
    config = build_problem(ROOT / "policies" / "paper_q_sensing.yaml").config
    assert config.train.perception == spec


@pytest.mark.parametrize("achieved", [0, 1, 6, 12])
def test_belief_rep_likelihood_is_the_sampled_distribution(achieved):
    miss, extra = 0.2, 0.3
    probs = [counted_likelihood(o, achieved, miss, extra) for o in range(achieved + 2)]
    assert sum(probs) == pytest.approx(1.0, abs=1e-12)
    expected = [
        (1 - extra) * binom.pmf(o, achieved, 1 - miss)
        + extra * binom.pmf(o - 1, achieved, 1 - miss)
        for o in range(achieved + 2)
    ]
    np.testing.assert_allclose(probs, expected, atol=1e-12)
    rng = np.uint64(stream_state(np.uint64(1), np.uint64(achieved), np.uint64(3)))
    counts = np.zeros(achieved + 2)
    for _ in range(20_000):
        rng, o = observe_reps(rng, achieved, miss, extra)
        rng = np.uint64(rng)
        counts[o] += 1
    np.testing.assert_allclose(counts / counts.sum(), probs, atol=0.015)


@pytest.mark.parametrize("pe", [0.0, 2.4, 3.0, 5.5, 9.7])
def test_belief_pe_likelihood_is_the_sampled_distribution(pe):
    bias, sd = 0.58, 1.1
    probs = np.array([heard_likelihood(float(k), pe, bias, sd, 1) for k in range(11)])
    assert probs.sum() == pytest.approx(1.0, abs=1e-12)
    rng = np.uint64(stream_state(np.uint64(2), np.uint64(0), np.uint64(3)))
    counts = np.zeros(11)
    for _ in range(20_000):
        rng, heard = report_pe(rng, pe, True, bias, sd, 1, 0.0)
        rng = np.uint64(rng)
        counts[int(heard)] += 1
    np.testing.assert_allclose(counts / counts.sum(), probs, atol=0.015)
    # Unrounded scores: a density inside the scale that integrates with the end masses to 1.
    grid = np.linspace(0.0, 10.0, 20_001)[1:-1]
    dens = np.array([heard_likelihood(float(x), pe, bias, sd, 0) for x in grid])
    ends = heard_likelihood(0.0, pe, bias, sd, 0) + heard_likelihood(10.0, pe, bias, sd, 0)
    assert dens.sum() * (grid[1] - grid[0]) + ends == pytest.approx(1.0, abs=1e-3)


def test_belief_uses_the_declared_error_and_still_beats_the_heuristic(jit, paper_bundle):
    from physio_dsl.agents.belief import BeliefPolicy
    from physio_dsl.agents.policies import BuiltinPolicy

    model = _model(paper_bundle, PerceptionSpec.model_validate(_pessimistic()))
    pi, ki = cell_indices(model, 12)
    belief = simulate_policy(model, BeliefPolicy(model), pi, ki, seed=1)
    heuristic = simulate_policy(model, BuiltinPolicy("heuristic"), pi, ki, seed=1)
    assert belief.returns.mean() > heuristic.returns.mean() + 1.0
    # Told that its perception is perfect while it is not, the same policy does worse.
    blind = simulate_policy(model, _BlindBelief(_model(paper_bundle, None)), pi, ki, seed=1)
    assert np.array_equal(blind.baseline, belief.baseline)
    assert belief.returns.mean() > blind.returns.mean()


class _BlindBelief:
    """The belief policy told perception is perfect while it is not."""

    name = "blind_belief"
    kernel_name = None
    q_table = None

    def __init__(self, plain_model) -> None:
        from physio_dsl.agents.belief import BeliefPolicy

        self.plain = plain_model
        self.inner = BeliefPolicy(plain_model)

    def act(self, core) -> int:
        noisy = core.model
        core.model = self.plain
        try:
            return self.inner.act(core)
        finally:
            core.model = noisy


def test_q_learning_with_perception_error_matches_the_twin_and_is_deterministic(jit):
    paper = build_problem(None)
    spec = PerceptionSpec.model_validate(_pessimistic())
    model = compile_model(
        paper.plan.plan, paper.patients, paper.patterns, paper.reward, perception=spec
    )
    settings = QLearningSettings(
        steps=3000, gamma=0.9, epsilon={"start": 1.0, "end": 0.1, "decay_fraction": 0.6}
    )
    fast = train_q_learning(model, settings, seed=5)
    slow = q_learning(
        paper.plan.plan,
        paper.patients,
        paper.patterns,
        paper.reward,
        steps=3000,
        gamma=0.9,
        learning_rate=None,
        min_learning_rate=0.0,
        eps_start=1.0,
        eps_end=0.1,
        decay_fraction=0.6,
        seed=5,
        perception=spec,
    )
    np.testing.assert_allclose(fast.q_table, slow, rtol=0, atol=1e-12)
    again = train_q_learning(model, settings, seed=5)
    assert np.array_equal(fast.q_table, again.q_table)
    perfect = train_q_learning(paper.model, settings, seed=5)
    assert not np.array_equal(fast.q_table, perfect.q_table)


def test_training_with_perception_error_end_to_end(tmp_path, capsys, jit):
    """physio train with train.perception, then physio eval on a plan that declares it."""
    import yaml

    config = PolicyConfig.model_validate(
        {
            "kind": "policy",
            "name": "tiny_sensing",
            "algorithm": {"kind": "q_learning", "steps": 20_000},
            "train": {
                "plan": str(ROOT / "plans" / "paper_uniform_10.yaml"),
                "perception": _pessimistic(),
            },
        }
    )
    path = tmp_path / "tiny_sensing.yaml"
    path.write_text(yaml.safe_dump(config.model_dump(mode="json", exclude_none=True)))
    out = tmp_path / "trained"
    assert main(["train", str(path), "--out", str(out), "--json"]) == 0
    meta = json.loads(capsys.readouterr().out)
    resolved = yaml.safe_load((out / "config.resolved.yaml").read_text())
    assert resolved["train"]["perception"] == _pessimistic()
    # The same config without perception error hashes differently (a different policy).
    plain = tmp_path / "plain.yaml"
    data = config.model_dump(mode="json", exclude_none=True)
    del data["train"]["perception"]
    plain.write_text(yaml.safe_dump(data))
    assert main(["train", str(plain), "--out", str(tmp_path / "plain"), "--json"]) == 0
    plain_meta = json.loads(capsys.readouterr().out)
    assert (
        "perception"
        not in yaml.safe_load((tmp_path / "plain" / "config.resolved.yaml").read_text())["train"]
    )
    assert plain_meta["config_hash"] != meta["config_hash"]
    assert main(["eval", str(PESSIMISTIC), "--policy", str(out), "--episodes", "20", "--json"]) == 0
    noisy = json.loads(capsys.readouterr().out)
    assert noisy["perception"] == _pessimistic()
    assert (
        main(
            [
                "eval",
                str(PESSIMISTIC),
                "--policy",
                str(out),
                "--episodes",
                "20",
                "--perception-off",
                "--json",
            ]
        )
        == 0
    )
    off = json.loads(capsys.readouterr().out)
    assert off["perception"] is None
    assert off["mean_episode_reward"] != noisy["mean_episode_reward"]
    assert (
        main(
            [
                "eval",
                str(ROOT / "plans" / "paper_uniform_10.yaml"),
                "--policy",
                str(out),
                "--episodes",
                "20",
                "--json",
            ]
        )
        == 0
    )
    base = json.loads(capsys.readouterr().out)
    assert base["mean_episode_reward"] == off["mean_episode_reward"]


def test_sim_records_carry_what_the_robot_perceived(tmp_path, jit):
    def run(plan: Path, name: str) -> list[dict]:
        out = tmp_path / name
        assert (
            main(
                [
                    "sim",
                    str(plan),
                    "--policy",
                    "heuristic",
                    "--episodes",
                    "4",
                    "--seed",
                    "9",
                    "--out",
                    str(out),
                ]
            )
            == 0
        )
        return [json.loads(line) for line in out.read_text().splitlines()]

    perfect = run(ROOT / "plans" / "paper_uniform_10.yaml", "perfect.jsonl")
    for rec in perfect:
        assert rec["observed_reps"] == rec["achieved_reps"]
        assert rec["reported_pe"] == (rec["pe_score"] if rec["pe_asked"] else None)
    noisy = run(PESSIMISTIC, "noisy.jsonl")
    assert [r["baseline_reps"] for r in noisy] == [r["baseline_reps"] for r in perfect]
    assert any(r["observed_reps"] != r["achieved_reps"] for r in noisy)
    assert all(r["reported_pe"] is None for r in noisy if not r["pe_asked"])
    heard = [r for r in noisy if r["reported_pe"] is not None]
    assert heard and all(float(r["reported_pe"]).is_integer() for r in heard)
    assert any(r["pe_asked"] and r["reported_pe"] is None for r in noisy)  # not understood
    again = run(PESSIMISTIC, "again.jsonl")
    assert again == noisy  # the same seed, the same perception

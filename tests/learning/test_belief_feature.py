"""The belief_capacity state feature against a posterior computed by hand.

The reference below writes the shipped patterns' curves and the rounded-Gaussian
likelihood out in plain Python (no package code but the pydantic profiles it reads the
anchors from), so a wrong hypothesis set, prior, censoring or bin shows up as a digit that
differs from what the kernels give the robot.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from physio_dsl.compile import compile_model
from physio_dsl.compile.training import build_problem
from physio_dsl.schema.policy import BeliefCapacityFeature, StateSpec
from physio_dsl.sim.session import SessionCore
from physio_dsl.sim.simulate import simulate

from .naive import naive_interval

FEATURE = {"kind": "belief_capacity", "low_pct": 50, "high_pct": 130, "bin_pct": 5}
N_SETS = 18
GOAL = 10


def _curves() -> dict[str, list[list[float]]]:
    """Each shipped pattern's hypotheses as per-set multipliers (docs/model.md shapes)."""
    ramp = [(s - 1) / 17 for s in range(1, N_SETS + 1)]
    return {
        "linear": [[1.0] * N_SETS],
        "good_day": [[1.2] * N_SETS],
        "struggling_day": [[0.7] * N_SETS],
        "linear_increase": [[0.9 + 0.3 * r for r in ramp]],
        "slow_decline": [[1.0 - 0.3 * r for r in ramp]],
        # at goal until the drop set (4..15, uniform), 60% from it on
        "drastic_decline": [
            [1.0 if s < drop else 0.6 for s in range(1, N_SETS + 1)] for drop in range(4, 16)
        ],
    }


def _p_interval(lo: int, hi: int, open_top: bool, mu: float, sd: float) -> float:
    def cdf(x: float) -> float:
        return 0.5 * math.erfc(-(x - mu) / (sd * math.sqrt(2.0)))

    upper = 1.0 if open_top else cdf(hi + 0.5)
    lower = 0.0 if lo <= 0 else cdf(lo - 0.5)
    return upper - lower


def reference_digit(core: SessionCore, patient, sd: float, curves, capacity: float = 1.0) -> int:
    """The feature's code before ``core.t``, by hand (a course's day at ``capacity``)."""
    profile = {
        "under1": patient.pe.under_1rep,
        "over1": patient.pe.over_1rep,
        "saturation": patient.pe.saturation_reps,
        "optimal": patient.pe.optimal,
    }
    jmax = 60
    weights = []
    means = []
    for rows in curves.values():
        for m in rows:
            w = 1.0 / (len(curves) * len(rows))
            for s in range(core.t):
                heard = not math.isnan(core.reported[s])
                ok = naive_interval(
                    int(core.instructed[s]),
                    int(core.observed[s]),
                    heard,
                    float(core.reported[s]) if heard else 0.0,
                    profile,
                    jmax,
                )
                w *= _p_interval(ok[0], ok[-1], ok[-1] == jmax, GOAL * m[s] * capacity, sd)
            weights.append(w)
            means.append(GOAL * m[core.t] * capacity)
    mean = float(np.dot(weights, means) / np.sum(weights))
    pct = 100.0 * mean / GOAL
    return min(max(math.floor((pct - 50.0) / 5.0 + 1e-9), 0), 15)


@pytest.fixture(scope="module")
def belief_model():
    problem = build_problem(None)
    state = StateSpec.model_validate(
        {"features": [{"kind": "set"}, {"kind": "tolerance"}, FEATURE]}
    )
    model = compile_model(
        problem.plan.plan, problem.patients, problem.patterns, problem.reward, state
    )
    return problem, model


def test_digit_is_the_hand_computed_posterior_mean(belief_model) -> None:
    problem, model = belief_model
    curves = _curves()
    assert list(curves) == list(model.pattern_ids) or set(curves) == set(model.pattern_ids)
    checked = 0
    for p, patient in enumerate(problem.patients):
        for k in range(len(model.pattern_ids)):
            core = SessionCore(model, p, k, seed=3, episode=7 * p + k)
            while not core.done:
                digit = core.features()["belief_capacity"]
                assert digit == reference_digit(core, patient, core.noise_sd, curves), (
                    f"patient {patient.id}, pattern {model.pattern_ids[k]}, set {core.t + 1}"
                )
                checked += 1
                core.step(core.choose("heuristic"))
    assert checked == 3 * 6 * N_SETS


@pytest.mark.parametrize("capacity", [0.8, 1.15])
def test_a_courses_capacity_scale_enters_the_posterior_by_hand(belief_model, capacity) -> None:
    """In a course the day's capacity scale multiplies every hypothesis' baselines."""
    problem, model = belief_model
    curves = _curves()
    for p, patient in enumerate(problem.patients):
        for k in (0, 3, 5):
            core = SessionCore(model, p, k, seed=4, episode=k, capacity=capacity)
            while not core.done:
                digit = core.features()["belief_capacity"]
                assert digit == reference_digit(core, patient, core.noise_sd, curves, capacity)
                core.step(core.choose("heuristic"))
    core = SessionCore(model, 0, 0, seed=0, episode=0, capacity=capacity)
    assert core.features()["belief_capacity"] == (96.67 * capacity - 50) // 5  # the prior


def test_first_set_is_the_prior_mean(belief_model) -> None:
    """Before anything is seen: (1.0 + 1.2 + 0.7 + 0.9 + 1.0 + 1.0) / 6 = 0.9667 -> 95-100%."""
    _, model = belief_model
    core = SessionCore(model, 0, 0, seed=0, episode=0)
    assert core.features()["belief_capacity"] == (96.67 - 50) // 5


def test_batch_kernel_and_stepped_session_give_the_same_states(belief_model) -> None:
    """The batch kernel updates the posterior set by set; SessionCore recomputes it."""
    _, model = belief_model
    rng = np.random.default_rng(0)
    table = rng.normal(size=(model.state.n_states, model.actions.shape[0]))
    patients = np.repeat(np.arange(3), 6)
    patterns = np.tile(np.arange(6), 3)
    capacity = rng.uniform(0.8, 1.2, patients.shape[0])  # a course's days; 1.0 elsewhere
    capacity[::3] = 1.0
    sim = simulate(model, "table", patients, patterns, seed=5, q_table=table, capacity=capacity)
    for e in range(patients.shape[0]):
        core = SessionCore(
            model, int(patients[e]), int(patterns[e]), seed=5, episode=e, capacity=capacity[e]
        )
        while not core.done:
            assert core.state() == sim.state[e, core.t]
            core.step(int(np.argmax(table[core.state()])))


def test_feature_validation() -> None:
    with pytest.raises(ValueError, match="whole number"):
        BeliefCapacityFeature.model_validate({**FEATURE, "bin_pct": 7})
    with pytest.raises(ValueError, match="above low_pct"):
        BeliefCapacityFeature.model_validate({**FEATURE, "high_pct": 40})
    assert BeliefCapacityFeature.model_validate(FEATURE).n_bins == 16


def _wide_pattern_files(tmp_path):
    """A piecewise pattern with a range at every set: 7**18 hypotheses, far over the limit."""
    patterns = tmp_path / "patterns"
    patterns.mkdir()
    knots = ", ".join(f"{{set: {s}, value: {{low: 0.8, high: 1.2}}}}" for s in range(1, N_SETS + 1))
    (patterns / "wobbly.yaml").write_text(
        f"kind: pattern\nid: wobbly\ncurve: {{kind: piecewise, knots: [{knots}]}}\n"
    )
    return patterns


def test_too_many_hypotheses_is_a_clear_error_not_a_hang(tmp_path) -> None:
    from physio_dsl.errors import PhysioError

    problem = build_problem(None, patterns=[_wide_pattern_files(tmp_path)])
    state = StateSpec.model_validate({"features": [{"kind": "set"}, FEATURE]})
    with pytest.raises(PhysioError, match="more than 200000 belief hypotheses"):
        compile_model(problem.plan.plan, problem.patients, problem.patterns, problem.reward, state)


def test_too_many_hypotheses_on_the_command_line(tmp_path, repo, capsys) -> None:
    from physio_dsl.cli import main

    patterns = _wide_pattern_files(tmp_path)
    config = tmp_path / "wide_belief.yaml"
    config.write_text(
        "kind: policy\nname: wide_belief\nstate:\n  features:\n    - kind: set\n"
        "    - kind: belief_capacity\nalgorithm: {kind: q_learning, steps: 1000}\n"
        f"train:\n  plan: {repo / 'plans' / 'paper_uniform_10.yaml'}\n"
        f"  patients: [{repo / 'patients'}]\n  patterns: [{patterns}]\n"
    )
    assert main(["train", str(config), "--out", str(tmp_path / "out")]) == 1
    err = capsys.readouterr().err
    assert "belief hypotheses" in err and "Traceback" not in err

"""The summary carried from the last session (issue 13): the ``last_session_pe`` state
feature's band codes by hand, the course passing the previous session's mean heard PE (a
hand-worked 3-session course), the kernels against the twin with the feature, and training
on a course (reproducible; bad input is one positioned message and exit 1)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from physio_dsl.cli import main
from physio_dsl.compile import compile_model
from physio_dsl.loader.course import load_course
from physio_dsl.schema.policy import QLearningSettings, StateSpec
from physio_dsl.sim.course import course_models, play_course
from physio_dsl.sim.session import SessionCore
from physio_dsl.sim.simulate import cell_indices, simulate

from .randomized import random_case
from .twin_runs import kernel_and_twin

ROOT = Path(__file__).resolve().parents[1]
COURSE = ROOT / "plans" / "courses" / "shoulder_six_weeks.yaml"
NAN = math.nan


def _fixed():
    from physio_dsl.agents.policies import BuiltinPolicy

    return BuiltinPolicy("fixed")


def test_band_codes_by_hand(paper_bundle):
    # edges [2, 3, 4]: 0 nothing carried, 1 below 2, 2 in [2, 3), 3 in [3, 4), 4 from 4 on
    # (a mean equal to an edge falls in the upper band).
    b = paper_bundle
    state = StateSpec.model_validate(
        {"features": [{"kind": "set"}, {"kind": "last_session_pe", "edges": [2, 3, 4]}]}
    )
    model = compile_model(b.plan, b.patients[:1], b.patterns[:1], b.reward, state)
    assert int(model.state.n_states) == 18 * 5
    carried = np.array([NAN, 0.0, 1.99, 2.0, 2.7, 3.0, 3.99, 4.0, 9.5])
    bands = [0, 1, 1, 2, 2, 3, 3, 4, 4]
    n = carried.shape[0]
    zeros = np.zeros(n, dtype=np.int64)
    result = simulate(model, "heuristic", zeros, zeros, seed=2, carried_pe=carried)
    for e, band in enumerate(bands):
        # set is the slower digit: state = set x 5 + band, at every set of the session
        assert result.state[e].tolist() == [s * 5 + band for s in range(18)], e
    # SessionCore (live sessions, the TUI, the PPO env) computes the same codes.
    core = SessionCore(model, 0, 0, seed=2, episode=3, carried_pe=2.0)
    assert core.features() == {"set": 0, "last_session_pe": 2}
    # Outside a course nothing is carried: code 0, and nothing else changes.
    plain = simulate(model, "heuristic", zeros, zeros, seed=2)
    assert (plain.state % 5 == 0).all()
    assert np.array_equal(plain.reward, simulate(model, "heuristic", zeros, zeros, seed=2).reward)
    assert SessionCore(model, 0, 0).features()["last_session_pe"] == 0
    # Only states that declare the feature read a carried PE (a compile-time constant).
    assert model.kernels().CARRY_ON
    plain_model = compile_model(b.plan, b.patients[:1], b.patterns[:1], b.reward)
    assert not plain_model.kernels().CARRY_ON


def _write_course(tmp_path: Path, days: str, missed: float = 0.0) -> Path:
    (tmp_path / "steady.yaml").write_text(
        "kind: patient\nid: steady\ntolerance: average\n"
        "pe: {under_1rep: 1.8, over_1rep: 5.5, optimal: 3.0, saturation_reps: 5}\n"
        "noise_sd: 0.0\n"
    )
    (tmp_path / "flat.yaml").write_text(
        "kind: pattern\nid: flat\ncurve: {kind: constant, value: 1.0}\n"
    )
    course = tmp_path / "three.yaml"
    course.write_text(
        "kind: course\nname: three\npatient: steady.yaml\npatterns: [flat.yaml]\n"
        f"stages: [{ROOT / 'plans' / 'paper_uniform_10.yaml'}]\n"
        f"weeks: 1\ndays: {days}\nfatigue: {{within_days: 1, carry: 0.4}}\n"
        f"gain_per_week: 0.0\nmissed_rate: {missed}\n"
        "evaluate: {courses: 2, seed: 0, policy: fixed}\n"
    )
    return course


def test_a_course_passes_the_previous_sessions_mean_pe_by_hand(tmp_path):
    # A noise-free patient on a flat day (baseline = round_half_up(10 x capacity)), always
    # instructed the goal of 10, sessions on Monday, Tuesday and Thursday:
    # 1. Monday, nothing before: capacity 1, baseline 10 = instructed, every PE 3.0 (the
    #    optimum); mean heard 3.0; nothing carried.
    # 2. Tuesday, 1 day later (within_days 1): capacity 1 - 0.4 x 3.0 / 10 = 0.88, baseline
    #    round(8.8) = 9, one rep over: PE 5.5 (over_1rep) at every answer; mean 5.5;
    #    carried 3.0.
    # 3. Thursday, 2 days later: no fatigue, capacity 1, PE 3.0 again; carried 5.5 (the
    #    summary of the last session carries whether or not fatigue does).
    bundle = load_course(_write_course(tmp_path, "[0, 1, 3]"))
    models = course_models(bundle, None, None)
    res = play_course(bundle, models, [_fixed()], 2, 0)
    for c in range(2):
        assert res.capacity[c].tolist() == pytest.approx([1.0, 0.88, 1.0])
        assert res.baseline[c].tolist() == [10.0, 9.0, 10.0]
        assert res.mean_pe[c].tolist() == [3.0, 5.5, 3.0]
        assert math.isnan(res.carried_pe[c, 0])
        assert res.carried_pe[c, 1:].tolist() == [3.0, 5.5]
    # A policy that sees the feature gets the bands of those values: edges [2, 4] give
    # 0 (nothing), 2 (3.0 in [2, 4)), 3 (5.5 from 4 on) at the three sessions.
    state = StateSpec.model_validate({"features": [{"kind": "last_session_pe", "edges": [2, 4]}]})
    model = course_models(bundle, state, None)[0]
    zeros = np.zeros(3, dtype=np.int64)
    sim = simulate(model, "fixed", zeros, zeros, carried_pe=res.carried_pe[0])
    assert sim.state[:, 0].tolist() == [0, 2, 3]


def test_the_carried_pe_is_the_last_attended_sessions_mean():
    bundle = load_course(COURSE)
    res = play_course(bundle, course_models(bundle, None, None), [_fixed(), _fixed()], 30, 4)
    assert (~res.attended).any()  # some sessions are missed at seed 4
    for c in range(30):
        last = NAN
        for k in range(res.days.shape[0]):
            assert res.carried_pe[c, k] == last or (
                math.isnan(last) and math.isnan(res.carried_pe[c, k])
            )
            if res.attended[c, k]:
                last = res.mean_pe[c, k]


@pytest.mark.parametrize("case_seed", range(8))
def test_kernel_states_with_a_carried_pe_equal_the_twin(jit, case_seed):
    case = random_case(300 + case_seed)
    features = [*case["state"].features]
    state = StateSpec.model_validate(
        {
            "features": [
                *(f.model_dump() for f in features),
                {"kind": "last_session_pe", "edges": [2.0, 3.5, 5.0]},
            ]
        }
    )
    model = compile_model(
        case["plan"], case["patients"], case["patterns"], case["reward"], state, case["actions"]
    )
    n = cell_indices(model, 2)[0].shape[0]
    rng = np.random.default_rng(case_seed)
    capacity = rng.uniform(0.7, 1.2, n)
    carried = np.where(rng.random(n) < 0.3, NAN, rng.uniform(0.0, 8.0, n))
    runs = kernel_and_twin(
        case, model, case_seed, 2, state=state, capacity=capacity, carried_pe=carried
    )
    for policy, e, result, twin in runs:
        for s, rec in enumerate(twin):
            assert result.state[e, s] == rec["state"], (policy, e, s)
            assert result.baseline[e, s] == rec["baseline_reps"], (policy, e, s)
            assert result.action[e, s] == rec["action_index"], (policy, e, s)
            assert result.reward[e, s] == pytest.approx(rec["reward"], abs=1e-9), (policy, e, s)


def test_q_learning_on_contexts_equals_the_twin(paper_bundle):
    from physio_dsl.agents.qlearning import train_q_learning
    from physio_dsl.sim.kernel_inputs import cells
    from physio_dsl.twins.qlearning import q_learning

    b = paper_bundle
    state = StateSpec.model_validate(
        {"features": [{"kind": "set"}, {"kind": "last_session_pe", "edges": [2.5, 4.0]}]}
    )
    model = compile_model(b.plan, b.patients, b.patterns, b.reward, state)
    rows = [(0, 1, 0.9, 3.0), (2, 0, 1.1, None), (1, 4, 0.8, 5.0)]
    contexts = cells(
        np.array([r[0] for r in rows]),
        np.array([r[1] for r in rows]),
        0,
        0,
        None,
        np.array([r[2] for r in rows]),
        np.array([NAN if r[3] is None else r[3] for r in rows]),
    )
    settings = QLearningSettings(steps=3000, min_learning_rate=0.05)
    fast = train_q_learning(model, settings, seed=4, contexts=contexts)
    slow = q_learning(
        b.plan,
        list(b.patients),
        list(b.patterns),
        b.reward,
        steps=3000,
        gamma=settings.gamma,
        learning_rate=None,
        min_learning_rate=0.05,
        eps_start=1.0,
        eps_end=0.05,
        decay_fraction=0.5,
        seed=4,
        state=state,
        contexts=rows,
    )
    np.testing.assert_allclose(fast.q_table, np.array(slow), atol=1e-9)
    # Every carried band the contexts hold was visited (0: none, 2: 3.0, 3: 5.0).
    visited = {int(s) % 4 for s in np.flatnonzero(fast.visits.sum(axis=1))}
    assert visited == {0, 2, 3}


def _course_config(tmp_path: Path, course: str, extra: str = "", name: str = "carry") -> Path:
    path = tmp_path / f"{name}.yaml"
    path.write_text(
        f"kind: policy\nname: {name}\n"
        "state:\n  features:\n    - kind: set\n    - kind: tolerance\n"
        "    - kind: last_session_pe\n      edges: [2.25, 2.6, 2.95]\n"
        "algorithm: {kind: q_learning, steps: 20000, min_learning_rate: 0.05}\n"
        f"train:\n  course: {course}\n  seed: 3\n{extra}"
    )
    return path


def test_training_on_a_course_is_reproducible(tmp_path):
    from physio_dsl.agents.course_contexts import course_contexts
    from physio_dsl.agents.training import train_policy
    from physio_dsl.compile.training import build_problem

    config = _course_config(tmp_path, str(COURSE))
    problem = build_problem(config)
    # The course names the cohort; the plan defaults to its last stage.
    assert problem.model.patient_ids == ("average_performer",)
    assert problem.plan.plan.name == "strengthening"
    table = course_contexts(problem, 3)
    again = course_contexts(problem, 3)
    for a, b in zip(table, again, strict=True):
        assert np.array_equal(a, b, equal_nan=True)
    # One row per attended session of the 200 simulated courses; nothing is carried into
    # each course's first attended session only.
    played = play_course(
        problem.course, course_models(problem.course, None, None), [_heuristic()] * 2, 200, 3
    )
    assert table.patient.shape[0] == int(played.attended.sum())
    assert int(np.isnan(table.carried_pe).sum()) == int(played.attended.any(axis=1).sum())
    a = train_policy(config, out=tmp_path / "a", log=lambda _: None, progress=False)
    b = train_policy(config, out=tmp_path / "b", log=lambda _: None, progress=False)
    qa = np.load(tmp_path / "a" / "q_table.npz")["q_table"]
    qb = np.load(tmp_path / "b" / "q_table.npz")["q_table"]
    assert np.array_equal(qa, qb) and a.meta["config_hash"] == b.meta["config_hash"]
    assert a.meta["course_sessions"] == table.patient.shape[0]
    resolved = (tmp_path / "a" / "config.resolved.yaml").read_text()
    assert "course: " in resolved
    c = train_policy(config, seed=4, out=tmp_path / "c", log=lambda _: None, progress=False)
    assert not np.array_equal(qa, np.load(tmp_path / "c" / "q_table.npz")["q_table"])
    assert c.meta["config_hash"] != a.meta["config_hash"]


def _heuristic():
    from physio_dsl.agents.policies import BuiltinPolicy

    return BuiltinPolicy("heuristic")


def test_a_missing_course_is_one_positioned_message_and_exit_1(tmp_path, capsys):
    config = _course_config(tmp_path, "nope/course.yaml")
    assert main(["validate", "--json", str(config)]) == 1
    problems = json.loads(capsys.readouterr().out)["problems"]
    assert [(p["loc"], p["line"]) for p in problems] == [("train.course", 11)]
    assert problems[0]["message"].startswith("course file not found: 'nope/course.yaml'")
    assert main(["train", str(config)]) == 1
    err = capsys.readouterr().err
    assert f"{config.name}:11:" in err and "course file not found" in err
    assert "Traceback" not in err
    # A plan is not a course.
    plan = _course_config(tmp_path, str(ROOT / "plans" / "strengthening.yaml"), name="p")
    assert main(["validate", str(plan)]) == 1
    assert "is not a valid course file" in capsys.readouterr().err


def test_a_course_config_refuses_its_own_cohort_and_ppo(tmp_path, capsys):
    both = _course_config(tmp_path, str(COURSE), "  patients: [average_performer]\n", "both")
    assert main(["validate", str(both)]) == 1
    err = capsys.readouterr().err
    assert "leave train.patients and train.patterns empty" in err
    ppo = _course_config(tmp_path, str(COURSE), name="ppo")
    text = ppo.read_text().replace(
        "{kind: q_learning, steps: 20000, min_learning_rate: 0.05}", "{kind: ppo, steps: 64}"
    )
    ppo.write_text(text)
    # kind: ppo is refused by the schema (physio validate, CI), positioned at train.course.
    for command in ("validate", "train"):
        assert main([command, str(ppo)]) == 1
        err = capsys.readouterr().err
        assert f"{ppo}:11:3: train: course: training on a course needs tabular Q-learning" in err
        assert "Traceback" not in err
    # auto resolving to PPO (a state space above tabular_max_states) is refused when
    # training, by physio train and by a sweep's trial alike, before anything is trained.
    auto = _course_config(tmp_path, str(COURSE), name="auto")
    auto.write_text(
        auto.read_text().replace(
            "{kind: q_learning, steps: 20000, min_learning_rate: 0.05}",
            "{kind: auto, tabular_max_states: 10}",
        )
    )
    assert main(["validate", str(auto)]) == 0
    capsys.readouterr()
    assert main(["train", str(auto)]) == 1
    err = capsys.readouterr().err
    assert "auto: training on a course (train.course) needs tabular Q-learning, not ppo" in err
    assert "set algorithm.kind: q_learning" in err and "Traceback" not in err
    import yaml

    from physio_dsl.research.trial import StageTask, run_stage

    task = StageTask(
        config=yaml.safe_load(auto.read_text()),
        base_dir=str(tmp_path),
        plan=str(ROOT / "plans" / "strengthening.yaml"),
        seed=0,
        steps=64,
        fraction=1.0,
        episodes=1,
        eval_seed=0,
    )
    result = run_stage(task)
    assert "needs tabular Q-learning, not ppo" in result["error"]


def test_a_stage_plans_evaluate_list_does_not_change_the_config_hash(tmp_path):
    from physio_dsl.agents.choice import choose_algorithm
    from physio_dsl.agents.training import training_hash
    from physio_dsl.compile.training import build_problem

    def digest(course: Path) -> str:
        problem = build_problem(_course_config(tmp_path, str(course)))
        choice = choose_algorithm(problem.config.algorithm, int(problem.model.state.n_states))
        return training_hash(problem, choice, 100, 0)

    plans = tmp_path / "plans"
    (plans / "courses").mkdir(parents=True)
    for name in ("patients", "policies"):
        (tmp_path / name).symlink_to(ROOT / name, target_is_directory=True)
    for name in ("early_mobility.yaml", "strengthening.yaml"):
        (plans / name).write_text((ROOT / "plans" / name).read_text())
    course = plans / "courses" / "c.yaml"
    course.write_text(COURSE.read_text())
    before = digest(course)
    text = (plans / "strengthening.yaml").read_text()
    (plans / "strengthening.yaml").write_text(text.replace("episodes: 300", "episodes: 10"))
    assert digest(course) == before
    # What the course plays with does: the course's fatigue rule.
    course.write_text(COURSE.read_text().replace("carry: 0.1}", "carry: 0.2}"))
    assert digest(course) != before

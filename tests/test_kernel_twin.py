"""The numba kernels against the pure-Python twin, on random plans, cohorts and rewards."""

from __future__ import annotations

import numpy as np
import pytest

from physio_dsl.compile import compile_model
from physio_dsl.schema.sensing import PerceptionSpec
from physio_dsl.sim.session import SessionCore
from physio_dsl.sim.simulate import cell_indices, simulate

from .randomized import random_case, random_perception
from .twin_runs import compile_case, kernel_and_twin

POLICIES = ["fixed", "random", "heuristic", "oracle", "table"]


@pytest.mark.parametrize("case_seed", range(24))
def test_kernel_records_equal_the_twin(jit, case_seed):
    case = random_case(case_seed)
    model = compile_case(case)
    for policy, e, result, twin in kernel_and_twin(case, model, case_seed, 2):
        for s, rec in enumerate(twin):
            where = (policy, e, s)
            assert result.baseline[e, s] == rec["baseline_reps"], where
            assert result.action[e, s] == rec["action_index"], where
            assert result.instructed[e, s] == rec["instructed_reps"], where
            assert result.achieved[e, s] == rec["achieved_reps"], where
            assert result.state[e, s] == rec["state"], where
            assert bool(result.asked[e, s]) == rec["pe_asked"], where
            assert result.pe[e, s] == pytest.approx(rec["pe_score"], abs=1e-9), where
            assert result.reward[e, s] == pytest.approx(rec["reward"], abs=1e-9), where
            np.testing.assert_allclose(result.terms[e, s], rec["terms"], atol=1e-9)


@pytest.mark.parametrize("case_seed", range(6))
def test_session_core_steps_exactly_like_the_batch_kernel(jit, case_seed):
    case = random_case(100 + case_seed)
    model = compile_case(case)
    pi, ki = cell_indices(model, 2)
    rng = np.random.default_rng(case_seed)
    q_table = rng.normal(size=(model.state.n_states, model.actions.shape[0]))
    q_table[rng.random(model.state.n_states) < 0.4] = np.nan  # never visited: the fallback
    for policy in ("fixed", "random", "heuristic", "oracle", "table"):
        table = q_table if policy == "table" else None
        result = simulate(model, policy, pi, ki, seed=3, q_table=table)
        for e in range(len(pi)):
            core = SessionCore(model, int(pi[e]), int(ki[e]), seed=3, episode=e)
            for s in range(model.session.n_sets):
                out = core.step(core.choose(policy, table))
                assert out.state == result.state[e, s]
                assert out.instructed_reps == result.instructed[e, s]
                assert out.baseline_reps == result.baseline[e, s]
                assert out.reward == result.reward[e, s]
            assert core.done


def test_state_code_is_the_mixed_radix_of_the_feature_codes(jit):
    case = random_case(7)
    model = compile_case(case)
    core = SessionCore(model, 0, 0, seed=1)
    strides = model.state.stride
    while not core.done:
        codes = list(core.features().values())
        assert core.state() == sum(int(c) * int(s) for c, s in zip(codes, strides))
        assert all(0 <= c < card for c, card in zip(codes, model.state.card))
        core.step(core.choose("random"))


def test_the_paper_state_space_has_648_codes(paper_model):
    assert paper_model.state.n_states == 18 * 3 * 12
    assert list(paper_model.actions) == pytest.approx([round(-0.7 + 0.1 * i, 6) for i in range(15)])


def test_stepped_policies_meet_the_same_patients_as_the_kernel(jit, complex_bundle):
    from physio_dsl.agents.policies import BuiltinPolicy
    from physio_dsl.sim.simulate import simulate_policy

    b = complex_bundle
    model = compile_model(b.plan, b.patients, b.patterns, b.reward)
    pi, ki = cell_indices(model, 3)

    class Stepped:
        """A built-in rule hidden from the kernel, so it is stepped from Python."""

        kernel_name = None
        q_table = None

        def __init__(self, name):
            self.name = name
            self.rule = BuiltinPolicy(name)

        def act(self, core):
            return self.rule.act(core)

    for name in ("heuristic", "random", "oracle"):
        stepped = simulate_policy(model, Stepped(name), pi, ki, seed=4)
        kernel = simulate(model, name, pi, ki, seed=4)
        assert (stepped.returns == kernel.returns).all()
        assert (stepped.instructed == kernel.instructed).all()
        assert (stepped.pe == kernel.pe).all()


@pytest.mark.parametrize("case_seed", range(16))
def test_kernel_records_equal_the_twin_with_perception_error(jit, case_seed):
    case = random_case(300 + case_seed)
    spec = random_perception(case_seed)
    model = compile_case(case, spec)
    for policy, e, result, twin in kernel_and_twin(case, model, case_seed, 3, spec):
        for s, rec in enumerate(twin):
            where = (policy, e, s, spec)
            assert result.baseline[e, s] == rec["baseline_reps"], where
            assert result.action[e, s] == rec["action_index"], where
            assert result.achieved[e, s] == rec["achieved_reps"], where
            assert result.observed[e, s] == rec["observed_reps"], where
            assert result.state[e, s] == rec["state"], where
            heard = result.reported[e, s]
            if rec["reported_pe"] is None:
                assert np.isnan(heard), where
            else:
                assert heard == pytest.approx(rec["reported_pe"], abs=1e-9), where
            assert result.reward[e, s] == pytest.approx(rec["reward"], abs=1e-9), where


@pytest.mark.parametrize("bias", [1.3, -0.7])
def test_an_exact_perception_compiles_no_draws_and_the_twin_hears_the_same(jit, bias):
    # No miss, extra count, unrecognised answer, spread or rounding, only a bias: the
    # kernels compile the perception draws out (PERCEPTION_ON False); the twin draws
    # nothing either and hears the PE plus the bias on the scale.
    case = random_case(330)
    spec = PerceptionSpec(pe={"bias": bias, "round": False})
    model = compile_case(case, spec)
    assert not model.perceives_with_error
    assert model.kernels().PERCEPTION_ON is False
    for policy, e, result, twin in kernel_and_twin(case, model, 11, 3, spec):
        for s, rec in enumerate(twin):
            where = (policy, e, s, bias)
            assert result.observed[e, s] == rec["observed_reps"], where
            assert result.state[e, s] == rec["state"], where
            heard = rec["reported_pe"]
            assert np.isnan(result.reported[e, s]) == (heard is None), where
            if heard is not None:
                assert result.reported[e, s] == pytest.approx(heard, abs=1e-9), where


@pytest.mark.parametrize("case_seed", range(6))
def test_session_core_perceives_exactly_like_the_batch_kernel(jit, case_seed):
    case = random_case(400 + case_seed)
    model = compile_case(case, random_perception(50 + case_seed))
    pi, ki = cell_indices(model, 2)
    for policy in ("random", "heuristic"):
        result = simulate(model, policy, pi, ki, seed=5)
        for e in range(len(pi)):
            core = SessionCore(model, int(pi[e]), int(ki[e]), seed=5, episode=e)
            for s in range(model.session.n_sets):
                out = core.step(core.choose(policy))
                assert out.state == result.state[e, s]
                assert out.observed_reps == result.observed[e, s]
                heard = result.reported[e, s]
                assert (out.reported_pe is None) == bool(np.isnan(heard))
                if out.reported_pe is not None:
                    assert out.reported_pe == heard
                assert out.reward == result.reward[e, s]

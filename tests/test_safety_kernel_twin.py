"""The kernel's safety shield against the twin's, on random plans, limits and perception."""

from __future__ import annotations

import pytest

from physio_dsl.schema import paper_reward
from physio_dsl.schema.safety import SHIELD_RULES
from physio_dsl.sim.session import SessionCore
from physio_dsl.sim.simulate import cell_indices, simulate

from .randomized import random_case, random_perception
from .twin_runs import compile_case, kernel_and_twin

POLICIES = ["fixed", "random", "heuristic", "oracle", "table"]
RULES = [None, *SHIELD_RULES]
PAIN = {-1: None, 0: "none", 1: "mentioned", 2: "strong"}
FIRED: dict[str, int] = {}  # sets each rule changed, over the cases below


def _case(seed: int) -> dict:
    # The shield does not depend on the reward: one reward keeps this to one kernel compile.
    case = random_case(seed, safety=True)
    case["reward"] = paper_reward()
    return case


@pytest.mark.parametrize("case_seed", range(36))
def test_shielded_records_equal_the_twin(jit, case_seed):
    case = _case(case_seed)
    perception = random_perception(case_seed) if case_seed % 2 else None
    model = compile_case(case, perception)
    for policy, e, result, twin in kernel_and_twin(case, model, case_seed, 2, perception):
        for s, rec in enumerate(twin):
            where = (policy, e, s, case["plan"].safety)
            assert result.requested[e, s] == rec["requested_reps"], where
            assert result.instructed[e, s] == rec["instructed_reps"], where
            assert RULES[result.shield[e, s]] == rec["shield"], where
            assert result.achieved[e, s] == rec["achieved_reps"], where
            assert result.observed[e, s] == rec["observed_reps"], where
            assert result.state[e, s] == rec["state"], where
            assert result.reward[e, s] == pytest.approx(rec["reward"], abs=1e-9), where
            assert PAIN[int(result.pain[e, s])] == rec["pain"], where
            if rec["shield"] == "stop_if_pain":
                key = f"stop_if_pain/{case['plan'].safety.pain_action}"
                FIRED[key] = FIRED.get(key, 0) + 1


def test_the_twin_cases_fired_every_pain_action():
    # Runs after the cases above (file order): stop_if_pain must have been compared acting.
    for action in ("stop", "end_block", "rest"):
        assert FIRED.get(f"stop_if_pain/{action}", 0) >= 5, FIRED
    print(f"\nstop_if_pain sets compared acting, per on_pain: {dict(sorted(FIRED.items()))}")


@pytest.mark.parametrize("case_seed", range(6))
def test_session_core_shields_like_the_batch_kernel(jit, case_seed):
    case = _case(200 + case_seed)
    model = compile_case(case)
    pi, ki = cell_indices(model, 2)
    for policy in ("fixed", "random", "heuristic", "oracle"):
        result = simulate(model, policy, pi, ki, seed=5)
        for e in range(len(pi)):
            core = SessionCore(model, int(pi[e]), int(ki[e]), seed=5, episode=e)
            for s in range(model.session.n_sets):
                a = core.choose(policy)
                preview = core.shield(int(result.requested[e, s]))
                out = core.step(a)
                assert preview[0] == out.instructed_reps
                assert out.requested_reps == result.requested[e, s]
                assert out.instructed_reps == result.instructed[e, s]
                assert out.reward == result.reward[e, s]
                assert out.pain == PAIN[int(result.pain[e, s])]

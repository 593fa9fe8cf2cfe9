"""The built-in policies are dispatched in one place, the kernels' ``choose``.

The batch kernel and a session stepped from Python (``SessionCore.choose``) both call it,
so they pick the same action on the same set; a second dispatch (a Python if-chain over
policy names, a second test of the policy codes in the kernels) would let them drift.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from physio_dsl.compile import compile_model
from physio_dsl.compile.tables import KERNEL_POLICIES, POLICY_CODES
from physio_dsl.errors import PhysioError
from physio_dsl.loader import load_plan
from physio_dsl.sim.session import SessionCore
from physio_dsl.sim.simulate import cell_indices, simulate

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def model():
    bundle = load_plan(ROOT / "plans" / "paper_uniform_10.yaml")
    return compile_model(bundle.plan, bundle.patients, bundle.patterns, bundle.reward)


@pytest.mark.parametrize("policy", [*KERNEL_POLICIES, "table"])
def test_a_stepped_session_picks_what_the_batch_kernel_picks(model, policy: str) -> None:
    rng = np.random.default_rng(4)
    table = None
    if policy == "table":  # a third of the states never visited: the heuristic fallback
        table = rng.random((model.state.n_states, model.actions.shape[0]))
        table[rng.random(model.state.n_states) < 0.33] = np.nan
    pi, ki = cell_indices(model, 2)
    batch = simulate(model, policy, pi, ki, seed=9, q_table=table)
    for e in range(pi.shape[0]):
        core = SessionCore(model, int(pi[e]), int(ki[e]), seed=9, episode=e)
        picked = []
        while not core.done:
            picked.append(core.step(core.choose(policy, table)).action_index)
        assert picked == list(batch.action[e]), (policy, e)


def test_names_reach_the_kernels_only_as_codes(model) -> None:
    core = SessionCore(model, 0, 0)
    with pytest.raises(PhysioError, match="unknown policy 'greedy'"):
        core.choose("greedy")
    with pytest.raises(PhysioError, match="needs a Q-table"):
        core.choose("table")
    # The belief policy is stepped through its own BeliefPolicy.act (its hypotheses).
    with pytest.raises(PhysioError, match="needs its hypotheses"):
        core.choose("belief")
    assert set(POLICY_CODES) == {*KERNEL_POLICIES, "table", "belief"}


def test_one_dispatch_in_the_kernels_and_none_in_python() -> None:
    template = (ROOT / "physio_dsl" / "kernels" / "session_template.py").read_text()
    functions = [f for f in re.split(r"\n(?=@njit)", template) if f.startswith("@njit")]
    for code in ("POLICY_FIXED", "POLICY_RANDOM"):
        users = [f.split("def ", 1)[1].split("(")[0] for f in functions if code in f]
        assert users == ["choose"], f"{code} is tested outside choose: {users}"
    names = "|".join(KERNEL_POLICIES)
    comparison = re.compile(rf"policy\s*==\s*[\"']({names})[\"']")
    for path in sorted((ROOT / "physio_dsl").rglob("*.py")):
        if path.parent.name == "twins":  # the independent reference re-derives every rule
            continue
        for n, line in enumerate(path.read_text().splitlines(), 1):
            assert not comparison.search(line), f"{path.relative_to(ROOT)}:{n}: {line.strip()}"

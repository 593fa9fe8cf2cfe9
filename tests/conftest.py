"""Shared fixtures: the repository paths, shipped bundles, and a one-time JIT warm-up."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

# The suite starts hundreds of `physio` processes: where PYTHONDONTWRITEBYTECODE is set (a
# sandbox may set it) each compiles the package's sources again, and the suite took 3.4x
# as long (21.6 against 6.3 minutes on 2 cores). Its runs, and the processes it starts,
# write bytecode.
os.environ.pop("PYTHONDONTWRITEBYTECODE", None)
sys.dont_write_bytecode = False

ROOT = Path(__file__).resolve().parent.parent
DATA = Path(__file__).resolve().parent / "data"
PLANS = ROOT / "plans"


@pytest.fixture(scope="session", autouse=True)
def policy_store(tmp_path_factory):
    """The policy store of the tests: a temporary folder, never the repository's."""
    store = tmp_path_factory.mktemp("policy_store")
    previous = os.environ.get("PHYSIO_POLICY_DIR")
    os.environ["PHYSIO_POLICY_DIR"] = str(store)
    yield store
    if previous is None:
        os.environ.pop("PHYSIO_POLICY_DIR", None)
    else:
        os.environ["PHYSIO_POLICY_DIR"] = previous


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def paper_bundle():
    from physio_dsl.loader import load_plan

    return load_plan(PLANS / "paper_uniform_10.yaml")


@pytest.fixture(scope="session")
def complex_bundle():
    from physio_dsl.loader import load_plan

    return load_plan(PLANS / "paper_complex.yaml")


@pytest.fixture(scope="session")
def paper_model(paper_bundle):
    from physio_dsl.compile import compile_model

    b = paper_bundle
    return compile_model(b.plan, b.patients, b.patterns, b.reward)


@pytest.fixture(scope="session")
def jit(paper_model):
    """Compile (or load from cache) every kernel once per test session."""
    from physio_dsl.sim.simulate import cell_indices, simulate, simulate_returns

    pi, ki = cell_indices(paper_model, 1)
    for policy in ("fixed", "random", "heuristic", "oracle"):
        simulate(paper_model, policy, pi, ki)
        simulate_returns(paper_model, policy, pi, ki)
    return paper_model

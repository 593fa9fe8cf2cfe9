"""``--backend ray``: the same seeds give the same numbers as the local backend.

One local Ray instance (127.0.0.1, no dashboard) is started for the module and shut down
after it.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

pytest.importorskip("ray", reason="--backend ray needs the research extra (ray)")
pytest.importorskip("optuna", reason="physio sweep needs the research extra (optuna)")

from physio_dsl.loader.sweep import load_sweep  # noqa: E402
from physio_dsl.research.backend import LocalBackend, RayBackend  # noqa: E402
from physio_dsl.research.cohort import EvalRecipe, evaluate_chunked, evaluate_cohort  # noqa: E402
from physio_dsl.research.outputs import table_csv  # noqa: E402
from physio_dsl.research.sweep import run_sweep  # noqa: E402

from .test_research_cohort import same_reports  # noqa: E402
from .test_sweep import tiny_sweep  # noqa: E402

# Starting Ray and its workers (each loads the compiled kernels) takes 15-40 s here.
pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parent.parent
PLAN = str(ROOT / "plans" / "paper_uniform_10.yaml")


@pytest.fixture(scope="module")
def ray_backend():
    import ray

    if ray.is_initialized():
        pytest.skip("a Ray connection is already open in this process")
    cluster = os.environ.pop("RAY_ADDRESS", None)  # the tests start their own, locally
    try:
        backend = RayBackend(address=None)
        assert backend.started_locally
        yield backend
        backend.shutdown()
        assert not ray.is_initialized()
    finally:
        if cluster is not None:
            os.environ["RAY_ADDRESS"] = cluster


def test_a_tiny_sweep_on_ray_equals_the_local_one(tmp_path, jit, ray_backend):
    sweep = load_sweep(tiny_sweep(tmp_path, trials=4))
    local = run_sweep(sweep, tmp_path / "local", LocalBackend(), log=lambda m: None)
    remote = run_sweep(sweep, tmp_path / "ray", ray_backend, log=lambda m: None)
    assert table_csv(remote.rows) == table_csv(local.rows)
    assert (tmp_path / "ray" / "trials.csv").read_bytes() == (
        tmp_path / "local" / "trials.csv"
    ).read_bytes()


@pytest.mark.parametrize("policy", ["heuristic", "belief"])
def test_a_tiny_eval_on_ray_equals_evaluate_policy(jit, ray_backend, paper_bundle, policy):
    from physio_dsl.report.evaluation import evaluate_policy

    recipe = EvalRecipe(PLAN, policy, perception=True, seed=4, noise_sd=None)
    local = evaluate_policy(paper_bundle, policy, episodes_per_cell=3, seed=4).to_json()
    remote, _ = evaluate_chunked(recipe, 3, ray_backend, chunks=3)
    data = remote.to_json()
    for d in (local, data):
        d.pop("seconds")
        d.pop("plan")
    assert data == local


def test_a_streamed_cohort_on_ray_equals_the_local_one(jit, ray_backend):
    recipe = EvalRecipe(PLAN, "heuristic", perception=True, seed=1, noise_sd=None)
    local = evaluate_cohort(recipe, 1000, LocalBackend(), chunk=300).data
    remote = evaluate_cohort(recipe, 1000, ray_backend, chunk=300).data
    local.pop("seconds")
    remote.pop("seconds")
    assert remote == local
    assert remote["sessions"] == 1000 and sum(c["episodes"] for c in remote["cells"]) == 1000


def test_physio_run_on_ray_writes_the_same_report(jit, tmp_path, ray_backend):
    same_reports(tmp_path, ray_backend)

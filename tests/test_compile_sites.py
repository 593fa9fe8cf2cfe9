"""A plan's evaluation model and a config's training model are each compiled in one place.

Four copies of "the plan's evaluation model" once drifted apart (one ignored the plan's
declared noise). These tests read the package source, so a fifth copy fails here however
it is spelled, and check the one function against the plan's declarations by hand.
"""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest

from physio_dsl.compile import PERFECT_PERCEPTION
from physio_dsl.compile.evaluation import plan_model
from physio_dsl.loader import load_plan

from .test_runtime_script import plan_variant

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "physio_dsl"
PLAN = ROOT / "plans" / "paper_uniform_10.yaml"

# Who may call compile_model, and why. Every other model comes from one of the first two.
ALLOWED = {
    ("compile/evaluation.py", "plan_model"),  # a plan's evaluate settings
    ("compile/training.py", "build_problem"),  # a policy config's train settings
    ("bench/kernel.py", "bench_sim"),  # the bare paper model the plain twins also run
}


def _compile_calls(package: Path) -> set[tuple[str, str]]:
    """(file, function) of every function under ``package`` that calls ``compile_model``."""
    found = set()
    for path in package.rglob("*.py"):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                continue
            for call in ast.walk(node):
                if not isinstance(call, ast.Call):
                    continue
                fn = call.func
                name = fn.id if isinstance(fn, ast.Name) else getattr(fn, "attr", None)
                if name == "compile_model":
                    found.add((path.relative_to(package).as_posix(), node.name))
    return found


def test_only_the_named_places_compile_a_model() -> None:
    assert _compile_calls(PACKAGE) == ALLOWED


def test_the_scan_sees_a_copy_however_it_is_called(tmp_path: Path) -> None:
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "a.py").write_text(
        "def again(b):\n    return compile_model(b.plan, b.patients)\n"
        "def fine(b):\n    return plan_model(b)\n"
    )
    (tmp_path / "b.py").write_text(
        "class C:\n    def other(self, b):\n        return compile.compile_model(b.plan)\n"
    )
    assert _compile_calls(tmp_path) == {("sub/a.py", "again"), ("b.py", "other")}


@pytest.fixture(scope="module")
def noisy_plan(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The paper's plan declaring a noise of 1.5 reps and a perception error."""
    import yaml

    evaluate = yaml.safe_load(PLAN.read_text(encoding="utf-8"))["evaluate"]
    evaluate["noise_sd"] = 1.5
    evaluate["perception"] = {
        "reps": {"miss_rate": 0.1, "extra_rate": 0.05},
        "pe": {"bias": 0.5, "sd": 1.0, "unrecognised_rate": 0.2},
    }
    return plan_variant(tmp_path_factory.mktemp("plan"), "noisy", evaluate=evaluate)


def test_plan_model_takes_the_declared_noise_and_perception(noisy_plan: Path) -> None:
    model = plan_model(load_plan(noisy_plan))
    assert model.cohort.noise_sd.tolist() == [1.5, 1.5, 1.5]
    p = model.perception
    assert (p.miss_rate, p.extra_rate) == (0.1, 0.05)
    assert (p.pe_bias, p.pe_sd, p.unrecognised_rate) == (0.5, 1.0, 0.2)


def test_plan_model_options_replace_the_declarations(noisy_plan: Path) -> None:
    bundle = load_plan(noisy_plan)
    model = plan_model(bundle, patients=bundle.patients[:1], noise_sd=0.25, perception=False)
    assert model.patient_ids == (bundle.patients[0].id,)
    assert model.cohort.noise_sd.tolist() == [0.25]
    assert model.perception == PERFECT_PERCEPTION


def test_an_undeclared_noise_keeps_each_patients_own() -> None:
    bundle = load_plan(PLAN)
    own = [p.noise_sd for p in bundle.patients]
    assert np.array_equal(plan_model(bundle).cohort.noise_sd, own)


def test_own_noise_keeps_each_patients_noise_over_the_declared_one(noisy_plan: Path) -> None:
    bundle = load_plan(noisy_plan)  # declares noise_sd 1.5
    fitted = [
        p.model_copy(update={"noise_sd": 0.3 + 0.1 * i}) for i, p in enumerate(bundle.patients)
    ]
    model = plan_model(bundle, patients=fitted, own_noise=True)
    assert np.allclose(model.cohort.noise_sd, [0.3, 0.4, 0.5])
    assert model.perception.miss_rate == 0.1  # the declared perception still holds

"""``kind: sweep`` documents: field paths checked against the base config, with positions."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from physio_dsl.cli import main
from physio_dsl.errors import InvalidDocument
from physio_dsl.loader.sweep import apply_overrides, field_value, load_sweep
from physio_dsl.schema.sweep import parse_path

ROOT = Path(__file__).resolve().parent.parent
SHIPPED = ROOT / "policies" / "sweeps" / "paper_q_sweep.yaml"


def _sweep(tmp_path: Path, space: str, extra: str = "") -> Path:
    base = os.path.relpath(ROOT / "policies" / "paper_q.yaml", tmp_path)
    plan = os.path.relpath(ROOT / "plans" / "paper_uniform_10.yaml", tmp_path)
    path = tmp_path / "s.yaml"
    path.write_text(
        f"kind: sweep\nname: s\nbase: {base}\nplan: {plan}\nspace:\n{space}{extra}",
        encoding="utf-8",
    )
    return path


def _problems(path: Path) -> list[str]:
    with pytest.raises(InvalidDocument) as info:
        load_sweep(path)
    return [p.format() for p in info.value.problems]


def test_the_shipped_sweep_is_valid():
    bundle = load_sweep(SHIPPED)
    assert bundle.spec.name == "paper_q_sweep"
    assert field_value(bundle.base_data, "reward.terms[0].weight") == 0.8  # the reward file, inline
    assert field_value(bundle.base_data, "state.features[2].window") == 2


def test_path_parsing():
    assert parse_path("state.features[2].window") == ("state", "features", 2, "window")
    assert parse_path("a[0][1]") == ("a", 0, 1)
    with pytest.raises(ValueError):
        parse_path("state..features")


def test_an_unknown_path_is_positioned_and_named(tmp_path):
    path = _sweep(tmp_path, "  - path: learner.lr\n    type: float\n    low: 0.1\n    high: 0.5\n")
    (problem,) = _problems(path)
    assert problem.startswith(f"{path}:6:11: space, item 1, path: unknown field path 'learner.lr'")
    assert "'learner' is not a field of the policy config" in problem


def test_a_misspelt_field_gets_a_suggestion(tmp_path):
    path = _sweep(tmp_path, "  - {path: algorithm.gama, type: float, low: 0.1, high: 0.5}\n")
    (problem,) = _problems(path)
    assert ":6:" in problem and "did you mean 'gamma'?" in problem


@pytest.mark.parametrize(
    "param, message",
    [
        ("{path: 'state.features[7].window', type: int, low: 1, high: 2}", "has 3 item(s)"),
        ("{path: algorithm.epsilon, type: float, low: 0.1, high: 0.5}", "is a mapping"),
        ("{path: 'state.features[2].kind', type: categorical, choices: [set]}", "type tag"),
        (
            "{path: 'state.features[2].window', type: int, low: 1, high: 30}",
            "= 30 gives an invalid",
        ),
        ("{path: actions.step, type: categorical, choices: [0.1, 0.3]}", "whole number"),
    ],
)
def test_paths_and_values_that_name_no_valid_field(tmp_path, param, message):
    path = _sweep(tmp_path, f"  - {param}\n")
    problems = _problems(path)
    assert any(message in p and p.startswith(f"{path}:6:") for p in problems), problems


@pytest.mark.parametrize(
    "param, message",
    [
        ("{path: algorithm.gamma, type: float, low: 0.9, high: 0.1}", "must not be below low"),
        ("{path: algorithm.gamma, type: float, low: 0.0, high: 0.5, log: true}", "low > 0"),
        ("{path: algorithm.gamma, type: uniform, low: 0.0, high: 0.5}", "kind 'uniform'"),
        ("{path: algorithm.gamma, type: float, low: 0.1, hi: 0.5}", "unknown field 'hi'"),
    ],
)
def test_schema_errors_have_positions(tmp_path, param, message):
    path = _sweep(tmp_path, f"  - {param}\n")
    problems = _problems(path)
    assert any(p.startswith(f"{path}:6:") for p in problems), problems
    assert any(message in p for p in problems), problems


def test_repeated_path_and_bad_seeds(tmp_path):
    param = "  - {path: algorithm.gamma, type: float, low: 0.1, high: 0.5}\n"
    path = _sweep(tmp_path, param * 2, "seeds: [1, 1]\n")
    text = "\n".join(_problems(path))
    assert "each path may be searched once" in text and "seeds must be distinct" in text


def test_physio_validate_reports_sweep_problems(tmp_path, capsys):
    path = _sweep(tmp_path, "  - {path: learner.gamma, type: float, low: 0.1, high: 0.5}\n")
    assert main(["validate", str(path)]) == 1
    err = capsys.readouterr().err
    assert "unknown field path 'learner.gamma'" in err and "Traceback" not in err
    assert main(["validate", str(SHIPPED)]) == 0


def test_a_missing_base_config_is_a_problem(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(
        "kind: sweep\nname: s\nbase: nope.yaml\nplan: nope_plan.yaml\n"
        "space: [{path: a, type: int, low: 1, high: 2}]\n",
        encoding="utf-8",
    )
    text = "\n".join(_problems(path))
    assert "policy config not found: 'nope.yaml'" in text and "plan file not found" in text


def test_apply_overrides_copies():
    data = {"a": {"b": [1, {"c": 2}], "d": {"e": [3]}}, "f": [{"g": 4}]}
    out = apply_overrides(data, {"a.b[1].c": 5, "a.d.e[0]": 6})
    assert out == {"a": {"b": [1, {"c": 5}], "d": {"e": [6]}}, "f": [{"g": 4}]}
    assert data == {"a": {"b": [1, {"c": 2}], "d": {"e": [3]}}, "f": [{"g": 4}]}
    assert out["f"] is data["f"]  # off every path: shared, not copied


def test_validation_does_not_load_numerics(tmp_path):
    import subprocess
    import sys

    code = (
        "import sys; from physio_dsl.loader.sweep import load_sweep; "
        f"load_sweep({str(SHIPPED)!r}); "
        "print(sorted(m for m in ('numba', 'numpy', 'torch', 'optuna', 'ray') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


@pytest.mark.parametrize(
    ("choices", "distinct"),
    [
        ("[1, 1.0, true, '1']", True),  # what the search tells apart
        ("[0.6, 0.60]", False),
        ("[[1, 2], [1, 2]]", False),
        ("[{a: 1, b: 2}, {b: 2, a: 1}]", False),  # a mapping is the same in any key order
        ("[[1], '[1]']", True),
    ],
)
def test_categorical_choices_must_differ(tmp_path, choices, distinct):
    import yaml
    from pydantic import ValidationError

    from physio_dsl.schema.sweep import CategoricalParam

    data = {"path": "algorithm.gamma", "type": "categorical", "choices": yaml.safe_load(choices)}
    if distinct:
        CategoricalParam.model_validate(data)
    else:
        with pytest.raises(ValidationError, match="choices must be distinct"):
            CategoricalParam.model_validate(data)

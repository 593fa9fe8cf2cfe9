"""Reward expressions: the whitelist, and three evaluators that must agree."""

from __future__ import annotations

import random

import numpy as np
import pytest

from physio_dsl.compile import compile_reward
from physio_dsl.compile.codegen import load_kernels, reward_program
from physio_dsl.kernels.buffers import SetFacts
from physio_dsl.schema.expression import (
    VARIABLES,
    ExpressionError,
    compile_expression,
    evaluate_program,
)
from physio_dsl.schema.reward import RewardSpec
from physio_dsl.twins.reference import eval_expression

from .randomized import EXPRESSIONS


@pytest.mark.parametrize(
    "text, message",
    [
        ("__import__('os').system('ls')", "calling"),
        ("pe.real", "attribute access"),
        ("goal[0]", "indexing"),
        ("lambda: 1", "Lambda is not allowed"),
        ("[pe for pe in range(3)]", "ListComp is not allowed"),
        ("open('x')", "calling 'open' is not allowed"),
        ("eval('1')", "calling 'eval'"),
        ("patient", "unknown name 'patient'"),
        ("'text'", "only numbers"),
        ("True", "only numbers"),
        ("max(pe)", "max() takes exactly 2"),
        ("abs(x=pe)", "takes exactly 1"),
        ("1 < pe < 3", "one comparison at a time"),
        ("pe +", "syntax error"),
        ("", "empty"),
        ("1" * 600, "longer than"),
    ],
)
def test_the_whitelist_rejects_everything_else(text, message):
    with pytest.raises(ExpressionError) as info:
        compile_expression(text)
    assert message in str(info.value)


def _values(rng: random.Random) -> list[float]:
    return [rng.choice([0.0, 1.0, 3.0, -2.0, rng.uniform(-10, 10)]) for _ in VARIABLES]


EXTRA = [
    "achieved - baseline * 2 + instructed / goal",
    "-(pe - optimal_pe) ** 2 / 3",
    "log(0) + sqrt(-1) + exp(1000) / 1e300",
    "max(min(pe, 8), 2) if set > 9 else clip(action, -0.2, 0.2)",
    "pi * e - abs(-action)",
    "not pe or achieved != baseline",
]


def _generated(text: str):
    """The expression as the generated numba code of a one-term reward computes it."""
    spec = RewardSpec(terms=[{"kind": "expression", "name": "x", "weight": 1.0, "expr": text}])
    kernels = load_kernels(reward_program(spec).source)
    arrays = compile_reward(spec)
    terms = np.zeros((1, 1))

    def evaluate(values: list[float]) -> float:
        # The generated code reads ints for the rep counts and set numbers, floats otherwise.
        ints = {0, 1, 2, 3, 6, 7}
        facts = SetFacts(*[int(v) if i in ints else float(v) for i, v in enumerate(values)])
        kernels.reward_terms(arrays, facts, terms, 0)
        return float(terms[0, 0])

    return evaluate


def _int_values(rng: random.Random) -> list[float]:
    """Variable values as a session has them: whole rep counts and set numbers."""
    values = _values(rng)
    for i in (0, 1, 2, 3, 6, 7):
        values[i] = float(int(values[i]))
    return values


@pytest.mark.parametrize("text", EXPRESSIONS + EXTRA)
def test_generated_code_python_machine_and_syntax_tree_walk_agree(text):
    program = compile_expression(text)
    generated = _generated(text)
    rng = random.Random(text)
    for _ in range(50):
        values = _int_values(rng)
        named = dict(zip(VARIABLES, values))
        expected = eval_expression(text, named)
        assert evaluate_program(program, values) == pytest.approx(expected, abs=1e-9, nan_ok=False)
        got = generated(values)
        assert got == pytest.approx(expected, rel=1e-12, abs=1e-9)

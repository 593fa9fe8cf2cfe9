"""Reward expressions: the whitelist, and three evaluators that must agree."""

from __future__ import annotations

import random

import numpy as np
import pytest

from physio_dsl.kernels.expression import eval_program
from physio_dsl.schema.expression import (
    VARIABLES,
    ExpressionError,
    compile_expression,
    evaluate_program,
)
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


@pytest.mark.parametrize("text", EXPRESSIONS + EXTRA)
def test_numba_machine_python_machine_and_syntax_tree_walk_agree(text):
    program = compile_expression(text)
    ops = np.array([op for op, _ in program], dtype=np.int64)
    args = np.array([arg for _, arg in program], dtype=np.float64)
    stack = np.zeros(256)
    rng = random.Random(text)
    for _ in range(50):
        values = _values(rng)
        named = dict(zip(VARIABLES, values))
        expected = eval_expression(text, named)
        assert evaluate_program(program, values) == pytest.approx(expected, abs=1e-9, nan_ok=False)
        got = eval_program(ops, args, len(program), np.array(values), stack)
        assert got == pytest.approx(expected, rel=1e-12, abs=1e-9)

"""The twin's reward-expression evaluator: Python's own parser, a tree walk, safe maths.

It shares nothing with the kernels' compiled postfix programs, so agreement between the two
checks the expression compiler. Division by zero gives 0, ``sqrt`` and ``log`` of
non-positive numbers and overflowing powers are guarded like in the kernels.
"""

from __future__ import annotations

import ast
import math
from typing import Any

__all__ = ["eval_expression"]


_FUNCS: dict[str, Any] = {
    "abs": abs,
    "min": min,
    "max": max,
    "sqrt": lambda x: math.sqrt(x) if x > 0 else 0.0,
    "exp": lambda x: math.exp(min(x, 700.0)),
    "log": lambda x: math.log(x) if x > 0 else math.log(1e-12),
    "clip": lambda x, lo, hi: min(max(x, lo), hi),
}


def eval_expression(expr: str, variables: dict[str, float]) -> float:
    """Evaluate a reward expression by walking its syntax tree (independent of the RPN)."""
    names = {**variables, "pi": math.pi, "e": math.e}

    def ev(node: ast.AST) -> float:
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if isinstance(node, ast.Constant):
            assert isinstance(node.value, int | float)
            return float(node.value)
        if isinstance(node, ast.Name):
            return float(names[node.id])
        if isinstance(node, ast.UnaryOp):
            x = ev(node.operand)
            if isinstance(node.op, ast.USub):
                return -x
            if isinstance(node.op, ast.Not):
                return 1.0 if x == 0.0 else 0.0
            return x
        if isinstance(node, ast.BinOp):
            a, b = ev(node.left), ev(node.right)
            if isinstance(node.op, ast.Add):
                return a + b
            if isinstance(node.op, ast.Sub):
                return a - b
            if isinstance(node.op, ast.Mult):
                return a * b
            if isinstance(node.op, ast.Div):
                return 0.0 if b == 0.0 else a / b
            if (a < 0 and b != math.floor(b)) or (a == 0 and b < 0):
                return 0.0
            try:
                value = float(a**b)
            except OverflowError:
                return 0.0
            return value if math.isfinite(value) else 0.0
        if isinstance(node, ast.Compare):
            a, b = ev(node.left), ev(node.comparators[0])
            op = node.ops[0]
            result = {
                ast.Lt: a < b,
                ast.LtE: a <= b,
                ast.Gt: a > b,
                ast.GtE: a >= b,
                ast.Eq: a == b,
                ast.NotEq: a != b,
            }[type(op)]
            return 1.0 if result else 0.0
        if isinstance(node, ast.BoolOp):
            values = [ev(v) != 0.0 for v in node.values]
            ok = all(values) if isinstance(node.op, ast.And) else any(values)
            return 1.0 if ok else 0.0
        if isinstance(node, ast.IfExp):
            return ev(node.body) if ev(node.test) != 0.0 else ev(node.orelse)
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
            return float(_FUNCS[node.func.id](*[ev(a) for a in node.args]))
        raise ValueError(f"unsupported expression node {type(node).__name__}")

    return ev(ast.parse(expr.strip(), mode="eval"))

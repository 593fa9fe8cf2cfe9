"""The numba stack machine that evaluates compiled reward expressions."""

from __future__ import annotations

import numpy as np
from numba import njit

from ..schema.expression import Op

__all__ = ["eval_program", "STACK_SIZE", "N_VARIABLES"]

STACK_SIZE = 256
N_VARIABLES = 9

_CONST = Op.CONST
_VAR = Op.VAR
_ADD = Op.ADD
_SUB = Op.SUB
_MUL = Op.MUL
_DIV = Op.DIV
_POW = Op.POW
_NEG = Op.NEG
_ABS = Op.ABS
_MIN = Op.MIN
_MAX = Op.MAX
_SQRT = Op.SQRT
_EXP = Op.EXP
_LOG = Op.LOG
_LT = Op.LT
_LE = Op.LE
_GT = Op.GT
_GE = Op.GE
_EQ = Op.EQ
_NE = Op.NE
_WHERE = Op.WHERE
_CLIP = Op.CLIP
_AND = Op.AND
_OR = Op.OR
_NOT = Op.NOT
_LOG_FLOOR = np.log(1e-12)


@njit(cache=True, inline="always", error_model="numpy")
def _safe_pow(a: float, b: float) -> float:
    if (a < 0.0 and b != np.floor(b)) or (a == 0.0 and b < 0.0):
        return 0.0
    value = a**b
    if not np.isfinite(value):
        return 0.0
    return value


# Inlined into the reward: a call left in the per-set loop, even when never taken, costs
# ~35 ns per set in reference counting, more than the whole rest of the reward.
@njit(cache=True, inline="always", error_model="numpy")
def eval_program(
    ops: np.ndarray, args: np.ndarray, length: int, variables: np.ndarray, stack: np.ndarray
) -> float:
    """Evaluate a postfix program; safe arithmetic as documented in physio_dsl.schema.expression."""
    top = 0
    for i in range(length):
        op = ops[i]
        if op == _CONST:
            stack[top] = args[i]
            top += 1
        elif op == _VAR:
            stack[top] = variables[int(args[i])]
            top += 1
        elif op == _NEG or op == _ABS or op == _SQRT or op == _EXP or op == _LOG or op == _NOT:
            x = stack[top - 1]
            if op == _NEG:
                r = -x
            elif op == _ABS:
                r = abs(x)
            elif op == _SQRT:
                r = np.sqrt(x) if x > 0.0 else 0.0
            elif op == _EXP:
                r = np.exp(min(x, 700.0))
            elif op == _LOG:
                r = np.log(x) if x > 0.0 else _LOG_FLOOR
            else:
                r = 1.0 if x == 0.0 else 0.0
            stack[top - 1] = r
        elif op == _WHERE or op == _CLIP:
            a = stack[top - 3]
            b = stack[top - 2]
            c = stack[top - 1]
            if op == _WHERE:
                r = b if a != 0.0 else c
            else:
                r = min(max(a, b), c)
            top -= 2
            stack[top - 1] = r
        else:
            a = stack[top - 2]
            b = stack[top - 1]
            if op == _ADD:
                r = a + b
            elif op == _SUB:
                r = a - b
            elif op == _MUL:
                r = a * b
            elif op == _DIV:
                r = 0.0 if b == 0.0 else a / b
            elif op == _POW:
                r = _safe_pow(a, b)
            elif op == _MIN:
                r = min(a, b)
            elif op == _MAX:
                r = max(a, b)
            elif op == _LT:
                r = 1.0 if a < b else 0.0
            elif op == _LE:
                r = 1.0 if a <= b else 0.0
            elif op == _GT:
                r = 1.0 if a > b else 0.0
            elif op == _GE:
                r = 1.0 if a >= b else 0.0
            elif op == _EQ:
                r = 1.0 if a == b else 0.0
            elif op == _NE:
                r = 1.0 if a != b else 0.0
            elif op == _AND:
                r = 1.0 if (a != 0.0 and b != 0.0) else 0.0
            else:
                r = 1.0 if (a != 0.0 or b != 0.0) else 0.0
            top -= 1
            stack[top - 1] = r
    return stack[top - 1] if top > 0 else 0.0

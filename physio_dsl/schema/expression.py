"""A restricted arithmetic language for reward terms, parsed with a whitelist.

An expression such as ``0.5 * (achieved / max(baseline, 1)) ** 2 - 0.1 * abs(pe - 3)`` is
parsed with :mod:`ast`, every node is checked against a whitelist (no attribute access, no
subscripts, no calls but the few math functions below, no names outside :data:`VARIABLES`),
and compiled to a postfix program of ``(opcode, argument)`` pairs that a numba stack machine
evaluates. Nothing here imports numpy or numba, so validation stays instant.

Arithmetic is *safe* so that a reward never turns into NaN mid-training: ``x / 0`` is 0,
``sqrt`` of a negative number is 0, and ``log`` of a non-positive number is ``log(1e-12)``.
"""

import ast

__all__ = [
    "VARIABLES",
    "FUNCTIONS",
    "Op",
    "ExpressionError",
    "compile_expression",
    "evaluate_program",
]

# Per-set quantities an expression may read; the index is the slot the kernel fills.
VARIABLES: dict[str, str] = {
    "achieved": "repetitions the patient achieved in this set (Eq. 1)",
    "baseline": "repetitions the patient could do in this set (hidden from the robot)",
    "instructed": "repetitions the robot instructed",
    "goal": "goal repetitions of this set in the exercise plan",
    "pe": "perceived exertion of this set, Borg CR10 (0-10)",
    "action": "the chosen adjustment as a fraction of the goal, e.g. 0.1 for +10%",
    "set": "the set number, 1-based",
    "n_sets": "the number of sets in the session",
    "optimal_pe": "the patient profile's optimal perceived exertion (3.0 by default)",
    "rom": "the set's range of motion in degrees under the patient profile's declared ROM "
    "decline (its rom; a plan whose reward reads it needs every patient to declare one)",
}
VARIABLE_INDEX: dict[str, int] = {name: i for i, name in enumerate(VARIABLES)}
CONSTANTS: dict[str, float] = {"pi": 3.141592653589793, "e": 2.718281828459045}


class Op:
    """Opcodes of the postfix program (kept as plain ints so numba can switch on them)."""

    CONST = 0
    VAR = 1
    ADD = 2
    SUB = 3
    MUL = 4
    DIV = 5
    POW = 6
    NEG = 7
    ABS = 8
    MIN = 9
    MAX = 10
    SQRT = 11
    EXP = 12
    LOG = 13
    LT = 14
    LE = 15
    GT = 16
    GE = 17
    EQ = 18
    NE = 19
    WHERE = 20
    CLIP = 21
    AND = 22
    OR = 23
    NOT = 24


# name -> (opcode, number of arguments)
FUNCTIONS: dict[str, tuple[int, int]] = {
    "abs": (Op.ABS, 1),
    "min": (Op.MIN, 2),
    "max": (Op.MAX, 2),
    "sqrt": (Op.SQRT, 1),
    "exp": (Op.EXP, 1),
    "log": (Op.LOG, 1),
    "clip": (Op.CLIP, 3),
}
_BINARY = {
    ast.Add: Op.ADD,
    ast.Sub: Op.SUB,
    ast.Mult: Op.MUL,
    ast.Div: Op.DIV,
    ast.Pow: Op.POW,
}
_COMPARE = {
    ast.Lt: Op.LT,
    ast.LtE: Op.LE,
    ast.Gt: Op.GT,
    ast.GtE: Op.GE,
    ast.Eq: Op.EQ,
    ast.NotEq: Op.NE,
}
MAX_LENGTH = 500
MAX_OPS = 256


class ExpressionError(ValueError):
    """A rejected expression, with the 1-based column of the offending part."""

    def __init__(self, message: str, col: int = 1) -> None:
        self.message = message
        self.col = col
        super().__init__(message, col)

    def __str__(self) -> str:
        return f"{self.message} (at column {self.col})"


def compile_expression(text: str) -> list[tuple[int, float]]:
    """Parse ``text`` against the whitelist and return its postfix program.

    Raises:
        ExpressionError: the text is not valid Python syntax or uses anything not allowed.
    """
    if not text.strip():
        raise ExpressionError("the expression is empty")
    if len(text) > MAX_LENGTH:
        raise ExpressionError(f"the expression is longer than {MAX_LENGTH} characters")
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        raise ExpressionError(f"syntax error: {exc.msg}", exc.offset or 1) from None
    program: list[tuple[int, float]] = []
    _emit(tree.body, program)
    if len(program) > MAX_OPS:
        raise ExpressionError(f"the expression is too complex (more than {MAX_OPS} operations)")
    return program


def _col(node: ast.AST) -> int:
    return getattr(node, "col_offset", 0) + 1


def _emit(node: ast.AST, out: list[tuple[int, float]]) -> None:
    if isinstance(node, ast.Constant):
        if isinstance(node.value, bool) or not isinstance(node.value, int | float):
            raise ExpressionError(f"only numbers are allowed, not {node.value!r}", _col(node))
        out.append((Op.CONST, float(node.value)))
    elif isinstance(node, ast.Name):
        if node.id in VARIABLE_INDEX:
            out.append((Op.VAR, float(VARIABLE_INDEX[node.id])))
        elif node.id in CONSTANTS:
            out.append((Op.CONST, CONSTANTS[node.id]))
        else:
            allowed = ", ".join([*VARIABLES, *CONSTANTS])
            raise ExpressionError(f"unknown name '{node.id}' (allowed: {allowed})", _col(node))
    elif isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
        _emit(node.left, out)
        _emit(node.right, out)
        out.append((_BINARY[type(node.op)], 0.0))
    elif isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub | ast.UAdd | ast.Not):
        _emit(node.operand, out)
        if isinstance(node.op, ast.USub):
            out.append((Op.NEG, 0.0))
        elif isinstance(node.op, ast.Not):
            out.append((Op.NOT, 0.0))
    elif isinstance(node, ast.Compare):
        if len(node.ops) != 1 or type(node.ops[0]) not in _COMPARE:
            raise ExpressionError(
                "use one comparison at a time (<, <=, >, >=, ==, !=); join with 'and'",
                _col(node),
            )
        _emit(node.left, out)
        _emit(node.comparators[0], out)
        out.append((_COMPARE[type(node.ops[0])], 0.0))
    elif isinstance(node, ast.BoolOp):
        op = Op.AND if isinstance(node.op, ast.And) else Op.OR
        _emit(node.values[0], out)
        for value in node.values[1:]:
            _emit(value, out)
            out.append((op, 0.0))
    elif isinstance(node, ast.IfExp):
        _emit(node.test, out)
        _emit(node.body, out)
        _emit(node.orelse, out)
        out.append((Op.WHERE, 0.0))
    elif isinstance(node, ast.Call):
        name = node.func.id if isinstance(node.func, ast.Name) else None
        if name not in FUNCTIONS:
            allowed = ", ".join(FUNCTIONS)
            shown = name or ast.unparse(node.func)
            raise ExpressionError(
                f"calling '{shown}' is not allowed (functions: {allowed})", _col(node)
            )
        opcode, arity = FUNCTIONS[name]
        if node.keywords or len(node.args) != arity:
            raise ExpressionError(
                f"{name}() takes exactly {arity} positional argument(s)", _col(node)
            )
        for arg in node.args:
            _emit(arg, out)
        out.append((opcode, 0.0))
    else:
        what = type(node).__name__
        if isinstance(node, ast.Attribute):
            what = "attribute access"
        elif isinstance(node, ast.Subscript):
            what = "indexing"
        raise ExpressionError(f"{what} is not allowed in a reward expression", _col(node))


def _safe_div(a: float, b: float) -> float:
    return 0.0 if b == 0.0 else a / b


def _safe_pow(a: float, b: float) -> float:
    # Undefined or overflowing powers are 0, exactly as in the numba stack machine.
    if (a < 0.0 and b != float(int(b))) or (a == 0.0 and b < 0.0):
        return 0.0
    try:
        value = float(a**b)
    except OverflowError:
        return 0.0
    return value if abs(value) != float("inf") else 0.0


def _binary(opcode: int, a: float, b: float) -> float:
    if opcode == Op.ADD:
        return a + b
    if opcode == Op.SUB:
        return a - b
    if opcode == Op.MUL:
        return a * b
    if opcode == Op.DIV:
        return _safe_div(a, b)
    if opcode == Op.POW:
        return _safe_pow(a, b)
    if opcode == Op.MIN:
        return min(a, b)
    if opcode == Op.MAX:
        return max(a, b)
    comparisons = {
        Op.LT: a < b,
        Op.LE: a <= b,
        Op.GT: a > b,
        Op.GE: a >= b,
        Op.EQ: a == b,
        Op.NE: a != b,
        Op.AND: a != 0.0 and b != 0.0,
        Op.OR: a != 0.0 or b != 0.0,
    }
    return 1.0 if comparisons[opcode] else 0.0


def evaluate_program(program: list[tuple[int, float]], values: list[float]) -> float:
    """Evaluate a postfix program in pure Python (the reference twin of the numba machine)."""
    import math

    stack: list[float] = []
    for opcode, arg in program:
        if opcode == Op.CONST:
            stack.append(arg)
        elif opcode == Op.VAR:
            stack.append(values[int(arg)])
        elif opcode in (Op.NEG, Op.ABS, Op.SQRT, Op.EXP, Op.LOG, Op.NOT):
            x = stack.pop()
            if opcode == Op.NEG:
                stack.append(-x)
            elif opcode == Op.ABS:
                stack.append(abs(x))
            elif opcode == Op.SQRT:
                stack.append(math.sqrt(x) if x > 0 else 0.0)
            elif opcode == Op.EXP:
                stack.append(math.exp(min(x, 700.0)))
            elif opcode == Op.LOG:
                stack.append(math.log(x) if x > 0 else math.log(1e-12))
            else:
                stack.append(1.0 if x == 0.0 else 0.0)
        elif opcode in (Op.WHERE, Op.CLIP):
            c = stack.pop()
            b = stack.pop()
            a = stack.pop()
            if opcode == Op.WHERE:
                stack.append(b if a != 0.0 else c)
            else:
                stack.append(min(max(a, b), c))
        else:
            b = stack.pop()
            a = stack.pop()
            stack.append(_binary(opcode, a, b))
    return stack[-1]

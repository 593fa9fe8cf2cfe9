"""Generated numba code: a plan's declared reward compiled into the session kernels.

A reward spec becomes one straight-line ``reward_terms`` function (each term's formula
written out, expressions translated from their validated postfix programs into numba
source over the safe operators); its numbers (weights, powers, targets, band bounds)
stay data in ``RewardArrays.params``, so rewards that differ only in numbers share code.
The source, together with the kernel template (:mod:`physio_dsl.kernels.session_template`),
is written to a real ``.py`` file in the kernel cache, named by a hash of the text, and
imported from there: numba's ``cache=True`` then keeps the machine code across processes
(it cannot cache functions made by ``exec``).

This module does not import numba; :func:`load_kernels` imports the generated module,
which does.
"""

from __future__ import annotations

import ast
import functools
import hashlib
import importlib.util
import math
import os
import sys
import threading
from importlib import resources
from pathlib import Path
from types import ModuleType
from typing import NamedTuple

from ..atomic import write_text_atomic
from ..errors import PhysioError
from ..schema.expression import VARIABLES, Op, compile_expression
from ..schema.reward import ExpressionTerm, PEDeviationTerm, RepsRatioTerm, RewardSpec
from .tables import POLICY_CODES

__all__ = [
    "KernelSwitches",
    "RewardProgram",
    "reward_program",
    "kernel_source",
    "kernel_cache_dir",
    "load_kernels",
]

CACHE_ENV = "PHYSIO_KERNEL_CACHE"
_HOOK_IMPORT_START = "from ._model_hooks import ("
_MODULE_PREFIX = "physio_kernels_"
_loaded: dict[str, ModuleType] = {}
_lock = threading.Lock()

# The expression language's names as the generated code's local variables, and the field
# of SetFacts each is read from.
_FACT = {
    "achieved": "achieved",
    "baseline": "baseline",
    "instructed": "instructed",
    "goal": "goal",
    "pe": "pe",
    "action": "action",
    "set": "set_number",
    "n_sets": "n_sets",
    "optimal_pe": "optimal_pe",
    "rom": "rom",
}
_NAMES = list(VARIABLES)
# Each operator's numba source, from its operands in program order ({0} pushed first).
_SOURCE: dict[int, str] = {
    Op.ADD: "({0} + {1})",
    Op.SUB: "({0} - {1})",
    Op.MUL: "({0} * {1})",
    Op.DIV: "safe_div({0}, {1})",
    Op.POW: "safe_pow({0}, {1})",
    Op.MIN: "min({0}, {1})",
    Op.MAX: "max({0}, {1})",
    Op.LT: "truth({0} < {1})",
    Op.LE: "truth({0} <= {1})",
    Op.GT: "truth({0} > {1})",
    Op.GE: "truth({0} >= {1})",
    Op.EQ: "truth({0} == {1})",
    Op.NE: "truth({0} != {1})",
    Op.AND: "truth({0} != 0.0 and {1} != 0.0)",
    Op.OR: "truth({0} != 0.0 or {1} != 0.0)",
    Op.NEG: "(-{0})",
    Op.ABS: "abs({0})",
    Op.SQRT: "safe_sqrt({0})",
    Op.EXP: "safe_exp({0})",
    Op.LOG: "safe_log({0})",
    Op.NOT: "truth({0} == 0.0)",
    Op.WHERE: "({1} if {0} != 0.0 else {2})",
    Op.CLIP: "min(max({0}, {1}), {2})",
}
_ARITY = {op: source.count("{") - source.count("{{") for op, source in _SOURCE.items()}


class RewardProgram:
    """A reward's generated source and the numbers it reads from ``params``."""

    def __init__(self, source: str, params: list[float]) -> None:
        self.source = source
        self.params = params


def _expression_source(text: str) -> tuple[str, set[str]]:
    """numba source of a validated expression (same operations, same order) and its names."""
    stack: list[str] = []
    used: set[str] = set()
    for op, arg in compile_expression(text):
        if op == Op.CONST:
            stack.append(repr(float(arg)))
        elif op == Op.VAR:
            name = _NAMES[int(arg)]
            used.add(name)
            stack.append(f"x_{name}")
        elif op in _SOURCE:
            n = _ARITY[op]
            operands = stack[len(stack) - n :]
            del stack[len(stack) - n :]
            stack.append(_SOURCE[op].format(*operands))
        else:  # pragma: no cover - every opcode has a source above
            raise PhysioError(f"unknown opcode {op} in reward expression")
    return stack[-1], used


def reward_program(reward: RewardSpec) -> RewardProgram:
    """The generated ``reward_terms(reward, f, terms, row)`` of a reward spec, and its params."""
    params: list[float] = []

    def param(value: float) -> str:
        params.append(float(value))
        return f"w[{len(params) - 1}]"

    lines = [
        "@njit(cache=True, inline='always', error_model='numpy')",
        "def reward_terms(reward, f, terms, row):",
        '    """The declared reward of one set: each raw term into ``terms[row]``, the clipped',
        '    weighted sum returned."""',
        "    w = reward.params",
        "    total = 0.0",
    ]
    for t, term in enumerate(reward.terms):
        lines.append(f"    # term {t}: {term.name} ({term.kind})")
        weight = param(term.weight)
        if isinstance(term, RepsRatioTerm):
            power = param(term.power)
            lines.append("    ratio = f.achieved / max(f.baseline, 1)")
            lines.append(f"    v = ratio * ratio if {power} == 2.0 else ratio**{power}")
        elif isinstance(term, PEDeviationTerm):
            target = param(term.target)
            # The last band is the catch-all (its bound is infinite): no test for it.
            alphas = [
                (param(b.upper), b.at_most is not None, param(b.alpha)) for b in term.bands[:-1]
            ]
            lines.append(f"    dev = f.pe - {target}")
            lines.append(f"    alpha = {param(term.bands[-1].alpha)}")
            # From the last band up, so the first band that holds wins; each value is
            # loaded before its test, which makes it a select, not a branch on the PE.
            for upper, inclusive, value in reversed(alphas):
                cmp = "<=" if inclusive else "<"
                lines.append(f"    band = {value}")
                lines.append(f"    alpha = band if f.pe {cmp} {upper} else alpha")
            lines.append("    v = 1.0 - dev * dev / alpha")
        elif isinstance(term, ExpressionTerm):
            source, used = _expression_source(term.expr)
            for name in sorted(used):
                lines.append(f"    x_{name} = float(f.{_FACT[name]})")
            lines.append(f"    v = {source}")
        else:  # pragma: no cover - the schema admits no other kind
            raise PhysioError(f"unknown reward term kind {term.kind!r}")
        lines.append(f"    terms[row, {t}] = v")
        lines.append(f"    total += {weight} * v")
    lines.append("    return min(max(total, reward.clip_low), reward.clip_high)")
    return RewardProgram("\n".join(lines) + "\n", params)


@functools.cache
def _template() -> str:
    # Read once per process: every SessionCore and simulation asks for its model's module.
    return resources.files("physio_dsl.kernels").joinpath("session_template.py").read_text()


@functools.cache
def _building_blocks() -> str:
    """A digest of every kernel source file the generated module inlines.

    numba's cache checks only the generated file's own stamp, not the functions it inlines
    from ``physio_dsl.kernels``; naming the file by them too means a changed building
    block can never run from stale machine code.
    """
    digest = hashlib.sha256()
    folder = resources.files("physio_dsl.kernels")
    for entry in sorted(folder.iterdir(), key=lambda e: e.name):
        if entry.name.endswith(".py"):
            digest.update(entry.name.encode() + b"\0" + entry.read_bytes())
    return digest.hexdigest()


@functools.cache
def _log_fields() -> tuple[tuple[str, str, str, float], ...]:
    """(name, dtype, width, fill) of each ``SetLog`` field, in order, read from its one
    declaration in physio_dsl/kernels/buffers.py (compile and kernels are sibling layers:
    this module reads the file, it does not import it)."""
    text = resources.files("physio_dsl.kernels").joinpath("buffers.py").read_text()
    tree = ast.parse(text)
    body = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == "SetLog").body
    fields: list[tuple[str, str, str, float]] = []
    for node in body:
        if not (isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name)):
            continue
        annotation = node.annotation
        assert isinstance(annotation, ast.Subscript) and isinstance(annotation.slice, ast.Tuple)
        call = annotation.slice.elts[1]  # Annotated[np.ndarray, LogField(...)]
        assert isinstance(call, ast.Call)
        given = dict(zip(("dtype", "column", "width", "fill"), call.args, strict=False))
        given.update({k.arg: k.value for k in call.keywords if k.arg})
        values = {
            k: math.nan if ast.unparse(v) == "math.nan" else ast.literal_eval(v)
            for k, v in given.items()
        }
        width, fill = values.get("width", ""), values.get("fill", 0.0)
        fields.append((node.target.id, str(values["dtype"]), str(width), float(fill)))
    return tuple(fields)


# A field's per-set shape by its declared width (sim.records' record_arrays: the same).
_WIDTH = {"": "n_sets", "terms": "(n_sets, n_terms)", "guard": "(n_sets, GUARD_COLUMNS)"}


def _log_source() -> list[str]:
    """``log_row`` and ``session_log``, written out field by field from ``SetLog``'s
    declaration, so that a field added there is in every kernel's logs.

    ``log_row`` is called, not inlined: its row of views, copied through every inlined
    call, was a tenth of a first compile's IR (a reference count per view each time); a
    call costs the drivers one per session (the set-by-set batch: per session and set).
    They are compiled without numba's C-callable wrapper, as every kernel (see the template);
    ``log_row``, which only kernels call, without the Python one too: boxing its row of
    views back to Python was most of its compile (a cold first simulation's 0.2-0.4 s).
    """
    names = [name for name, *_ in _log_fields()]
    row = [f"        log.{name}[e]," for name in names]
    fresh = []
    for _, dtype, width, fill in _log_fields():
        value = "np.nan" if math.isnan(fill) else repr(int(fill) if dtype == "int64" else fill)
        fresh.append(f"        np.full({_WIDTH[width]}, {value}, dtype=np.{dtype}),")
    return [
        "",
        "",
        '@njit(cache=True, error_model="numpy", no_cpython_wrapper=True, **NO_CFUNC)',
        "def log_row(log, e):",
        '    """Session ``e`` of a [episodes, sets] log, as a [sets] log of views."""',
        "    return SetLog(",
        *row,
        "    )",
        "",
        "",
        '@njit(cache=True, error_model="numpy", **NO_CFUNC)',
        "def session_log(n_sets, n_terms):",
        '    """A one-session [sets] log, every field at its declared fill (``n_terms``',
        '    reward-term columns), as sim.records\' record_arrays makes them."""',
        "    return SetLog(",
        *fresh,
        "    )",
    ]


class KernelSwitches(NamedTuple):
    """The compile-time switches of a model's kernels: each off compiles its work out (a
    branch on a runtime flag would cost the hot loop reference counting).

    ``safety`` False (the plan declares no limits) compiles the shield out of every
    kernel, ``belief`` False (no ``belief_capacity`` state feature) the posterior;
    ``carry`` False (no ``last_session_pe`` feature) reads nothing carried from a last
    session; ``oracle`` True (the batch kernel runs the oracle) compiles the oracle's search
    over the actions with the hidden truth, ``planner`` True (the batch kernel runs the
    belief policy) its posterior kept set by set and the planning with it: each is left out
    of every other policy's kernels (the oracle's is a quarter of a first compile, the
    planner more than the rest of the kernel), and neither of the oracle's and the belief
    policy's modules compiles the other's; ``pain`` False (no patient reports pain, no
    ``stop_if_pain``) draws no simulated pain; ``rom`` False (no patient declares a ROM
    decline, no ``last_rom_band`` feature) measures no range of motion; ``explore`` > 0
    (the plan declares exploration) makes the batch kernel's policies explore with that
    epsilon within the limits and log each action's probability (0: no exploration is
    compiled, nothing is drawn); ``perception`` False (the robot's perception is exact: no
    miss, extra count, unrecognised answer, spread or rounding) compiles the perception
    draws and their tests out.
    """

    safety: bool = False
    belief: bool = False
    carry: bool = False
    oracle: bool = False
    planner: bool = False
    pain: bool = False
    rom: bool = False
    explore: float = 0.0
    perception: bool = False


def kernel_source(reward_source: str, switches: KernelSwitches = KernelSwitches()) -> str:
    """The whole generated module: the template with the model's hooks and ``switches``
    written in."""
    safety, belief, carry, oracle, planner, pain, rom, explore, perception = switches
    template = _template()
    start = template.index(_HOOK_IMPORT_START)
    end = template.index(")\n", start) + 2
    hooks = [
        "from physio_dsl.kernels.safe_math import (  # noqa: F401 (used by expressions)",
        "    safe_div,",
        "    safe_exp,",
        "    safe_log,",
        "    safe_pow,",
        "    safe_sqrt,",
        "    truth,",
        ")",
        "from physio_dsl.kernels.safety import GUARD_COLUMNS",
        "",
        *(f"POLICY_{name.upper()} = {code}" for name, code in POLICY_CODES.items()),
        f"SAFETY_ON = {bool(safety)}",
        f"BELIEF_ON = {bool(belief)}",
        f"CARRY_ON = {bool(carry)}",
        f"ORACLE_ON = {bool(oracle)}",
        f"PLANNER_ON = {bool(planner)}",
        f"PAIN_ON = {bool(pain)}",
        f"ROM_ON = {bool(rom)}",
        f"EXPLORE_ON = {explore > 0.0}",
        f"EXPLORE_EPSILON = {float(explore)!r}",
        f"PERCEPTION_ON = {bool(perception)}",
        *_log_source(),
        "",
        "",
        reward_source,
    ]
    header = (
        "# Generated by physio_dsl.compile.codegen from physio_dsl/kernels/session_template.py\n"
        "# and a reward spec; do not edit (the file name is a hash of this text).\n"
    )
    return header + template[:start] + "\n".join(hooks) + template[end:]


def kernel_cache_dir() -> Path:
    """Where generated kernel modules live: $PHYSIO_KERNEL_CACHE or the user cache folder."""
    env = os.environ.get(CACHE_ENV)
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "physio" / "kernels"


def load_kernels(reward_source: str, switches: KernelSwitches = KernelSwitches()) -> ModuleType:
    """The compiled kernel module of a reward under ``switches`` (written and imported
    once per process)."""
    import numba

    from .. import __version__

    source = kernel_source(reward_source, switches)
    stamp = f"{__version__}\n{numba.__version__}\n{_building_blocks()}\n{source}"
    digest = hashlib.sha256(stamp.encode()).hexdigest()[:20]
    with _lock:
        module = _loaded.get(digest)
        if module is not None:
            return module
        name = _MODULE_PREFIX + digest
        folder = kernel_cache_dir()
        path = folder / f"{name}.py"
        try:
            folder.mkdir(parents=True, exist_ok=True)
            # Written once and never rewritten: numba's cache is keyed on the file's stamp.
            if not path.exists() or path.read_text() != source:
                write_text_atomic(path, source)
        except OSError as exc:
            raise PhysioError(
                f"cannot write the kernel cache {folder}: {exc.strerror or exc} "
                f"(set {CACHE_ENV} to a writable folder)"
            ) from None
        spec = importlib.util.spec_from_file_location(name, path)
        if spec is None or spec.loader is None:  # pragma: no cover - a .py path always loads
            raise PhysioError(f"cannot import the generated kernels {path}")
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        spec.loader.exec_module(module)
        _loaded[digest] = module
        return module

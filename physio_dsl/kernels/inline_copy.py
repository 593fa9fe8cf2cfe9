"""numba's inliner with one copy of a callee's IR per call site instead of one per block.

numba's ``InlineWorker.inline_ir`` (0.68) deep-copies the callee's IR block by block,
and every block refers to the callee's whole variable scope, so each block's copy copies
the scope again (blocks x variables per call site); it then copies the copy once more as
an "unmutated original" that both of numba's callers discard (numba issue 8989; the same
fix is numba-cuda pull request 689). The kernels nest ``inline="always"`` building blocks
three and four deep, so this was a tenth of a cold first simulation's CPU time.

:func:`apply` rewrites those lines of numba's own source: the blocks are copied in one
``deepcopy`` (one memo: the scope once, shared by the copied blocks as it is by the
originals) and the original is the IR numba was given, which it does not mutate. The IR
that reaches type inference is the same, so the machine code is too. When numba's source
is not the one this was written for, nothing is changed and numba's own copy runs
(``APPLIED`` says which; a test pins it for the locked numba).
"""

from __future__ import annotations

import inspect
import textwrap

from numba.core import inline_closurecall

__all__ = ["APPLIED", "apply"]

# The lines of numba 0.68's InlineWorker.inline_ir (dedented) this rewrites, and with what.
_REWRITES = (
    (
        """        kernel_copy.blocks = {}
        for block_label, block in the_ir.blocks.items():
            new_block = copy.deepcopy(the_ir.blocks[block_label])
            kernel_copy.blocks[block_label] = new_block
""",
        """        kernel_copy.blocks = copy.deepcopy(the_ir.blocks)
""",
    ),
    (
        """    callee_ir = copy_ir(callee_ir)
""",
        """    callee_ir_original = callee_ir
    callee_ir = copy_ir(callee_ir)
""",
    ),
    (
        """    callee_ir_original = copy_ir(callee_ir)
""",
        "",
    ),
)


def apply() -> bool:
    """Install the one-copy ``inline_ir`` in numba; False (nothing changed) when numba's
    source is not the one the rewrites were written for."""
    worker = inline_closurecall.InlineWorker
    if getattr(worker.inline_ir, "_one_copy", False):
        return True
    try:
        source = textwrap.dedent(inspect.getsource(worker.inline_ir))
    except (OSError, TypeError):  # numba installed without its .py sources
        return False
    for old, new in _REWRITES:
        if source.count(old) != 1:
            return False
        source = source.replace(old, new)
    namespace = dict(vars(inline_closurecall))
    code = compile(source, f"<one-copy inline_ir of {inline_closurecall.__file__}>", "exec")
    exec(code, namespace)
    one_copy = namespace["inline_ir"]
    one_copy._one_copy = True
    setattr(worker, "inline_ir", one_copy)  # noqa: B010 (a method replaced on purpose)
    return True


APPLIED = apply()

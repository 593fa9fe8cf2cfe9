"""numba options shared by every kernel that is compiled on its own (not inlined)."""

from __future__ import annotations

from typing import Any

# Imported for its effect: numba's inliner then copies a callee's IR once per call site
# (every module that compiles a kernel imports this one before it compiles).
from . import inline_copy  # noqa: F401

__all__ = ["NO_CFUNC"]

# No C-callable wrapper: only a function passed as a first-class value needs one, and for
# the drivers' dozens of array arguments it cost a first simulation's compile time for
# nothing. (A dict, because numba's type stubs do not list the option.)
NO_CFUNC: dict[str, Any] = {"no_cfunc_wrapper": True}

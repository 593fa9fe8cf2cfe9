"""numba options shared by every kernel that is compiled on its own (not inlined)."""

from __future__ import annotations

from typing import Any

__all__ = ["NO_CFUNC"]

# No C-callable wrapper: only a function passed as a first-class value needs one, and for
# the drivers' dozens of array arguments it cost a first simulation's compile time for
# nothing. (A dict, because numba's type stubs do not list the option.)
NO_CFUNC: dict[str, Any] = {"no_cfunc_wrapper": True}

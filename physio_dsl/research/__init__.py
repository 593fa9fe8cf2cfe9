"""Research at scale: declared sweeps (Optuna), Ray backends, and cohorts streamed in chunks.

Optuna and Ray are optional (the ``research`` extra) and imported only when used.
"""

from __future__ import annotations

from .backend import Backend, LocalBackend, RayBackend, open_backend

__all__ = ["Backend", "LocalBackend", "RayBackend", "open_backend"]

"""physio: a declarative simulation DSL and reinforcement learning for robot-led physiotherapy.

Clinicians write exercise plans and patient profiles in YAML; :mod:`physio_dsl.loader`
validates them (pydantic, no numba); :mod:`physio_dsl.compile` turns them into arrays;
:mod:`physio_dsl.kernels` simulates the paper's patient model in numba;
:mod:`physio_dsl.sim` runs sessions in batch or set by set.

Importing this package is cheap: subpackages load numba or torch only when used.
"""

from __future__ import annotations

__version__ = "0.1.0"
__all__ = ["__version__"]

"""The compiled kernels' arguments built from a compiled model and NumPy arrays."""

from __future__ import annotations

import numpy as np

from ..compile import CompiledModel
from ..compile.arrays import HypothesisArrays
from ..compile.tables import KERNEL_POLICIES, POLICY_CODES
from ..errors import PhysioError
from ..kernels.buffers import Cells, KernelModel

__all__ = ["kernel_model", "cells", "policy_code", "NO_TABLE"]

# The Q-table argument of a policy that reads none (the kernels' types stay fixed): one
# state never visited, so its lookup (made on every set, see ``choose``) stops at once.
NO_TABLE = np.full((1, 1), np.nan, dtype=np.float64)


def kernel_model(model: CompiledModel) -> KernelModel:
    """The model as the compiled kernels take it (one argument)."""
    return KernelModel(
        model.session,
        model.cohort,
        model.reward,
        model.state,
        model.perception,
        model.safety,
        model.actions,
    )


def cells(
    patient_idx: np.ndarray,
    pattern_idx: np.ndarray,
    seed: int,
    offset: int,
    noise_sd: float | None,
    capacity: np.ndarray | None = None,
    carried_pe: np.ndarray | None = None,
) -> Cells:
    """Sessions numbered from ``offset``; ``noise_sd`` None keeps each patient's own noise;
    ``capacity`` scales each session's capacity (None: 1.0 for all); ``carried_pe`` is each
    session's last-session mean heard PE (None: NaN for all, nothing carried)."""
    n = int(np.shape(patient_idx)[0])
    scale = np.ones(n) if capacity is None else np.ascontiguousarray(capacity, dtype=np.float64)
    if scale.shape != (n,):
        raise ValueError(f"capacity needs one value per session ({n}), got {scale.shape}")
    carried = (
        np.full(n, np.nan)
        if carried_pe is None
        else np.ascontiguousarray(carried_pe, dtype=np.float64)
    )
    if carried.shape != (n,):
        raise ValueError(f"carried_pe needs one value per session ({n}), got {carried.shape}")
    return Cells(
        np.ascontiguousarray(patient_idx, dtype=np.int64),
        np.ascontiguousarray(pattern_idx, dtype=np.int64),
        np.uint64(seed),
        int(offset),
        -1.0 if noise_sd is None else float(noise_sd),
        scale,
        carried,
    )


def policy_code(
    policy: str,
    q_table: np.ndarray | None,
    model: CompiledModel,
    hypotheses: HypothesisArrays | None = None,
) -> int:
    """The kernels' code of a built-in policy, of ``"table"`` with a Q-table of the
    model's shape [states, actions], or of ``"belief"`` with its hypotheses."""
    if policy == "table":
        if q_table is None or q_table.shape != (model.state.n_states, model.actions.shape[0]):
            raise PhysioError(
                "a tabular policy needs a Q-table of shape "
                f"({model.state.n_states}, {model.actions.shape[0]})"
            )
        return POLICY_CODES["table"]
    if policy == "belief":
        if hypotheses is None or hypotheses.pattern.shape[0] == 0:
            raise PhysioError("the belief policy needs its hypotheses over the cohort's patterns")
        return POLICY_CODES["belief"]
    if policy not in KERNEL_POLICIES:
        raise PhysioError(f"unknown policy '{policy}' (built-in: {', '.join(KERNEL_POLICIES)})")
    return POLICY_CODES[policy]

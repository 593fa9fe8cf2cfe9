"""Summaries of a simulated evaluation: per cell, per tolerance and per set."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..schema import TOLERANCES
from ..simulate import SimulationResult

__all__ = ["summarize", "per_set_curves"]


def _measures(result: SimulationResult, sel: np.ndarray) -> dict[str, Any]:
    diff = result.instructed[sel] - result.baseline[sel]
    return {
        "episodes": int(sel.sum()),
        "mean_episode_reward": float(result.returns[sel].mean()),
        "mean_instructed_minus_baseline": float(diff.mean()),
        "mean_pe": float(result.pe[sel].mean()),
    }


def summarize(result: SimulationResult) -> dict[str, Any]:
    """Overall, per-tolerance and per-cell means (the paper's measures)."""
    m = result.model
    pi, ki = result.patient_idx, result.pattern_idx
    cells = []
    for p, patient in enumerate(m.patient_ids):
        for k, pattern in enumerate(m.pattern_ids):
            sel = (pi == p) & (ki == k)
            if sel.any():
                tol = TOLERANCES[int(m.cohort.tolerance[p])]
                cells.append(
                    {
                        "patient": patient,
                        "tolerance": tol,
                        "pattern": pattern,
                        **_measures(result, sel),
                    }
                )
    tol_of = m.cohort.tolerance[pi]
    groups = [
        {"tolerance": tol, **_measures(result, tol_of == code)}
        for code, tol in enumerate(TOLERANCES)
        if (tol_of == code).any()
    ]
    overall = _measures(result, np.ones(result.n_episodes, dtype=bool))
    return {**overall, "tolerances": groups, "cells": cells}


def per_set_curves(result: SimulationResult) -> dict[str, dict[str, dict[str, list[float]]]]:
    """Mean instructed, baseline, PE and reward per set, by pattern then tolerance."""
    m = result.model
    tol_of = m.cohort.tolerance[result.patient_idx]
    out: dict[str, dict[str, dict[str, list[float]]]] = {}
    for k, pattern in enumerate(m.pattern_ids):
        out[pattern] = {}
        for code, tol in enumerate(TOLERANCES):
            sel = (result.pattern_idx == k) & (tol_of == code)
            if not sel.any():
                continue
            out[pattern][tol] = {
                "instructed": [round(float(x), 6) for x in result.instructed[sel].mean(axis=0)],
                "baseline": [round(float(x), 6) for x in result.baseline[sel].mean(axis=0)],
                "pe": [round(float(x), 6) for x in result.pe[sel].mean(axis=0)],
                "reward": [round(float(x), 6) for x in result.reward[sel].mean(axis=0)],
            }
    return out

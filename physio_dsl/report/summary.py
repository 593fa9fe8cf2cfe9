"""Summaries of a simulated evaluation: per cell, per tolerance and per set."""

from __future__ import annotations

from typing import Any

from ..schema import TOLERANCES
from ..sim.simulate import SimulationResult

__all__ = ["summarize", "per_set_curves"]


def summarize(result: SimulationResult) -> dict[str, Any]:
    """Overall, per-tolerance and per-cell means (the paper's measures, as ``physio eval``)."""
    from .evaluation import cell_results, group_results, overall_means

    return {
        **overall_means(result),
        "tolerances": [g.to_json() for g in group_results(result)],
        "cells": [c.to_json() for c in cell_results(result)],
    }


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

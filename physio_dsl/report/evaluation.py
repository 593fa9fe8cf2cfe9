"""Evaluate a policy over every (tolerance x pattern) cell of a plan's cohort.

Kernel-runnable policies (built-ins, learned Q-tables) take the parallel batch kernel;
others (PPO, belief) step :class:`SessionCore` sessions in lockstep, one set at a time
across all episodes. Both paths give episode ``e`` the same simulated patient (episode
index ``e`` seeds its baselines), so policies are compared on common random numbers and
the same seed gives identical numbers.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field, fields
from typing import Any

import numpy as np

from ..agents.policies import Policy, resolve_policy
from ..compile import CompiledModel
from ..compile.evaluation import plan_model
from ..errors import PhysioError
from ..loader.bundle import PlanBundle
from ..schema import TOLERANCES
from ..schema.safety import SHIELD_RULES
from ..sim.simulate import SimulationResult, cell_indices, evaluation_path, simulate_policy

__all__ = [
    "CellResult",
    "GroupResult",
    "EvaluationResult",
    "cell_results",
    "evaluate_policy",
    "group_results",
    "overall_means",
    "shield_counts",
]


@dataclass(frozen=True, kw_only=True)
class _Averages:
    """The paper's measures over some episodes; in JSON after the fields that say which."""

    episodes: int
    mean_episode_reward: float
    mean_instructed_minus_baseline: float
    mean_pe: float
    shield_activations: int = 0
    shield_rules: dict[str, int] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        """JSON-ready dict: the subclass's fields (as declared), then the measures."""
        data = asdict(self)
        measures = [f.name for f in fields(_Averages)]
        which = {k: v for k, v in data.items() if k not in measures}
        return {**which, **{k: data[k] for k in measures}}


@dataclass(frozen=True, kw_only=True)
class CellResult(_Averages):
    """Averages over the episodes of one (patient, pattern) cell."""

    patient: str
    tolerance: str
    pattern: str


@dataclass(frozen=True, kw_only=True)
class GroupResult(_Averages):
    """Averages over every episode of one tolerance group."""

    tolerance: str


@dataclass(frozen=True)
class EvaluationResult:
    """A policy's evaluation: overall, per cell and per tolerance group."""

    policy: str
    plan: str
    seed: int
    episodes_per_cell: int
    noise_sd: list[float]
    path: str  # "kernel", "batch" or "stepped" (see sim.simulate.evaluation_path)
    seconds: float
    mean_episode_reward: float
    cells: list[CellResult] = field(default_factory=list)
    tolerances: list[GroupResult] = field(default_factory=list)
    returns: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)
    shield_activations: int = 0
    shield_rules: dict[str, int] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        """JSON-ready dict (``physio eval --json``, ``physio run`` summaries)."""
        return {
            "policy": self.policy,
            "plan": self.plan,
            "seed": self.seed,
            "episodes_per_cell": self.episodes_per_cell,
            "noise_sd": self.noise_sd,
            "evaluation_path": self.path,
            "seconds": round(self.seconds, 3),
            "mean_episode_reward": self.mean_episode_reward,
            "shield_activations": self.shield_activations,
            "shield_rules": self.shield_rules,
            "tolerances": [g.to_json() for g in self.tolerances],
            "cells": [c.to_json() for c in self.cells],
        }


def shield_counts(codes: np.ndarray) -> tuple[int, dict[str, int]]:
    """(sets the safety shield changed, how many per rule) of an array of rule codes."""
    counts = np.bincount(codes.reshape(-1), minlength=len(SHIELD_RULES) + 1)
    rules = {name: int(counts[i + 1]) for i, name in enumerate(SHIELD_RULES) if counts[i + 1]}
    return int(counts[1:].sum()), rules


def _means(sim: SimulationResult, sel: np.ndarray) -> dict[str, Any]:
    # Sets a safety rule skipped were not played: they have no instruction or exertion.
    played = sim.instructed[sel] > 0
    diff = (sim.instructed[sel] - sim.baseline[sel])[played]
    pe = sim.pe[sel][played]
    activations, rules = shield_counts(sim.shield[sel])
    return {
        "episodes": int(sel.sum()),
        "mean_episode_reward": float(sim.returns[sel].mean()),
        "mean_instructed_minus_baseline": float(diff.mean()) if diff.size else float("nan"),
        "mean_pe": float(pe.mean()) if pe.size else float("nan"),
        "shield_activations": activations,
        "shield_rules": rules,
    }


def overall_means(sim: SimulationResult) -> dict[str, Any]:
    """The paper's measures over every simulated session."""
    return _means(sim, np.ones(sim.n_episodes, dtype=bool))


def cell_results(sim: SimulationResult) -> list[CellResult]:
    """The paper's measures in every (patient, pattern) cell that has sessions."""
    m = sim.model
    out = []
    for p, patient in enumerate(m.patient_ids):
        for k, pattern in enumerate(m.pattern_ids):
            sel = (sim.patient_idx == p) & (sim.pattern_idx == k)
            if sel.any():
                tol = TOLERANCES[int(m.cohort.tolerance[p])]
                out.append(
                    CellResult(patient=patient, tolerance=tol, pattern=pattern, **_means(sim, sel))
                )
    return out


def group_results(sim: SimulationResult) -> list[GroupResult]:
    """The paper's measures per exertion tolerance group."""
    tol_of = sim.model.cohort.tolerance[sim.patient_idx]
    return [
        GroupResult(tolerance=tol, **_means(sim, tol_of == code))
        for code, tol in enumerate(TOLERANCES)
        if (tol_of == code).any()
    ]


def evaluate_policy(
    bundle_or_model: PlanBundle | CompiledModel,
    policy: Policy | str,
    episodes_per_cell: int = 500,
    seed: int = 0,
    noise_sd: float | None = None,
) -> EvaluationResult:
    """Evaluate ``policy`` with ``episodes_per_cell`` sessions in every cohort cell.

    A :class:`PlanBundle` is compiled with the paper's state and actions and its own
    ``evaluate.noise_sd`` and ``evaluate.perception``; pass a :class:`CompiledModel` for
    another state or action set.
    ``policy`` may be a name or an artifact path (see :func:`resolve_policy`).
    """
    if episodes_per_cell < 1:
        raise PhysioError("episodes per cell must be at least 1")
    if isinstance(bundle_or_model, PlanBundle):
        model = plan_model(bundle_or_model)
        plan_name = bundle_or_model.plan.name
        if noise_sd is None:
            noise_sd = bundle_or_model.plan.evaluate.noise_sd
    else:
        model = bundle_or_model
        plan_name = "<compiled model>"
    if isinstance(policy, str):
        policy = resolve_policy(policy, model)
    pi, ki = cell_indices(model, episodes_per_cell)
    start = time.perf_counter()
    sim = simulate_policy(model, policy, pi, ki, seed=seed, noise_sd=noise_sd)
    returns = sim.returns
    path = evaluation_path(policy, model)
    seconds = time.perf_counter() - start
    cells = cell_results(sim)
    groups = group_results(sim)
    activations, rules = shield_counts(sim.shield)
    n_patients = len(model.patient_ids)
    sds = model.cohort.noise_sd if noise_sd is None else np.full(n_patients, noise_sd)
    return EvaluationResult(
        policy=policy.name,
        plan=plan_name,
        seed=seed,
        episodes_per_cell=episodes_per_cell,
        noise_sd=[float(x) for x in sds],
        path=path,
        seconds=seconds,
        mean_episode_reward=float(returns.mean()),
        cells=cells,
        tolerances=groups,
        returns=returns,
        shield_activations=activations,
        shield_rules=rules,
    )

"""A plan's evaluation: the one place its ``evaluate`` settings are read and compiled.

``physio eval``, ``physio run``, ``physio sim``, courses, sweeps, the walkthrough and the
policy pickers all run sessions on this model, so a setting the plan declares (its noise,
its perception error) reaches every one of them or none.
"""

from __future__ import annotations

from collections.abc import Sequence

from ..loader import PlanBundle
from ..schema import ActionSpec, PatientProfile, PerformancePattern, RewardSpec, StateSpec
from .compiler import CompiledModel, compile_model

__all__ = ["eval_settings", "plan_model"]


def plan_model(
    bundle: PlanBundle,
    state: StateSpec | None = None,
    actions: ActionSpec | None = None,
    *,
    patients: Sequence[PatientProfile] | None = None,
    patterns: Sequence[PerformancePattern] | None = None,
    reward: RewardSpec | None = None,
    noise_sd: float | None = None,
    perception: bool = True,
    own_noise: bool = False,
) -> CompiledModel:
    """Compile ``bundle``'s plan as it is evaluated, with the given state and actions.

    The cohort is the plan's own, with ``evaluate.noise_sd`` when declared, its reward and
    its declared perception error (``evaluate.perception``). ``patients``, ``patterns``,
    ``reward`` and ``noise_sd`` replace the plan's when given; ``perception=False`` gives
    perfect perception instead of the declared error. ``own_noise`` keeps each patient's
    own ``noise_sd`` whatever the plan declares (profiles fitted to logs carry their own).
    """
    ev = bundle.plan.evaluate
    return compile_model(
        bundle.plan,
        bundle.patients if patients is None else patients,
        bundle.patterns if patterns is None else patterns,
        bundle.reward if reward is None else reward,
        state,
        actions,
        noise_sd=None if own_noise else eval_settings(bundle, None, noise_sd)[1],
        perception=ev.perception if perception else None,
    )


def eval_settings(
    bundle: PlanBundle, seed: int | None = None, noise_sd: float | None = None
) -> tuple[int, float | None]:
    """The evaluation seed and noise: the ones given, else the plan's ``evaluate``."""
    ev = bundle.plan.evaluate
    return (
        ev.seed if seed is None else seed,
        ev.noise_sd if noise_sd is None else noise_sd,
    )

"""A live log's rewards: the plan's own reward over what was instructed, counted and heard.

A live ``physio serve`` log records no reward (the simulator computes it from quantities a
robot never sees). Where everything the plan's reward needs was logged, each set's reward
is computed here from the logged quantities by the plan's reward evaluated in Python
(:class:`~physio_dsl.schema.set_reward.SetReward`, tested against the twin's
:func:`~physio_dsl.twins.model.reward_terms`), with the robot's count standing for the
reps achieved and the heard score for the PE. Where a term needs something the log lacks
(the paper's reps term needs the patient's hidden capacity for the set; a PE term needs a
score heard after every set), the logs keep no rewards and say which field, where.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..loader.bundle import PlanBundle
from ..schema.patient import PatientProfile, PEAnchors
from ..schema.plan import ExercisePlan
from ..schema.reward import RewardSpec
from ..schema.set_reward import SetReward, term_variables
from .logs import LoggedSessions

__all__ = ["with_rewards", "plan_rewards"]

# A patient outside the plan's cohort: the scale's default optimal PE.
DEFAULT_OPTIMAL = float(PEAnchors.model_fields["optimal"].default)

# Each variable of a reward term, and the logged column that holds it.
_COLUMN = {
    "achieved": "observed_reps (the robot's count)",
    "baseline": "baseline_reps (the patient's hidden capacity for the set, which a live "
    "session cannot see)",
    "instructed": "instructed_reps",
    "goal": "goal_reps",
    "pe": "reported_pe (a score heard after every set)",
    "action": "action",
    "rom": "rom",
}


def _columns(logs: LoggedSessions) -> dict[str, np.ndarray]:
    """Each variable's logged values ([sessions, sets], NaN where not logged)."""
    missing = np.full(logs.action.shape, np.nan)

    def known(values: np.ndarray | None, absent: float) -> np.ndarray:
        if values is None:
            return missing
        return np.where(values == absent, np.nan, values.astype(np.float64))

    return {
        "achieved": logs.observed.astype(np.float64),
        "baseline": known(logs.baseline, -1),
        "instructed": logs.instructed.astype(np.float64),
        "goal": known(logs.goal, -1),
        "pe": logs.reported,
        "action": logs.action_value if logs.action_value is not None else missing,
        "rom": logs.rom if logs.rom is not None else missing,
    }


def with_rewards(
    logs: LoggedSessions, reward: RewardSpec, plan: ExercisePlan, optimal_pe: list[float]
) -> LoggedSessions:
    """``logs`` with every set's reward computed by ``reward`` from the logged quantities
    where they record none (``optimal_pe``: each session's patient's optimal PE); where a
    term needs a quantity the logs lack, the logs unchanged, their ``reward_note`` naming
    the term, the field and the first set without it."""
    if logs.n_sessions == 0 or logs.has_reward:
        return logs
    columns = _columns(logs)
    for term in reward.terms:
        for variable in (v for v in term_variables(term) if v in _COLUMN):
            absent = np.argwhere(np.isnan(columns[variable]))
            if absent.size:
                i, t = (int(k) for k in absent[0])
                return dataclasses.replace(
                    logs,
                    reward_note=(
                        f"the plan's reward '{reward.id}' term '{term.name}' needs "
                        f"{_COLUMN[variable]}, which is not logged at {logs.where(i, t)}"
                    ),
                )
    n, n_sets = logs.action.shape
    out = np.empty((n, n_sets))
    goals = plan.goal_per_set()
    set_reward = SetReward(reward)
    for i in range(n):
        for t in range(n_sets):
            # What a term needs is logged (checked above); what none needs may be NaN.
            values = {v: float(columns[v][i, t]) for v in _COLUMN}
            if math.isnan(values["goal"]):
                values["goal"] = float(goals[t])
            values.update(set=t + 1, n_sets=n_sets, optimal_pe=optimal_pe[i])
            out[i, t] = set_reward(values)
    return dataclasses.replace(
        logs,
        reward=out,
        reward_note=(
            f"computed by the plan's reward '{reward.id}' from the logged quantities (the "
            "robot's count for the reps achieved, the heard score for the PE)"
        ),
    )


def plan_rewards(
    bundle: PlanBundle, logs: LoggedSessions, reward: RewardSpec | None = None
) -> LoggedSessions:
    """:func:`with_rewards` by ``reward`` (default: ``bundle``'s), each session's optimal
    PE that of its cohort profile (by id, else by tolerance group as a live patient is
    played)."""
    by_id = {p.id: p for p in bundle.patients}
    by_tolerance: dict[str, PatientProfile] = {p.tolerance: p for p in reversed(bundle.patients)}
    optimal = []
    for pid, tolerance in zip(logs.patient, logs.tolerance, strict=True):
        profile = by_id.get(pid) or by_tolerance.get(tolerance)
        optimal.append(profile.pe.optimal if profile is not None else DEFAULT_OPTIMAL)
    return with_rewards(logs, reward or bundle.reward, bundle.plan, optimal)

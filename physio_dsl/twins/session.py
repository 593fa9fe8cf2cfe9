"""The twin's session: one whole session under a named policy, set by set.

:func:`run_session` gives the kernel's per-set records for the fixed, random, heuristic,
oracle and table policies (the tests compare them field by field). ``physio bench`` steps
the twin's equations as a gymnasium environment of its own (:mod:`physio_dsl.bench.twin_env`).
"""

from __future__ import annotations

import math
from typing import Any

from ..schema import ExercisePlan, PatientProfile, PerformancePattern
from ..schema.policy import ActionSpec, StateSpec
from ..schema.reward import RewardSpec
from ..schema.sensing import PerceptionSpec
from .model import (
    baselines,
    instructed_reps,
    pe_asked,
    perceive,
    set_outcome,
    state_code,
    true_rom,
)
from .rng import (
    STREAM_PAIN,
    STREAM_PATIENT,
    STREAM_PERCEPTION,
    STREAM_POLICY,
    STREAM_ROM,
    SplitMix,
)
from .safety import shield_set

__all__ = ["run_session"]


def _nearest(actions: list[float], fraction: float) -> int:
    """Index of the adjustment closest to ``fraction`` (the first of equally close ones)."""
    best = 0
    for i, a in enumerate(actions):
        if abs(a - fraction) < abs(actions[best] - fraction) - 1e-12:
            best = i
    return best


def _heuristic_rule(
    grid: list[float], current: int, goal: int, ins: int, observed: int, reported: float | None
) -> int:
    """The heuristic's next action index after a set that was played at ``current``."""
    if observed < ins:
        return _nearest(grid, observed / goal - 1.0)
    if reported is not None and reported >= 6.0:
        return max(current - 1, 0)
    if reported is not None and reported <= 2.0:
        return min(current + 1, len(grid) - 1)
    return current


def run_session(
    plan: ExercisePlan,
    patient: PatientProfile,
    pattern: PerformancePattern,
    reward: RewardSpec,
    policy: str,
    seed: int,
    episode: int,
    *,
    state: StateSpec | None = None,
    actions: ActionSpec | None = None,
    noise_sd: float | None = None,
    q_table: Any = None,
    perception: PerceptionSpec | None = None,
    capacity: float = 1.0,
    carried_pe: float | None = None,
) -> list[dict[str, Any]]:
    """Simulate one session in pure Python; one dict per set (the kernel's fields).

    The policy and the state see the reps observed and the PE reported through ``perception``;
    the reward uses the true ones. ``capacity`` scales the day's baselines and
    ``carried_pe`` is the mean PE reported in the last session (a course's session). The
    patient's answer reports pain as its profile's ``pain`` rates say (``pain``: none,
    mentioned, strong; None when not asked). A patient that declares a ROM decline has a
    ``rom`` per played set: the decline's ROM plus the measurement error (None: skipped).
    """
    state = state or StateSpec()
    grid = (actions or ActionSpec()).grid()
    goals = plan.goal_per_set()
    n = plan.n_sets
    sd = patient.noise_sd if noise_sd is None else noise_sd
    base = baselines(pattern, goals, sd, SplitMix(seed, episode, STREAM_PATIENT), capacity)
    policy_rng = SplitMix(seed, episode, STREAM_POLICY)
    sense_rng = SplitMix(seed, episode, STREAM_PERCEPTION)
    pain_rng = SplitMix(seed, episode, STREAM_PAIN)
    rates = patient.pain
    strong = rates.strong_rate if rates is not None else 0.0
    mentioned = rates.mentioned_rate if rates is not None else 0.0
    pains: list[str | None] = [None] * n
    rom_rng = SplitMix(seed, episode, STREAM_ROM)
    measure_sd = patient.rom.measure_sd_deg if patient.rom is not None else 0.0
    last_rom: float | None = None
    observed: list[int] = [0] * n
    instructed: list[int] = [0] * n
    reported_pe: list[float | None] = [None] * n
    last_pe: float | None = None
    heuristic = _nearest(grid, 0.0)
    fallback = heuristic  # a table's rule in unvisited states, stepped from its action
    out = []
    for s in range(n):
        goal = goals[s]
        code = state_code(
            state, plan, s, patient.tolerance, observed, instructed, last_pe, carried_pe, last_rom
        )
        if policy == "fixed":
            a = _nearest(grid, 0.0)
        elif policy == "random":
            a = policy_rng.index(len(grid))
        elif policy == "heuristic":
            a = heuristic
        elif policy == "oracle":
            scores = [set_outcome(reward, patient, goal, base[s], x, s + 1, n)[3] for x in grid]
            a = scores.index(max(scores))
        elif policy == "table":
            row = list(q_table[code])
            # A NaN row: a state never visited in training; the heuristic rule instead.
            a = fallback if math.isnan(row[0]) else row.index(max(row))
        else:
            raise ValueError(policy)
        requested = instructed_reps(goal, grid[a])
        ins, rule = shield_set(
            plan.safety, plan, s, requested, instructed, observed, reported_pe, pains
        )
        u = pain_rng.uniform()  # one draw every set, asked or not
        said = "strong" if u < strong else "mentioned" if u < strong + mentioned else "none"
        z = rom_rng.normal()  # two uniforms every set, played or not
        asked = pe_asked(plan, s)
        if ins == 0:  # skipped by a safety rule: nothing played, nothing perceived
            ach, pe, r, terms = 0, 0.0, 0.0, [0.0] * len(reward.terms)
            asked, observed_now, reported = False, 0, None
        else:
            shielded = None if ins == requested else ins
            _, ach, pe, r, terms = set_outcome(
                reward, patient, goal, base[s], grid[a], s + 1, n, shielded
            )
            observed_now, reported = perceive(perception, sense_rng, ach, pe, asked)
        instructed[s], observed[s], reported_pe[s] = ins, observed_now, reported
        rom = None
        if ins > 0 and patient.rom is not None:
            rom = max(true_rom(pe, patient) + measure_sd * z, 0.0)
            last_rom = rom
        pains[s] = said if asked else None
        if reported is not None:
            last_pe = reported
        heuristic = _heuristic_rule(grid, heuristic, goal, ins, observed_now, reported)
        fallback = _heuristic_rule(grid, a, goal, ins, observed_now, reported)
        out.append(
            {
                "set": s + 1,
                "goal_reps": goal,
                "action_index": a,
                "action": grid[a],
                "requested_reps": requested,
                "instructed_reps": ins,
                "shield": rule,
                "baseline_reps": base[s],
                "achieved_reps": ach,
                "pe_score": pe,
                "pe_asked": asked,
                "observed_reps": observed_now,
                "reported_pe": reported,
                "pain": pains[s],
                "rom": rom,
                "reward": r,
                "terms": terms,
                "state": code,
            }
        )
    return out

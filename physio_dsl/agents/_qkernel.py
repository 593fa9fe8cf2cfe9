"""The tabular Q-learning training loop, entirely inside numba.

It reuses the patient model (:mod:`physio_dsl.kernels.model`), the state encoding
(:mod:`physio_dsl.kernels.state`) and the counter-based streams (:mod:`..kernels.rng`), so a
learned table meets exactly the patients the simulator and the environment produce.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..kernels.episode import greedy_action
from ..kernels.expression import N_VARIABLES, STACK_SIZE
from ..kernels.model import achieved_reps, instructed_reps, pe_score, sample_baselines, set_reward
from ..kernels.rng import (
    STREAM_PATIENT,
    STREAM_PERCEPTION,
    STREAM_TRAIN,
    next_index,
    next_uniform,
    stream_state,
)
from ..kernels.sensing import observe_reps, report_pe
from ..kernels.state import encode_state

__all__ = ["epsilon_at", "step_size", "q_learning_kernel"]


@njit(cache=True, inline="always")
def epsilon_at(step: int, start: float, end: float, decay_steps: float) -> float:
    """Linearly decayed exploration rate at global ``step`` (flat at ``end`` afterwards)."""
    frac = min(1.0, step / decay_steps)
    return start + (end - start) * frac


@njit(cache=True, inline="always")
def step_size(constant: float, visits: int, floor: float) -> float:
    """The constant learning rate, or 1/visits floored (``constant`` <= 0 selects 1/visits)."""
    if constant > 0.0:
        return constant
    return max(1.0 / visits, floor)


@njit(cache=True)
def q_learning_kernel(
    session,
    cohort,
    reward,
    spec,
    perception,
    actions: np.ndarray,
    steps: int,
    gamma: float,
    lr_constant: float,
    lr_floor: float,
    eps_start: float,
    eps_end: float,
    eps_decay: float,
    seed: np.uint64,
    q: np.ndarray,
    visits: np.ndarray,
    returns: np.ndarray,
) -> int:
    """Train ``q`` in place for ``steps`` set-steps; return the number of finished episodes.

    Episode ``e`` draws its (patient, pattern) cell uniformly from the STREAM_TRAIN stream
    of (seed, e), which then also drives exploration; its baselines come from the
    STREAM_PATIENT stream exactly as in simulation, and what the robot perceives from the
    STREAM_PERCEPTION stream: states are built from the counted reps and the PE heard,
    rewards from the true ones. ``returns[e]`` gets each finished episode's undiscounted
    reward. A run stops mid-episode when the budget is spent.
    """
    seed = np.uint64(seed)
    n_sets = session.n_sets
    n_actions = actions.shape[0]
    n_patients = cohort.tolerance.shape[0]
    n_patterns = cohort.pattern_kind.shape[0]
    values = np.empty(cohort.knot_set.shape[1], dtype=np.float64)
    mult = np.empty(n_sets, dtype=np.float64)
    baseline = np.empty(n_sets, dtype=np.int64)
    instructed = np.zeros(n_sets, dtype=np.int64)
    observed = np.zeros(n_sets, dtype=np.int64)
    miss_rate = perception.miss_rate
    extra_rate = perception.extra_rate
    pe_bias = perception.pe_bias
    pe_sd = perception.pe_sd
    pe_round = perception.pe_round
    unrecognised_rate = perception.unrecognised_rate
    variables = np.empty(N_VARIABLES, dtype=np.float64)
    stack = np.empty(STACK_SIZE, dtype=np.float64)
    terms = np.empty(reward.prog_len.shape[0], dtype=np.float64)
    step = 0
    episode = 0
    while step < steps:
        rng = stream_state(seed, np.uint64(episode), np.uint64(STREAM_TRAIN))
        rng, p = next_index(rng, n_patients)
        rng, k = next_index(rng, n_patterns)
        patient_rng = stream_state(seed, np.uint64(episode), np.uint64(STREAM_PATIENT))
        perception_rng = stream_state(seed, np.uint64(episode), np.uint64(STREAM_PERCEPTION))
        sample_baselines(
            cohort, k, cohort.noise_sd[p], session.goal, patient_rng, values, baseline, mult
        )
        tolerance = cohort.tolerance[p]
        last_pe = np.nan
        total = 0.0
        state = encode_state(spec, session, 0, tolerance, observed, instructed, last_pe)
        for s in range(n_sets):
            if step >= steps:
                return episode
            eps = epsilon_at(step, eps_start, eps_end, eps_decay)
            rng, u = next_uniform(rng)
            if u < eps:
                rng, a = next_index(rng, n_actions)
            else:
                a = greedy_action(q, state)
            goal = session.goal[s]
            ins = instructed_reps(goal, actions[a])
            ach = achieved_reps(ins, baseline[s])
            pe = pe_score(
                ins,
                baseline[s],
                cohort.pe_under1[p],
                cohort.pe_over1[p],
                cohort.pe_saturation[p],
                cohort.pe_optimal[p],
                cohort.pe_min[p],
                cohort.pe_max[p],
            )
            r = set_reward(
                reward,
                ach,
                baseline[s],
                ins,
                goal,
                pe,
                actions[a],
                s + 1,
                n_sets,
                cohort.pe_optimal[p],
                variables,
                stack,
                terms,
            )
            perception_rng, seen = observe_reps(perception_rng, ach, miss_rate, extra_rate)
            perception_rng, heard = report_pe(
                perception_rng,
                pe,
                session.ask_pe[s] == 1,
                pe_bias,
                pe_sd,
                pe_round,
                unrecognised_rate,
            )
            instructed[s] = ins
            observed[s] = seen
            if not np.isnan(heard):
                last_pe = heard
            target = r
            next_state = 0
            if s + 1 < n_sets:
                next_state = encode_state(
                    spec, session, s + 1, tolerance, observed, instructed, last_pe
                )
                row = q[next_state]
                best = row[0]
                for b in range(1, n_actions):
                    best = max(best, row[b])
                target += gamma * best
            visits[state, a] += 1
            lr = step_size(lr_constant, visits[state, a], lr_floor)
            q[state, a] += lr * (target - q[state, a])
            total += r
            state = next_state
            step += 1
        returns[episode] = total
        episode += 1
    return episode

"""One simulated session: the robot's policy and the patient model, set by set."""

from __future__ import annotations

import numpy as np
from numba import njit

from .model import achieved_reps, instructed_reps, pe_score, reward_value, sample_baselines
from .rng import STREAM_PATIENT, STREAM_PERCEPTION, STREAM_POLICY, next_index, stream_state
from .sensing import observe_reps, report_pe
from .state import dynamic_code

__all__ = [
    "POLICY_FIXED",
    "POLICY_RANDOM",
    "POLICY_HEURISTIC",
    "POLICY_ORACLE",
    "POLICY_TABLE",
    "HEURISTIC_HIGH_PE",
    "HEURISTIC_LOW_PE",
    "nearest_action",
    "oracle_action",
    "oracle_pick",
    "greedy_action",
    "heuristic_next",
    "run_episode",
]

POLICY_FIXED = 0
POLICY_RANDOM = 1
POLICY_HEURISTIC = 2
POLICY_ORACLE = 3
POLICY_TABLE = 4

# The heuristic's thresholds on the reported Borg CR10 score: at or above "hard" (6) the
# robot eases off one step, at or below "light" (2) it pushes one step.
HEURISTIC_HIGH_PE = 6.0
HEURISTIC_LOW_PE = 2.0


@njit(cache=True, inline="always", error_model="numpy")
def nearest_action(actions: np.ndarray, fraction: float) -> int:
    """Index of the action closest to ``fraction`` (the lower one on a tie)."""
    best = 0
    best_gap = abs(actions[0] - fraction)
    for a in range(1, actions.shape[0]):
        gap = abs(actions[a] - fraction)
        if gap < best_gap - 1e-12:
            best = a
            best_gap = gap
    return best


@njit(cache=True, inline="always", error_model="numpy")
def oracle_pick(
    actions: np.ndarray,
    goal: int,
    baseline: int,
    under1: float,
    over1: float,
    saturation: float,
    optimal: float,
    pe_min: float,
    pe_max: float,
    s: int,
    n_sets: int,
    terms: np.ndarray,
    bands: np.ndarray,
    prog_len: np.ndarray,
    prog_op: np.ndarray,
    prog_arg: np.ndarray,
    clip_low: float,
    clip_high: float,
    variables: np.ndarray,
    stack: np.ndarray,
    terms_tmp: np.ndarray,
) -> int:
    """The action of highest reward for the (hidden) true baseline reps."""
    best = 0
    best_value = -np.inf
    for a in range(actions.shape[0]):
        instructed = instructed_reps(goal, actions[a])
        achieved = achieved_reps(instructed, baseline)
        pe = pe_score(instructed, baseline, under1, over1, saturation, optimal, pe_min, pe_max)
        value = reward_value(
            terms,
            bands,
            prog_len,
            prog_op,
            prog_arg,
            clip_low,
            clip_high,
            achieved,
            baseline,
            instructed,
            goal,
            pe,
            actions[a],
            s + 1,
            n_sets,
            optimal,
            variables,
            stack,
            terms_tmp,
        )
        if value > best_value:
            best_value = value
            best = a
    return best


@njit(cache=True, error_model="numpy")
def oracle_action(
    reward,
    actions: np.ndarray,
    goal: int,
    baseline: int,
    p: int,
    cohort,
    s: int,
    n_sets: int,
    variables: np.ndarray,
    stack: np.ndarray,
    terms_tmp: np.ndarray,
) -> int:
    """:func:`oracle_pick` for callers holding the compiled NamedTuples."""
    return oracle_pick(
        actions,
        goal,
        baseline,
        cohort.pe_under1[p],
        cohort.pe_over1[p],
        cohort.pe_saturation[p],
        cohort.pe_optimal[p],
        cohort.pe_min[p],
        cohort.pe_max[p],
        s,
        n_sets,
        reward.terms,
        reward.bands,
        reward.prog_len,
        reward.prog_op,
        reward.prog_arg,
        reward.clip_low,
        reward.clip_high,
        variables,
        stack,
        terms_tmp,
    )


@njit(cache=True, inline="always", error_model="numpy")
def greedy_action(q_table: np.ndarray, state: int) -> int:
    """argmax over a Q-table row (the first maximum on ties)."""
    row = q_table[state]
    best = 0
    for a in range(1, row.shape[0]):
        if row[a] > row[best]:
            best = a
    return best


@njit(cache=True, inline="always", error_model="numpy")
def heuristic_next(
    actions: np.ndarray,
    current: int,
    goal: int,
    instructed: int,
    achieved: int,
    asked: bool,
    pe: float,
) -> int:
    """The clinician-like rule's next action after a set, from what the robot perceived.

    A short set (fewer reps counted than instructed) asks next for about what the patient
    managed; otherwise a heard PE at or above 6 eases off one step and at or below 2 pushes
    one step; with no (understood) answer the instruction stays.
    """
    if achieved < instructed:
        return nearest_action(actions, achieved / goal - 1.0)
    if asked:
        if pe >= HEURISTIC_HIGH_PE:
            return max(current - 1, 0)
        if pe <= HEURISTIC_LOW_PE:
            return min(current + 1, actions.shape[0] - 1)
    return current


@njit(cache=True, error_model="numpy")
def run_episode(
    session,
    cohort,
    reward,
    spec,
    perception,
    actions: np.ndarray,
    policy: int,
    q_table: np.ndarray,
    p: int,
    k: int,
    seed: np.uint64,
    episode: np.uint64,
    noise_sd: float,
    out_action: np.ndarray,
    out_instructed: np.ndarray,
    out_baseline: np.ndarray,
    out_achieved: np.ndarray,
    out_pe: np.ndarray,
    out_asked: np.ndarray,
    out_reward: np.ndarray,
    out_terms: np.ndarray,
    out_state: np.ndarray,
    out_observed: np.ndarray,
    out_reported: np.ndarray,
    values: np.ndarray,
    mult: np.ndarray,
    variables: np.ndarray,
    stack: np.ndarray,
    terms_tmp: np.ndarray,
) -> float:
    """Simulate one session of patient ``p`` on pattern ``k``; return the episode reward.

    Writes one entry per set into the ``out_*`` arrays (``out_terms`` is [sets, terms]).
    ``noise_sd`` < 0 means the patient's own noise. The policy and the state see what the
    robot perceived (``out_observed`` reps, ``out_reported`` PE, NaN when not heard); the
    reward is computed from the true achieved reps and PE.
    """
    sd = cohort.noise_sd[p] if noise_sd < 0.0 else noise_sd
    patient_rng = stream_state(seed, episode, np.uint64(STREAM_PATIENT))
    policy_rng = stream_state(seed, episode, np.uint64(STREAM_POLICY))
    perception_rng = stream_state(seed, episode, np.uint64(STREAM_PERCEPTION))
    sample_baselines(cohort, k, sd, session.goal, patient_rng, values, out_baseline, mult)
    # Unpack once per episode: the per-set helpers take plain arrays and scalars.
    n_sets = session.n_sets
    goals = session.goal
    pct_of_goal = session.pct_of_goal
    ask_pe = session.ask_pe
    under1 = cohort.pe_under1[p]
    over1 = cohort.pe_over1[p]
    saturation = cohort.pe_saturation[p]
    optimal = cohort.pe_optimal[p]
    pe_min = cohort.pe_min[p]
    pe_max = cohort.pe_max[p]
    terms = reward.terms
    bands = reward.bands
    prog_len = reward.prog_len
    prog_op = reward.prog_op
    prog_arg = reward.prog_arg
    clip_low = reward.clip_low
    clip_high = reward.clip_high
    static_code = spec.static_code[cohort.tolerance[p]]
    avg_stride = spec.avg_stride
    avg_window = spec.avg_window
    avg_start = spec.avg_start
    avg_low = spec.avg_low
    avg_width = spec.avg_bin
    avg_n_bins = spec.avg_n_bins
    pe_stride = spec.pe_stride
    pe_edges = spec.pe_edges
    capped_stride = spec.capped_stride
    miss_rate = perception.miss_rate
    extra_rate = perception.extra_rate
    pe_bias = perception.pe_bias
    pe_sd = perception.pe_sd
    pe_round = perception.pe_round
    unrecognised_rate = perception.unrecognised_rate
    n_actions = actions.shape[0]
    n_terms = terms.shape[0]
    zero = nearest_action(actions, 0.0)
    last_pe = np.nan
    heuristic = zero
    total = 0.0
    for s in range(n_sets):
        goal = goals[s]
        baseline = out_baseline[s]
        state = static_code[s] + dynamic_code(
            s,
            pct_of_goal,
            out_observed,
            out_instructed,
            last_pe,
            avg_stride,
            avg_window,
            avg_start,
            avg_low,
            avg_width,
            avg_n_bins,
            pe_stride,
            pe_edges,
            capped_stride,
        )
        if policy == POLICY_FIXED:
            a = zero
        elif policy == POLICY_RANDOM:
            policy_rng, a = next_index(policy_rng, n_actions)
        elif policy == POLICY_HEURISTIC:
            a = heuristic
        elif policy == POLICY_ORACLE:
            a = oracle_pick(
                actions,
                goal,
                baseline,
                under1,
                over1,
                saturation,
                optimal,
                pe_min,
                pe_max,
                s,
                n_sets,
                terms,
                bands,
                prog_len,
                prog_op,
                prog_arg,
                clip_low,
                clip_high,
                variables,
                stack,
                terms_tmp,
            )
        else:
            a = greedy_action(q_table, state)
        instructed = instructed_reps(goal, actions[a])
        achieved = achieved_reps(instructed, baseline)
        pe = pe_score(instructed, baseline, under1, over1, saturation, optimal, pe_min, pe_max)
        r = reward_value(
            terms,
            bands,
            prog_len,
            prog_op,
            prog_arg,
            clip_low,
            clip_high,
            achieved,
            baseline,
            instructed,
            goal,
            pe,
            actions[a],
            s + 1,
            n_sets,
            optimal,
            variables,
            stack,
            terms_tmp,
        )
        for t in range(n_terms):
            out_terms[s, t] = terms_tmp[t]
        asked = ask_pe[s] == 1
        perception_rng, seen = observe_reps(perception_rng, achieved, miss_rate, extra_rate)
        perception_rng, heard = report_pe(
            perception_rng, pe, asked, pe_bias, pe_sd, pe_round, unrecognised_rate
        )
        understood = not np.isnan(heard)
        if understood:
            last_pe = heard
        out_observed[s] = seen
        out_reported[s] = heard
        out_action[s] = a
        out_instructed[s] = instructed
        out_achieved[s] = achieved
        out_pe[s] = pe
        out_asked[s] = 1 if asked else 0
        out_reward[s] = r
        out_state[s] = state
        total += r
        if policy == POLICY_HEURISTIC:
            heuristic = heuristic_next(
                actions, heuristic, goal, instructed, seen, understood, heard
            )
    return total

"""Many sessions in parallel: full per-set records, or episode returns only.

Episodes are independent and each seeds its own generators from (seed, episode index), so
the results are bit-identical whatever the number of threads.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from .episode import run_episode
from .expression import N_VARIABLES, STACK_SIZE

__all__ = ["simulate_records", "simulate_returns"]


@njit(cache=True, parallel=True, error_model="numpy")
def simulate_records(
    session,
    cohort,
    reward,
    spec,
    perception,
    actions,
    policy,
    q_table,
    patient_idx,
    pattern_idx,
    seed,
    episode_offset,
    noise_sd,
    out_action,
    out_instructed,
    out_baseline,
    out_achieved,
    out_pe,
    out_asked,
    out_reward,
    out_terms,
    out_state,
    out_observed,
    out_reported,
):
    """Simulate ``len(patient_idx)`` sessions into [episodes, sets] record arrays."""
    n = patient_idx.shape[0]
    n_terms = reward.terms.shape[0]
    m = cohort.knot_set.shape[1]
    returns = np.empty(n, dtype=np.float64)
    for e in prange(n):
        values = np.empty(m, dtype=np.float64)
        mult = np.empty(session.n_sets, dtype=np.float64)
        variables = np.empty(N_VARIABLES, dtype=np.float64)
        stack = np.empty(STACK_SIZE, dtype=np.float64)
        terms_tmp = np.empty(n_terms, dtype=np.float64)
        returns[e] = run_episode(
            session,
            cohort,
            reward,
            spec,
            perception,
            actions,
            policy,
            q_table,
            patient_idx[e],
            pattern_idx[e],
            seed,
            np.uint64(episode_offset + e),
            noise_sd,
            out_action[e],
            out_instructed[e],
            out_baseline[e],
            out_achieved[e],
            out_pe[e],
            out_asked[e],
            out_reward[e],
            out_terms[e],
            out_state[e],
            out_observed[e],
            out_reported[e],
            values,
            mult,
            variables,
            stack,
            terms_tmp,
        )
    return returns


@njit(cache=True, parallel=True, error_model="numpy")
def simulate_returns(
    session,
    cohort,
    reward,
    spec,
    perception,
    actions,
    policy,
    q_table,
    patient_idx,
    pattern_idx,
    seed,
    episode_offset,
    noise_sd,
    n_chunks,
):
    """Episode rewards only: scratch buffers are reused within each chunk of episodes."""
    n = patient_idx.shape[0]
    s = session.n_sets
    n_terms = reward.terms.shape[0]
    m = cohort.knot_set.shape[1]
    returns = np.empty(n, dtype=np.float64)
    chunk = (n + n_chunks - 1) // n_chunks
    for c in prange(n_chunks):
        values = np.empty(m, dtype=np.float64)
        mult = np.empty(s, dtype=np.float64)
        variables = np.empty(N_VARIABLES, dtype=np.float64)
        stack = np.empty(STACK_SIZE, dtype=np.float64)
        terms_tmp = np.empty(n_terms, dtype=np.float64)
        a = np.empty(s, dtype=np.int64)
        ins = np.empty(s, dtype=np.int64)
        base = np.empty(s, dtype=np.int64)
        ach = np.empty(s, dtype=np.int64)
        pe = np.empty(s, dtype=np.float64)
        asked = np.empty(s, dtype=np.int64)
        rew = np.empty(s, dtype=np.float64)
        terms = np.empty((s, n_terms), dtype=np.float64)
        state = np.empty(s, dtype=np.int64)
        observed = np.empty(s, dtype=np.int64)
        reported = np.empty(s, dtype=np.float64)
        for e in range(c * chunk, min(n, (c + 1) * chunk)):
            returns[e] = run_episode(
                session,
                cohort,
                reward,
                spec,
                perception,
                actions,
                policy,
                q_table,
                patient_idx[e],
                pattern_idx[e],
                seed,
                np.uint64(episode_offset + e),
                noise_sd,
                a,
                ins,
                base,
                ach,
                pe,
                asked,
                rew,
                terms,
                state,
                observed,
                reported,
                values,
                mult,
                variables,
                stack,
                terms_tmp,
            )
    return returns

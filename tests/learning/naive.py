"""Slow, obviously-correct Python twins of the learning kernels (compared in the tests)."""

from __future__ import annotations

import math

import numpy as np

from physio_dsl.compile import CompiledModel
from physio_dsl.kernels.model import achieved_reps, instructed_reps, pe_score, sample_baselines
from physio_dsl.kernels.rng import (
    STREAM_PATIENT,
    STREAM_TRAIN,
    next_index,
    next_uniform,
    stream_state,
)
from physio_dsl.kernels.state import encode_state
from physio_dsl.schema import PerceptionSpec
from physio_dsl.twins.reference import SplitMix, perceive


def eq2_reward(achieved: int, baseline: int, pe: float) -> float:
    """The paper's Eq. 2 written out by hand (w1 0.8, w2 0.2, banded alpha, clip [-1, 1])."""
    if pe < 2.0:
        alpha = 2.0
    elif pe <= 8.0:
        alpha = 3.0
    else:
        alpha = 2.0
    total = 0.8 * (achieved / max(baseline, 1)) ** 2 + 0.2 * (1.0 - (pe - 3.0) ** 2 / alpha)
    return min(max(total, -1.0), 1.0)


def naive_q_learning(
    model: CompiledModel,
    steps: int,
    gamma: float,
    lr: float | None,
    lr_floor: float,
    eps_start: float,
    eps_end: float,
    decay_fraction: float,
    seed: int,
    perception: PerceptionSpec | None = None,
) -> np.ndarray:
    """Q-learning in plain Python over the same random streams; Eq. 2 reward by hand.

    ``lr`` None means 1/visits (floored at ``lr_floor``). States are built from what the
    robot perceives through ``perception`` (the reference twin's :func:`perceive`).
    """
    sess, c = model.session, model.cohort
    n_sets, n_actions = int(sess.n_sets), int(model.actions.shape[0])
    q = np.zeros((int(model.state.n_states), n_actions))
    visits = np.zeros_like(q, dtype=np.int64)
    decay = max(1.0, decay_fraction * steps)
    step = 0
    episode = 0
    while step < steps:
        rng = np.uint64(stream_state(np.uint64(seed), np.uint64(episode), np.uint64(STREAM_TRAIN)))
        rng, p = next_index(rng, len(model.patient_ids))
        rng, k = next_index(np.uint64(rng), len(model.pattern_ids))
        rng = np.uint64(rng)
        baseline = np.zeros(n_sets, dtype=np.int64)
        mult = np.zeros(n_sets)
        values = np.zeros(c.knot_set.shape[1])
        patient_rng = np.uint64(
            stream_state(np.uint64(seed), np.uint64(episode), np.uint64(STREAM_PATIENT))
        )
        sample_baselines(c, k, float(c.noise_sd[p]), sess.goal, patient_rng, values, baseline, mult)
        sense = SplitMix(seed, episode, 3)
        instructed = np.zeros(n_sets, dtype=np.int64)
        counted = np.zeros(n_sets, dtype=np.int64)
        last_pe = math.nan
        tol = int(c.tolerance[p])
        for s in range(n_sets):
            if step >= steps:
                return q
            state = int(encode_state(model.state, sess, s, tol, counted, instructed, last_pe))
            eps = eps_start + (eps_end - eps_start) * min(1.0, step / decay)
            rng, u = next_uniform(rng)
            rng = np.uint64(rng)
            if u < eps:
                rng, a = next_index(rng, n_actions)
                rng = np.uint64(rng)
            else:
                a = int(np.argmax(q[state]))  # first maximum, as the kernel
            ins = int(instructed_reps(int(sess.goal[s]), float(model.actions[a])))
            b = int(baseline[s])
            ach = int(achieved_reps(ins, b))
            pe = float(
                pe_score(
                    ins,
                    b,
                    c.pe_under1[p],
                    c.pe_over1[p],
                    c.pe_saturation[p],
                    c.pe_optimal[p],
                    c.pe_min[p],
                    c.pe_max[p],
                )
            )
            r = eq2_reward(ach, b, pe)
            seen, heard = perceive(perception, sense, ach, pe, bool(sess.ask_pe[s] == 1))
            instructed[s], counted[s] = ins, seen
            if heard is not None:
                last_pe = heard
            target = r
            if s + 1 < n_sets:
                nxt = int(encode_state(model.state, sess, s + 1, tol, counted, instructed, last_pe))
                target += gamma * float(q[nxt].max())
            visits[state, a] += 1
            alpha = lr if lr is not None else max(1.0 / visits[state, a], lr_floor)
            q[state, a] += alpha * (target - q[state, a])
            step += 1
        episode += 1
    return q


def naive_interval(
    instructed: int, achieved: int, asked: bool, pe: float, profile: dict, jmax: int
) -> list[int]:
    """Every baseline in 0..jmax consistent with an observation, by brute force."""
    out = []
    for j in range(jmax + 1):
        ach = 1 if j < 1 else (j if instructed >= j else instructed)
        if ach != achieved:
            continue
        if asked:
            d = instructed - j
            sat = profile["saturation"]
            if d == 0:
                score = profile["optimal"]
            elif d > 0:
                score = (
                    10.0
                    if d >= sat
                    else profile["over1"] + (10.0 - profile["over1"]) * (d - 1) / (sat - 1)
                )
            else:
                score = (
                    0.0
                    if -d >= sat
                    else profile["under1"] - profile["under1"] * (-d - 1) / (sat - 1)
                )
            if abs(score - pe) > 1e-9:
                continue
        out.append(j)
    return out

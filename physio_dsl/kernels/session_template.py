"""Template of a model's compiled kernels: the one set step and every driver that calls it.

This file is never imported as it is. :mod:`physio_dsl.compile.codegen` writes it out per
model into the kernel cache, with the line that imports ``_model_hooks`` replaced by the
model's generated code (``reward_terms``, specialised to the declared reward terms, and the
policy codes), so numba compiles the declared reward straight into every kernel.

:func:`play_set` is the only place a set is played (instruction, Eq. 1, PE, reward terms,
perception); the batch episodes, the Q-learning loop, the belief policy's expected reward,
the oracle and :class:`physio_dsl.sim.session.SessionCore` all call it or its
:func:`outcome`. ``model`` is a ``physio_dsl.compile.arrays.KernelModel``.

Why one file of ~480 lines: every kernel that plays a set must sit in the module that
codegen specialises with the model's reward, so that numba compiles the reward into each
of them; the building blocks that need no reward (patient model, state, perception, rules,
belief likelihoods) are in their own modules beside it.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from physio_dsl.kernels.belief_math import (
    baseline_cap,
    baseline_cdf,
    hypothesis_means,
    observe_set,
    posterior_mean,
)
from physio_dsl.kernels.buffers import Cell, SetFacts, SetInput, SetLog
from physio_dsl.kernels.model import (
    Anchors,
    achieved_reps,
    instructed_reps,
    patient_anchors,
    pe_score,
    sample_baselines,
)
from physio_dsl.kernels.rng import (
    STREAM_PATIENT,
    STREAM_PERCEPTION,
    STREAM_POLICY,
    STREAM_TRAIN,
    next_index,
    next_uniform,
    stream_state,
)
from physio_dsl.kernels.rules import greedy_action, heuristic_next, nearest_action, table_action
from physio_dsl.kernels.safety import GUARD_COLUMNS, RULE_CONFIRMED, carry_guard, rest_due, shield
from physio_dsl.kernels.schedules import epsilon_at, step_size
from physio_dsl.kernels.sensing import perceive
from physio_dsl.kernels.state import avg_bin, carried_code, dynamic_code

from ._model_hooks import (  # type: ignore[import-not-found]  # replaced by codegen
    BELIEF_ON,
    CARRY_ON,
    POLICY_FIXED,
    POLICY_HEURISTIC,
    POLICY_ORACLE,
    POLICY_RANDOM,
    POLICY_TABLE,
    SAFETY_ON,
    reward_terms,
)


@njit(cache=True, inline="always", error_model="numpy")
def outcome(
    model, anchors: Anchors, s: int, instructed: int, action: float, baseline: int, terms, row
):
    """(achieved, PE, reward) of instructing ``instructed`` reps at set ``s`` (Eq. 1, PE, Eq. 2).

    The unweighted reward terms go to ``terms[row]`` (a row index, not a view: a view made
    per set costs reference counting in the hot loop).
    """
    achieved = achieved_reps(instructed, baseline)
    pe = pe_score(instructed, baseline, anchors)
    facts = SetFacts(
        achieved,
        baseline,
        instructed,
        model.session.goal[s],
        pe,
        action,
        s + 1,
        model.session.n_sets,
        anchors.optimal,
    )
    return achieved, pe, reward_terms(model.reward, facts, terms, row)


@njit(cache=True, inline="always", error_model="numpy")
def play_set(model, anchors: Anchors, s: int, choice: SetInput, log: SetLog, rng: np.uint64):
    """Play set ``s`` of one session into ``log``; return (reward, perception generator).

    ``log.baseline[s]`` must be drawn and ``log.state[s]`` set. ``choice.instructed`` is
    what was asked for; the plan's safety shield decides what is instructed (a person's
    confirmed override stands, logged as such), and a set the shield skips is not played
    (instructed, achieved, PE and reward 0). A role-played patient's ``choice.achieved``
    (>= 0) and ``choice.pe`` (not NaN) replace the model's; the reward then scores what
    they said. What the robot counts and hears goes through the declared perception error
    unless ``choice.perceived`` says they already are the robot's count and heard score;
    the reward uses what truly happened.
    """
    requested = choice.instructed
    instructed = requested
    rule = 0
    if SAFETY_ON:  # a compile-time constant: plans without limits compile no shield
        instructed, rule = shield(model.safety, model.session, s, requested, log)
    if choice.confirmed == 1 and instructed != requested:
        instructed = requested
        rule = RULE_CONFIRMED
    # A skipped set is played as one rep and then zeroed, with selects and one exit: an
    # early return in this inlined step costs the hot loop reference counting (3x slower).
    skip = instructed == 0
    played = max(instructed, 1)
    action = choice.action
    if instructed != requested:
        action = played / model.session.goal[s] - 1.0
    baseline = log.baseline[s]
    achieved, pe, reward = outcome(model, anchors, s, played, action, baseline, log.terms, s)
    if choice.achieved >= 0 or not np.isnan(choice.pe):
        if choice.achieved >= 0:
            achieved = choice.achieved
        if not np.isnan(choice.pe):
            pe = choice.pe
        facts = SetFacts(
            achieved,
            baseline,
            played,
            model.session.goal[s],
            pe,
            action,
            s + 1,
            model.session.n_sets,
            anchors.optimal,
        )
        reward = reward_terms(model.reward, facts, log.terms, s)
    asked = (model.session.ask_pe[s] == 1) & (not skip)
    drawn, counted, heard = perceive(model.perception, rng, achieved, pe, asked)
    if choice.perceived == 1:
        drawn = rng
        counted = achieved
        heard = pe if asked else np.nan
    keep = 0.0 if skip else 1.0
    for k in range(log.terms.shape[1]):
        log.terms[s, k] *= keep
    log.action[s] = choice.action_index
    log.requested[s] = requested
    log.shield[s] = rule
    log.instructed[s] = instructed
    log.achieved[s] = 0 if skip else achieved
    log.pe[s] = 0.0 if skip else pe
    log.asked[s] = 1 if asked else 0
    log.reward[s] = 0.0 if skip else reward
    log.observed[s] = 0 if skip else counted
    log.reported[s] = np.nan if skip else heard
    if SAFETY_ON:
        carry_guard(model.safety, model.session, s, log)
    return (0.0 if skip else reward), (rng if skip else drawn)


@njit(cache=True, inline="always", error_model="numpy")
def state_code(model, tolerance: int, s: int, log: SetLog, last_pe: float, carried: int) -> int:
    """The state the robot observes before set ``s``, from what it perceived so far
    (without the belief_capacity digit: callers add :func:`belief_code` under BELIEF_ON);
    ``carried`` is the session's :func:`carried_code` (what it carries from the last one)."""
    return (
        model.state.static_code[tolerance, s]
        + carried
        + dynamic_code(
            model.state, model.session.pct_of_goal, s, log.observed, log.instructed, last_pe
        )
    )


@njit(cache=True, inline="always", error_model="numpy")
def belief_code(model, s: int, mu, logw) -> int:
    """The belief_capacity feature's part of the state code before set ``s``.

    ``mu`` and ``logw`` are the hypothesis means and the posterior log weights after sets
    ``< s`` (:func:`belief_scratch`). Called only under the compile-time ``BELIEF_ON``: an
    array passed on every set of a loop that never reads it still costs reference counting.
    """
    st = model.state
    pct = posterior_mean(mu, logw, s) * model.session.pct_of_goal[s]
    return st.belief_stride * avg_bin(pct, st.belief_low, st.belief_bin, st.belief_n_bins)


@njit(cache=True, inline="always", error_model="numpy")
def belief_scratch(model, sd_max: float, capacity_max: float):
    """(mu, mu_base, scale, logw, like, mu_max, top_instructed) for the belief_capacity
    feature.

    ``mu[h, s]`` is hypothesis h's mean baseline at set s in the current session (its
    pattern's ``mu_base`` times the session's capacity scale, ``scale[0]``), ``logw`` the
    posterior log weights, ``like`` scratch for noisy perception sized for baseline noise
    up to ``sd_max`` and capacity scales up to ``capacity_max``; empty (H = 0) without the
    feature.
    """
    hyp = model.state.hypotheses
    n_h = hyp.pattern.shape[0]
    goals = model.session.goal
    mu_base = np.empty((n_h, goals.shape[0]), dtype=np.float64)
    hypothesis_means(model.cohort, goals, hyp, mu_base)
    mu_max = mu_base.max() if n_h > 0 else 0.0
    top = float(goals.max()) * (1.0 + max(model.actions.max(), 0.0))
    saturation = model.cohort.pe_saturation.max()
    cap = max(capacity_max, 1.0)
    like = np.empty(baseline_cap(mu_max * cap, sd_max, top, saturation) + 1, dtype=np.float64)
    return mu_base.copy(), mu_base, np.ones(1), hyp.log_prior.copy(), like, mu_max, top


@njit(cache=True, inline="always", error_model="numpy")
def belief_start(
    model, p: int, sd: float, capacity: float, mu, mu_base, scale, mu_max: float, top, logw
) -> int:
    """Reset ``logw`` to the prior for a session of patient ``p`` at capacity scale
    ``capacity`` (a course's; 1.0 otherwise), rescaling ``mu`` when the scale changed;
    return its ``jmax``."""
    prior = model.state.hypotheses.log_prior
    for h in range(prior.shape[0]):
        logw[h] = prior[h]
    if scale[0] != capacity:  # outside a course never: every session is at 1.0
        for h in range(mu.shape[0]):
            for s in range(mu.shape[1]):
                mu[h, s] = mu_base[h, s] * capacity
        scale[0] = capacity
    return baseline_cap(mu_max * capacity, sd, top, model.cohort.pe_saturation[p])


@njit(cache=True, inline="always", error_model="numpy")
def belief_observe(model, anchors, s: int, log: SetLog, mu, sd: float, jmax: int, logw, like):
    """Add set ``s``'s counted reps and heard PE (from ``log``) to the posterior."""
    observe_set(
        model.perception,
        anchors,
        mu,
        sd,
        jmax,
        s,
        log.instructed[s],
        log.observed[s],
        log.reported[s],
        logw,
        like,
    )


@njit(cache=True, inline="always", error_model="numpy")
def oracle_pick(model, anchors: Anchors, s: int, baseline: int, terms) -> int:
    """The action of highest reward for the (hidden) true baseline reps (``terms``: [1, T])."""
    actions = model.actions
    goal = model.session.goal[s]
    best = 0
    best_value = -np.inf
    for a in range(actions.shape[0]):
        instructed = instructed_reps(goal, actions[a])
        value = outcome(model, anchors, s, instructed, actions[a], baseline, terms, 0)[2]
        if value > best_value:
            best_value = value
            best = a
    return best


@njit(cache=True, inline="always", error_model="numpy")
def _row(log: SetLog, e: int) -> SetLog:
    return SetLog(
        log.action[e],
        log.instructed[e],
        log.baseline[e],
        log.achieved[e],
        log.pe[e],
        log.asked[e],
        log.reward[e],
        log.terms[e],
        log.state[e],
        log.observed[e],
        log.reported[e],
        log.requested[e],
        log.shield[e],
        log.guard[e],
    )


@njit(cache=True, error_model="numpy")
def _session_log(n_sets: int, n_terms: int) -> SetLog:
    return SetLog(
        np.empty(n_sets, dtype=np.int64),
        np.empty(n_sets, dtype=np.int64),
        np.empty(n_sets, dtype=np.int64),
        np.empty(n_sets, dtype=np.int64),
        np.empty(n_sets, dtype=np.float64),
        np.empty(n_sets, dtype=np.int64),
        np.empty(n_sets, dtype=np.float64),
        np.zeros((n_sets, max(n_terms, 1)), dtype=np.float64),
        np.empty(n_sets, dtype=np.int64),
        np.zeros(n_sets, dtype=np.int64),
        np.empty(n_sets, dtype=np.float64),
        np.zeros(n_sets, dtype=np.int64),
        np.zeros(n_sets, dtype=np.int64),
        np.zeros((n_sets, GUARD_COLUMNS), dtype=np.int64),
    )


@njit(cache=True, nogil=True, error_model="numpy")
def play_episodes(model, policy: int, q_table, cells, log: SetLog, lo: int, hi: int, out, records):
    """Simulate sessions ``lo..hi-1`` of ``cells``; their rewards go to ``out``.

    With ``records`` the [episodes, sets] ``log`` gets every set; without, ``log`` is one
    scratch row [1, sets], reused (rewards only; state codes skipped unless a Q-table
    needs them). Each episode seeds its own generators from (seed, offset + index), so
    results do not depend on how episodes are split over threads; the GIL is released, so
    the caller runs chunks on several threads (no parallel-loop compile: docs/architecture.md).

    The episode is written out here, not called: an inlined call taking ``model`` costs a
    reference count per array per episode that LLVM's pruning cannot always remove.
    """
    states = records or policy == POLICY_TABLE
    cohort = model.cohort
    goals = model.session.goal
    actions = model.actions
    n_actions = actions.shape[0]
    zero = nearest_action(actions, 0.0)
    # Instructed reps per (set, action), once per batch: the rounding is on each set's
    # critical path.
    instructed_at = np.empty((model.session.n_sets, n_actions), dtype=np.int64)
    for s in range(model.session.n_sets):
        for a in range(n_actions):
            instructed_at[s, a] = instructed_reps(goals[s], actions[a])
    values = np.empty(cohort.knot_set.shape[1], dtype=np.float64)
    multiplier = np.empty(model.session.n_sets, dtype=np.float64)
    scratch = np.empty((1, log.terms.shape[-1]))
    if BELIEF_ON:
        capacity_max = cells.capacity.max() if cells.capacity.shape[0] > 0 else 1.0
        mu, mu_base, scale, logw, like, mu_max, top = belief_scratch(
            model, max(cohort.noise_sd.max(), cells.noise_sd), capacity_max
        )
    # One row of views for the whole batch: each view costs reference counting.
    row = _row(log, 0)
    for e in range(lo, hi):
        if records:
            row = _row(log, e)
        p = cells.patient[e]
        sd = cohort.noise_sd[p] if cells.noise_sd < 0.0 else cells.noise_sd
        episode = np.uint64(cells.offset + e)
        patient_rng = stream_state(cells.seed, episode, np.uint64(STREAM_PATIENT))
        policy_rng = stream_state(cells.seed, episode, np.uint64(STREAM_POLICY))
        perception_rng = stream_state(cells.seed, episode, np.uint64(STREAM_PERCEPTION))
        sample_baselines(
            cohort,
            cells.pattern[e],
            sd,
            goals,
            patient_rng,
            values,
            row.baseline,
            multiplier,
            cells.capacity[e],
        )
        anchors = patient_anchors(cohort, p)
        tolerance = cohort.tolerance[p]
        heuristic = zero
        last_pe = np.nan
        carried = 0
        if CARRY_ON:  # a compile-time constant: without the feature nothing carried is read
            carried = carried_code(model.state, cells.carried_pe[e])
        total = 0.0
        jmax = 0
        if BELIEF_ON:
            jmax = belief_start(
                model, p, sd, cells.capacity[e], mu, mu_base, scale, mu_max, top, logw
            )
        for s in range(model.session.n_sets):
            state = 0
            if states:
                state = state_code(model, tolerance, s, row, last_pe, carried)
                if BELIEF_ON:
                    state += belief_code(model, s, mu, logw)
                row.state[s] = state
            if policy == POLICY_FIXED:
                a = zero
            elif policy == POLICY_RANDOM:
                policy_rng, a = next_index(policy_rng, n_actions)
            elif policy == POLICY_HEURISTIC:
                a = heuristic
            elif policy == POLICY_ORACLE:
                a = oracle_pick(model, anchors, s, row.baseline[s], scratch)
            else:
                a = table_action(q_table, state)
                if a < 0:  # never visited in training: the heuristic rule, from the last set
                    a = heuristic
            instructed = instructed_at[s, a]
            choice = SetInput(a, instructed, actions[a], -1, np.nan, 0, 0)
            r, perception_rng = play_set(model, anchors, s, choice, row, perception_rng)
            # Nested, not ``and``: numba prunes a branch on the compile-time constant alone.
            if BELIEF_ON:  # noqa: SIM102
                if states:
                    belief_observe(model, anchors, s, row, mu, sd, jmax, logw, like)
            heard = row.reported[s]
            if not np.isnan(heard):
                last_pe = heard
            total += r
            # The heuristic's next action, from the action taken: the heuristic policy's
            # own, or a table's (its fallback in a state it never visited).
            if policy == POLICY_HEURISTIC or policy == POLICY_TABLE:
                heuristic = heuristic_next(
                    actions, a, goals[s], row.instructed[s], row.observed[s], heard
                )
        out[e] = total


# --- one session stepped from Python (SessionCore) -------------------------------------


@njit(cache=True, error_model="numpy")
def session_start(model, cell: Cell, log: SetLog, multiplier) -> None:
    """Draw the session's baselines into ``log.baseline`` (and the multipliers)."""
    values = np.empty(model.cohort.knot_set.shape[1], dtype=np.float64)
    p = cell.patient
    sd = model.cohort.noise_sd[p] if cell.noise_sd < 0.0 else cell.noise_sd
    rng = stream_state(cell.seed, cell.episode, np.uint64(STREAM_PATIENT))
    sample_baselines(
        model.cohort,
        cell.pattern,
        sd,
        model.session.goal,
        rng,
        values,
        log.baseline,
        multiplier,
        cell.capacity,
    )


@njit(cache=True, error_model="numpy")
def session_state(
    model,
    p: int,
    s: int,
    log: SetLog,
    last_pe: float,
    sd: float,
    carried_pe: float,
    capacity: float,
) -> int:
    """The state code before set ``s`` (baseline noise ``sd`` and capacity scale
    ``capacity``: the belief feature's; ``carried_pe``: the mean PE heard in the patient's
    last session, NaN: none)."""
    carried = carried_code(model.state, carried_pe) if CARRY_ON else 0
    code = state_code(model, model.cohort.tolerance[p], s, log, last_pe, carried)
    if BELIEF_ON:  # the posterior from scratch: a stepped session keeps no weights
        mu, mu_base, scale, logw, like, mu_max, top = belief_scratch(model, sd, capacity)
        jmax = belief_start(model, p, sd, capacity, mu, mu_base, scale, mu_max, top, logw)
        anchors = patient_anchors(model.cohort, p)
        for j in range(s):
            belief_observe(model, anchors, j, log, mu, sd, jmax, logw, like)
        code += belief_code(model, s, mu, logw)
    return code


@njit(cache=True, error_model="numpy")
def session_play(model, p: int, s: int, choice: SetInput, log: SetLog, rng: np.uint64):
    """:func:`play_set` for patient ``p``; returns (reward, perception generator)."""
    return play_set(model, patient_anchors(model.cohort, p), s, choice, log, rng)


@njit(cache=True, error_model="numpy")
def session_outcome(model, p: int, s: int, instructed: int, action: float, baseline: int, terms):
    """:func:`outcome` for patient ``p`` (a preview that changes only ``terms[0]``)."""
    anchors = patient_anchors(model.cohort, p)
    return outcome(model, anchors, s, instructed, action, baseline, terms, 0)


@njit(cache=True, error_model="numpy")
def session_oracle(model, p: int, s: int, baseline: int, terms) -> int:
    """The oracle's action at set ``s``."""
    return oracle_pick(model, patient_anchors(model.cohort, p), s, baseline, terms)


@njit(cache=True, error_model="numpy")
def session_shield(model, s: int, requested: int, log: SetLog):
    """(instructed reps, rule code, rest due) the plan's limits give set ``s`` for
    ``requested`` reps, from the sets already in ``log``."""
    reps, rule = shield(model.safety, model.session, s, requested, log)
    return reps, rule, rest_due(model.safety, s, log.reported)


# --- tabular Q-learning ------------------------------------------------------------------


@njit(cache=True, error_model="numpy")
def q_learning(model, settings, seed: np.uint64, q, visits, returns, contexts) -> int:
    """Train ``q`` in place for ``settings.steps`` set-steps; return the finished episodes.

    Episode ``e`` draws its (patient, pattern) cell uniformly from the STREAM_TRAIN stream
    of (seed, e) or, when the ``contexts`` table (a ``Cells``) has rows, one row of it
    uniformly (patient, pattern, capacity scale, carried PE: a course's sessions); that
    stream then also drives exploration. Its baselines and what the robot
    perceives come from the STREAM_PATIENT and STREAM_PERCEPTION streams exactly as in
    simulation. States are built from what the robot perceived, rewards from the truth.
    ``returns[e]`` gets each finished episode's reward. A run stops mid-episode when the
    budget is spent.
    """
    seed = np.uint64(seed)
    cohort = model.cohort
    n_sets = model.session.n_sets
    actions = model.actions
    n_actions = actions.shape[0]
    n_patients = cohort.tolerance.shape[0]
    n_patterns = cohort.pattern_kind.shape[0]
    values = np.empty(cohort.knot_set.shape[1], dtype=np.float64)
    multiplier = np.empty(n_sets, dtype=np.float64)
    log = _session_log(n_sets, model.reward.n_terms)
    log.instructed[:] = 0
    log.reported[:] = np.nan
    n_contexts = contexts.patient.shape[0]
    capacity_max = contexts.capacity.max() if n_contexts > 0 else 1.0
    mu, mu_base, scale, logw, like, mu_max, top = belief_scratch(
        model, cohort.noise_sd.max(), capacity_max
    )
    steps = settings.steps
    step = 0
    episode = 0
    while step < steps:
        rng = stream_state(seed, np.uint64(episode), np.uint64(STREAM_TRAIN))
        capacity = 1.0
        carried_pe = np.nan
        if n_contexts == 0:
            rng, p = next_index(rng, n_patients)
            rng, k = next_index(rng, n_patterns)
        else:
            rng, i = next_index(rng, n_contexts)
            p = contexts.patient[i]
            k = contexts.pattern[i]
            capacity = contexts.capacity[i]
            carried_pe = contexts.carried_pe[i]
        patient_rng = stream_state(seed, np.uint64(episode), np.uint64(STREAM_PATIENT))
        perception_rng = stream_state(seed, np.uint64(episode), np.uint64(STREAM_PERCEPTION))
        sd = cohort.noise_sd[p]
        sample_baselines(
            cohort,
            k,
            sd,
            model.session.goal,
            patient_rng,
            values,
            log.baseline,
            multiplier,
            capacity,
        )
        anchors = patient_anchors(cohort, p)
        tolerance = cohort.tolerance[p]
        last_pe = np.nan
        total = 0.0
        jmax = 0
        if BELIEF_ON:
            jmax = belief_start(model, p, sd, capacity, mu, mu_base, scale, mu_max, top, logw)
        carried = 0
        if CARRY_ON:
            carried = carried_code(model.state, carried_pe)
        state = state_code(model, tolerance, 0, log, last_pe, carried)
        if BELIEF_ON:
            state += belief_code(model, 0, mu, logw)
        for s in range(n_sets):
            if step >= steps:
                return episode
            eps = epsilon_at(step, settings.eps_start, settings.eps_end, settings.eps_decay)
            rng, u = next_uniform(rng)
            if u < eps:
                rng, a = next_index(rng, n_actions)
            else:
                a = greedy_action(q, state)
            instructed = instructed_reps(model.session.goal[s], actions[a])
            choice = SetInput(a, instructed, actions[a], -1, np.nan, 0, 0)
            r, perception_rng = play_set(model, anchors, s, choice, log, perception_rng)
            if BELIEF_ON:
                belief_observe(model, anchors, s, log, mu, sd, jmax, logw, like)
            if not np.isnan(log.reported[s]):
                last_pe = log.reported[s]
            target = r
            next_state = 0
            if s + 1 < n_sets:
                next_state = state_code(model, tolerance, s + 1, log, last_pe, carried)
                if BELIEF_ON:
                    next_state += belief_code(model, s + 1, mu, logw)
                row = q[next_state]
                best = row[0]
                for b in range(1, n_actions):
                    best = max(best, row[b])
                target += settings.gamma * best
            visits[state, a] += 1
            lr = step_size(settings.lr_constant, visits[state, a], settings.lr_floor)
            q[state, a] += lr * (target - q[state, a])
            total += r
            state = next_state
            step += 1
        returns[episode] = total
        episode += 1
    return episode


# --- the belief policy: posterior over hypotheses and expected reward --------------------


@njit(cache=True, error_model="numpy")
def belief_values(model, p: int, hyp, t: int, log: SetLog, out_posterior, out_values) -> None:
    """Expected reward of each action at set ``t`` under the posterior from sets ``< t``.

    ``hyp`` is a BeliefHypotheses; ``log.instructed``, ``log.observed`` and ``log.reported``
    are what the robot asked for, counted and heard (NaN: no score heard), through the
    model's perception error. ``out_posterior`` gets the normalised posterior.
    """
    mu = hyp.mu
    sd = hyp.sd
    jmax = hyp.jmax
    anchors = patient_anchors(model.cohort, p)
    n_h = mu.shape[0]
    logw = hyp.log_prior.copy()
    like = np.empty(jmax + 1, dtype=np.float64)
    for s in range(t):
        belief_observe(model, anchors, s, log, mu, sd, jmax, logw, like)
    top = logw.max()
    total = 0.0
    for h in range(n_h):
        out_posterior[h] = math.exp(logw[h] - top)
        total += out_posterior[h]
    for h in range(n_h):
        out_posterior[h] /= total
    # Posterior predictive of this set's baseline, j = 0..jmax (jmax: "or more").
    pred = np.zeros(jmax + 1, dtype=np.float64)
    for h in range(n_h):
        w = out_posterior[h]
        if w < 1e-15:
            continue
        prev = 0.0
        for j in range(jmax):
            cdf = baseline_cdf(j + 0.5, mu[h, t], sd)
            pred[j] += w * (cdf - prev)
            prev = cdf
        pred[jmax] += w * (1.0 - prev)
    actions = model.actions
    goal = model.session.goal[t]
    terms = np.empty((1, max(model.reward.n_terms, 1)), dtype=np.float64)
    for a in range(actions.shape[0]):
        ins = instructed_reps(goal, actions[a])
        value = 0.0
        for j in range(jmax + 1):
            if pred[j] < 1e-15:
                continue
            value += pred[j] * outcome(model, anchors, t, ins, actions[a], j, terms, 0)[2]
        out_values[a] = value

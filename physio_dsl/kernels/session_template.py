"""Template of a model's compiled kernels: the one set step and every driver that calls it.

This file is never imported as it is. :mod:`physio_dsl.compile.codegen` writes it out per
model into the kernel cache, with the line that imports ``_model_hooks`` replaced by the
model's generated code (``reward_terms``, specialised to the declared reward terms, the
policy codes and the compile-time switches), so numba compiles the declared reward
straight into every kernel.

:func:`play_set` is the only place a set is played (instruction, Eq. 1, PE, reward terms,
perception) and :func:`record_set` the only place the rest of it is logged. Every driver
(the batch :func:`play_episodes`, :func:`q_learning`, :func:`replay_actions`, the batch
``batch_*`` functions and the ``session_*`` functions
:class:`physio_dsl.sim.session.SessionCore` steps) starts a session with
:func:`episode_start`, reads the robot's state with :func:`observed_state` and, for a
built-in policy, picks the action with :func:`choose`; the belief policy's
:func:`belief_values` rebuilds a stepped session's posterior from its log instead. ``model`` is a
``physio_dsl.kernels.buffers.KernelModel``.

Every kernel is compiled without numba's C-callable wrapper (``no_cfunc_wrapper``: only a
function passed as a first-class value needs one), which for the drivers' dozens of array
arguments cost a first simulation's compile time for nothing.

Why one file of some 1,000 lines: every kernel that plays a set must sit in the module that
codegen specialises with the model's reward, so that numba compiles the reward into each
of them; the building blocks that need no reward (patient model, state, perception, rules,
belief likelihoods and posterior) are in their own modules beside it.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from physio_dsl.kernels.belief_math import (
    baseline_cdf,
    belief_observe,
    belief_scratch,
    belief_start,
    posterior_mean,
)
from physio_dsl.kernels.buffers import Cell, Episode, SetFacts, SetInput, SetLog
from physio_dsl.kernels.jit_options import NO_CFUNC
from physio_dsl.kernels.model import (
    Anchors,
    achieved_reps,
    instructed_reps,
    patient_anchors,
    pe_score,
    sample_baselines,
)
from physio_dsl.kernels.pain import PAIN_UNHEARD, reported_pain
from physio_dsl.kernels.rng import (
    STREAM_EXPLORE,
    STREAM_PAIN,
    STREAM_PATIENT,
    STREAM_PERCEPTION,
    STREAM_POLICY,
    STREAM_ROM,
    STREAM_TRAIN,
    next_index,
    next_uniform,
    stream_state,
)
from physio_dsl.kernels.rom import last_rom, measured_rom, true_rom
from physio_dsl.kernels.rules import greedy_action, heuristic_next, nearest_action, table_action
from physio_dsl.kernels.safety import RULE_CONFIRMED, carry_guard, rest_due, shield
from physio_dsl.kernels.schedules import epsilon_at, step_size
from physio_dsl.kernels.sensing import perceive, perceive_exactly
from physio_dsl.kernels.state import avg_bin, band, carried_code, dynamic_code

from ._model_hooks import (  # type: ignore[import-not-found]  # replaced by codegen
    BELIEF_ON,
    CARRY_ON,
    EXPLORE_EPSILON,
    EXPLORE_ON,
    ORACLE_ON,
    PAIN_ON,
    PERCEPTION_ON,
    PLANNER_ON,
    POLICY_BELIEF,
    POLICY_FIXED,
    POLICY_HEURISTIC,
    POLICY_ORACLE,
    POLICY_RANDOM,
    POLICY_TABLE,
    ROM_ON,
    SAFETY_ON,
    log_row,
    reward_terms,
    session_log,
)

# planner_start's answer without the planner: (jmax, CDFs kept per patient).
NO_PLAN = (0, False)
# Largest table of predictive CDFs (doubles) the belief planner keeps per batch thread.
_CDF_CACHE_MAX = 1 << 20


@njit(cache=True, inline="always", error_model="numpy")
def outcome(
    session, reward, anchors: Anchors, s: int, instructed: int, action, baseline, terms, row
):
    """(achieved, PE, reward) of instructing ``instructed`` reps at set ``s`` (Eq. 1, PE, Eq. 2).

    ``session`` and ``reward`` are the model's (not the whole model: each inlined call
    would copy all its arrays, a reference count each).

    ``baseline`` is (true baseline reps, achieved reps a person reported (< 0: none), PE
    they reported (NaN: none)): what they said replaces the model's, and the reward then
    scores it. The unweighted reward terms go to ``terms[row]`` (a row index, not a view: a
    view made per set costs reference counting in the hot loop).
    """
    truth, told_achieved, told_pe = baseline
    achieved = achieved_reps(instructed, truth)
    pe = pe_score(instructed, truth, anchors)
    achieved = told_achieved if told_achieved >= 0 else achieved
    pe = pe if np.isnan(told_pe) else told_pe
    facts = SetFacts(
        achieved,
        truth,
        instructed,
        session.goal[s],
        pe,
        action,
        s + 1,
        session.n_sets,
        anchors.optimal,
        true_rom(pe, anchors.rom_full, anchors.rom_onset, anchors.rom_per_pe),
    )
    return achieved, pe, reward_terms(reward, facts, terms, row)


@njit(cache=True, inline="always", error_model="numpy")
def play_set(
    parts, anchors: Anchors, s: int, choice: SetInput, log: SetLog, rng: np.uint64, pain, rom_rng
):
    """Play set ``s`` of one session; return (reward, perception generator, truth).

    ``parts`` is the model's (session, reward, perception, safety), not the whole model:
    the model inlined into the set step copied the reference counts of all its 40-odd
    arrays (a cold first simulation's 0.2 s of compile).

    What the robot perceived goes into ``log`` (instructed, counted, heard: every later
    state, rule and posterior reads it); the rest of the set, ``truth`` (action index,
    requested reps, shield rule, achieved, PE, asked, pain heard), is for
    :func:`record_set`. ``pain`` is the patient's (STREAM_PAIN generator, chance of a pain
    mentioned, of a strong one), from :func:`episode_start`; ``rom_rng`` the session's
    STREAM_ROM generator (:class:`Episode` ``rom_rng``).

    ``log.baseline[s]`` must be drawn and ``log.state[s]`` set. ``choice.instructed`` is
    what was asked for; the plan's safety shield decides what is instructed (a person's
    confirmed override stands, logged as such), and a set the shield skips is not played
    (instructed, achieved, PE and reward 0). A role-played patient's ``choice.achieved``
    (>= 0) and ``choice.pe`` (not NaN) replace the model's; the reward then scores what
    they said. What the robot counts and hears goes through the declared perception error
    unless ``choice.perceived`` says they already are the robot's count and heard score;
    the reward uses what truly happened. The pain heard in the answer is the one told
    (``choice.pain``, always in a live set) or the patient model's; none when not asked.
    The ROM measured (``log.rom``, NaN: none) is the one told (``choice.rom``, or none in a
    live set) or the patient model's through its measurement error; none when skipped.
    """
    session, reward_arrays, perception, safety = parts
    requested = choice.instructed
    instructed = requested
    rule = 0
    if SAFETY_ON:  # a compile-time constant: plans without limits compile no shield
        instructed, rule = shield(safety, session, s, requested, log)
    if choice.confirmed == 1 and instructed != requested:
        instructed = requested
        rule = RULE_CONFIRMED
    # A skipped set is played as one rep and then zeroed, with selects and one exit: an
    # early return in this inlined step costs the hot loop reference counting (3x slower).
    skip = instructed == 0
    played = max(instructed, 1)
    action = choice.action
    if instructed != requested:
        action = played / session.goal[s] - 1.0
    told = (log.baseline[s], choice.achieved, choice.pe)
    achieved, pe, reward = outcome(
        session, reward_arrays, anchors, s, played, action, told, log.terms, s
    )
    asked = (session.ask_pe[s] == 1) & (not skip)
    if PERCEPTION_ON:  # a compile-time constant: an exact perception draws nothing
        drawn, counted, heard = perceive(perception, rng, achieved, pe, asked)
    else:
        drawn, counted, heard = perceive_exactly(perception, rng, achieved, pe, asked)
    if choice.perceived == 1:
        drawn = rng
        counted = achieved
        heard = pe if asked else np.nan
    hurt = PAIN_UNHEARD
    if PAIN_ON:  # a compile-time constant: without pain in the model nothing is drawn
        pain_rng, mentioned_rate, strong_rate = pain
        hurt = reported_pain(pain_rng, s, mentioned_rate, strong_rate)
    pain_told = (choice.pain >= 0) | (choice.perceived == 1)
    hurt = choice.pain if pain_told else hurt
    hurt = hurt if asked else PAIN_UNHEARD
    if ROM_ON:  # a compile-time constant: without ROM in the model nothing is measured
        rom = true_rom(pe, anchors.rom_full, anchors.rom_onset, anchors.rom_per_pe)
        rom = measured_rom(rom_rng, s, rom, anchors.rom_sd)
        rom_told = (not np.isnan(choice.rom)) | (choice.perceived == 1)
        rom = choice.rom if rom_told else rom
        log.rom[s] = np.nan if skip else rom
    log.instructed[s] = instructed
    log.observed[s] = 0 if skip else counted
    log.reported[s] = np.nan if skip else heard
    if SAFETY_ON:
        carry_guard(safety, session, s, log, hurt)
    truth = (choice.action_index, requested, rule, 0 if skip else achieved, pe, asked, hurt)
    return (0.0 if skip else reward), (rng if skip else drawn), truth


@njit(cache=True, inline="always", error_model="numpy")
def record_set(log: SetLog, s: int, reward: float, truth) -> None:
    """Log the rest of set ``s`` beside what :func:`play_set` logged: its ``truth`` and
    ``reward`` (a skipped set's PE and reward terms are zeroed).

    Apart from play_set so that a rewards-only batch compiles none of these writes: they
    cost it a tenth of its speed.
    """
    action_index, requested, rule, achieved, pe, asked, hurt = truth
    skip = log.instructed[s] == 0
    keep = 0.0 if skip else 1.0
    for k in range(log.terms.shape[1]):
        log.terms[s, k] *= keep
    log.action[s] = action_index
    log.requested[s] = requested
    log.shield[s] = rule
    log.achieved[s] = achieved
    log.pe[s] = 0.0 if skip else pe
    log.asked[s] = 1 if asked else 0
    log.pain[s] = hurt
    log.reward[s] = reward


@njit(cache=True, inline="always", error_model="numpy")
def observed_state(
    st, pct_of_goal, tolerance: int, s: int, log: SetLog, last_pe: float, carried: int, belief
):
    """The state code the robot observes before set ``s``, from what it perceived so far.

    ``st`` is the model's ``StateArrays`` and ``pct_of_goal`` its session's (the parts it
    reads, not the whole model: each inlined call would copy all its arrays).
    ``carried`` is the session's :func:`carried_code` (what it carries from the last one),
    ``belief`` the session's :func:`belief_scratch` with the posterior after sets ``< s``
    (None without the feature: it is read only under the compile-time ``BELIEF_ON``).
    """
    code = (
        st.static_code[tolerance, s]
        + carried
        + dynamic_code(st, pct_of_goal, s, log.observed, log.instructed, last_pe)
    )
    if BELIEF_ON:  # a compile-time constant: without the feature no posterior is read
        pct = posterior_mean(belief[0], belief[3], s) * pct_of_goal[s]
        code += st.belief_stride * avg_bin(pct, st.belief_low, st.belief_bin, st.belief_n_bins)
    if ROM_ON:  # a compile-time constant: without ROM in the model none is read
        code += st.rom_stride * band(last_rom(log.rom, s), st.rom_edges)
    return code


@njit(cache=True, inline="always", error_model="numpy")
def oracle_pick(model, anchors: Anchors, s: int, baseline: int, terms) -> int:
    """The action of highest reward for the (hidden) true baseline reps (``terms``: [1, T])."""
    actions = model.actions
    goal = model.session.goal[s]
    best = 0
    best_value = -np.inf
    for a in range(actions.shape[0]):
        instructed = instructed_reps(goal, actions[a])
        truth = (baseline, -1, np.nan)
        value = outcome(
            model.session, model.reward, anchors, s, instructed, actions[a], truth, terms, 0
        )[2]
        if value > best_value:
            best_value = value
            best = a
    return best


@njit(cache=True, inline="always", error_model="numpy")
def choose(policy: int, state: int, q_table, turn, rng, n_actions: int):
    """(action index, policy generator, drawn uniformly) of built-in ``policy`` (a
    POLICY_* code).

    The one dispatch of the built-in policies: the batch kernel and
    :class:`physio_dsl.sim.session.SessionCore` (through :func:`session_choose`) both call
    it. ``turn`` is what each rule already knows of this set: (the fixed action, the
    heuristic's next action, a table's fallback in a state it never visited, the planned
    action of a model-based policy: the oracle's :func:`oracle_pick` or the belief
    policy's :func:`belief_action_values`); ``q_table`` is the table policy's
    (``NO_TABLE`` for the others) and ``rng`` (STREAM_POLICY) is drawn by the random
    policy only. The third value says the rule drew the action uniformly over all
    actions (the random policy: exploration's propensity needs it).
    """
    fixed, heuristic, fallback, planned = turn
    uniform = False
    # Looked up on every set, whatever the policy (a one-state NaN table when none: one
    # read): an inlined call reading an array only inside a branch costs reference
    # counting on every set (7x slower batches).
    greedy = table_action(q_table, state)
    if policy == POLICY_FIXED:
        a = fixed
    elif policy == POLICY_RANDOM:
        rng, a = next_index(rng, n_actions)
        uniform = True
    elif policy == POLICY_HEURISTIC:
        a = heuristic
    elif policy == POLICY_ORACLE or policy == POLICY_BELIEF:
        a = planned
    else:
        a = greedy
        if a < 0:  # never visited in training: the heuristic rule, from the last set
            a = fallback
    return a, rng, uniform


@njit(cache=True, inline="always", error_model="numpy")
def unshielded(model, s: int, requested: int, log: SetLog) -> bool:
    """True when the plan's safety shield passes ``requested`` reps at set ``s`` unchanged,
    given the sets already in ``log`` (always without limits)."""
    passed = requested
    if SAFETY_ON:  # a compile-time constant
        passed = shield(model.safety, model.session, s, requested, log)[0]
    return passed == requested


@njit(cache=True, inline="always", error_model="numpy")
def explore(model, s: int, a: int, uniform: bool, log: SetLog, rng):
    """(action index, the probability the behaviour policy chose it, explore generator):
    epsilon-exploration around the policy's action ``a`` at set ``s``, within the limits.

    With probability ``EXPLORE_EPSILON`` (a compile-time constant) the action is drawn
    uniformly among the actions the plan's safety shield passes unchanged given the sets
    already in ``log``; otherwise it is ``a``. ``uniform`` says the policy itself drew
    ``a`` uniformly over all actions (the random policy); any other built-in rule is
    deterministic. When the shield changes every action, there is nothing to explore and
    ``a`` stands with the policy's own probability. ``rng`` is the session's
    STREAM_EXPLORE generator: one uniform per set, and one index when it explores.
    """
    actions = model.actions
    n = actions.shape[0]
    goal = model.session.goal[s]
    allowed = 0
    for b in range(n):
        if unshielded(model, s, instructed_reps(goal, actions[b]), log):
            allowed += 1
    rng, u = next_uniform(rng)
    taken = a
    if allowed > 0 and u < EXPLORE_EPSILON:
        rng, k = next_index(rng, allowed)
        for b in range(n):
            if unshielded(model, s, instructed_reps(goal, actions[b]), log):
                if k == 0:
                    taken = b
                    break
                k -= 1
    own = 1.0 / n if uniform else (1.0 if taken == a else 0.0)
    if allowed == 0:
        return taken, own, rng
    passed = unshielded(model, s, instructed_reps(goal, actions[taken]), log)
    chance = EXPLORE_EPSILON / allowed if passed else 0.0
    return taken, (1.0 - EXPLORE_EPSILON) * own + chance, rng


@njit(cache=True, inline="always", error_model="numpy")
def cell_at(cells, e: int, episode: np.uint64) -> Cell:
    """Session ``e`` of the batch ``cells`` (a ``Cells``), with the random streams of
    episode number ``episode``."""
    return Cell(
        cells.patient[e],
        cells.pattern[e],
        cells.seed,
        episode,
        cells.noise_sd,
        cells.capacity[e],
        cells.carried_pe[e],
    )


@njit(cache=True, inline="always", error_model="numpy")
def session_noise(cohort, cell: Cell) -> float:
    """Session ``cell``'s baseline noise sd: its own, or its patient's (of ``cohort``) when
    it has none."""
    own = cohort.noise_sd[cell.patient]  # read on both paths: see play_episodes
    return own if cell.noise_sd < 0.0 else cell.noise_sd


@njit(cache=True, inline="always", error_model="numpy")
def carried_digit(model, cell: Cell) -> int:
    """What session ``cell``'s state carries from the last one (:func:`carried_code`; 0
    without the ``last_session_pe`` feature, which then reads nothing)."""
    carried = 0
    if CARRY_ON:  # a compile-time constant
        carried = carried_code(model.state, cell.carried_pe)
    return carried


@njit(cache=True, inline="always", error_model="numpy")
def episode_start(model, cell: Cell, values, baseline, multiplier) -> Episode:
    """Start session ``cell``: draw its baselines into ``baseline`` (STREAM_PATIENT); return
    its :class:`Episode` (noise, carried state digit, generators, patient).

    ``values`` (knot values) and ``multiplier`` are scratch. Every driver starts its
    sessions here, so a session's patient and random streams are the same whoever plays
    it; the generators are separate streams, so using one moves none of the others' draws.
    """
    cohort = model.cohort
    p = cell.patient
    sd = session_noise(cohort, cell)
    sample_baselines(
        cohort,
        cell.pattern,
        sd,
        model.session.goal,
        stream_state(cell.seed, cell.episode, np.uint64(STREAM_PATIENT)),
        values,
        baseline,
        multiplier,
        cell.capacity,
    )
    return Episode(
        sd,
        carried_digit(model, cell) if CARRY_ON else 0,  # (no copy of the model without it)
        stream_state(cell.seed, cell.episode, np.uint64(STREAM_POLICY)),
        stream_state(cell.seed, cell.episode, np.uint64(STREAM_PERCEPTION)),
        (
            stream_state(cell.seed, cell.episode, np.uint64(STREAM_PAIN)),
            cohort.pain_mentioned[p],
            cohort.pain_strong[p],
        ),
        stream_state(cell.seed, cell.episode, np.uint64(STREAM_ROM)),
        stream_state(cell.seed, cell.episode, np.uint64(STREAM_EXPLORE)),
        patient_anchors(cohort, p),
        cohort.tolerance[p],
    )


@njit(cache=True, inline="always", error_model="numpy")
def batch_belief(model, hyp, cells):
    """A :func:`belief_scratch` of hypotheses ``hyp`` sized for every session of ``cells``."""
    capacity_max = cells.capacity.max() if cells.capacity.shape[0] > 0 else 1.0
    sd_max = max(model.cohort.noise_sd.max(), cells.noise_sd)
    return belief_scratch(model, hyp, sd_max, capacity_max)


@njit(cache=True, inline="always", error_model="numpy")
def state_belief_start(model, cell: Cell, sd: float, belief) -> int:
    """Reset the ``belief_capacity`` feature's posterior for session ``cell``; its ``jmax``
    (0 without the feature: ``belief`` is then None and unread)."""
    jmax = 0
    if BELIEF_ON:  # a compile-time constant
        jmax = belief_start(model, cell.patient, sd, cell.capacity, belief)
    return jmax


# --- the policies that plan with the model, in the batch drivers (ORACLE_ON, PLANNER_ON) ---


@njit(cache=True, inline="always", error_model="numpy")
def planner_scratch(model, hyp, cells):
    """The belief policy's planner for a batch: (posterior scratch, posterior, action
    values, each patient's rewards of every (set, action, baseline) and whether they are
    filled, each patient's predictive CDFs (or one set's) and whether filled, whether
    CDFs are kept per patient).

    The rewards are filled when a patient is first met (:func:`plan_episode`): the planner
    reads them instead of replaying the set step per set. The CDFs of every (set,
    hypothesis, baseline) at capacity scale 1 (every session outside a course) are kept
    per patient when small enough; otherwise one set's is filled before it is planned.
    """
    planner = batch_belief(model, hyp, cells)
    n_actions = model.actions.shape[0]
    n_patients = model.cohort.tolerance.shape[0]
    n_sets = model.session.n_sets
    n_h = hyp.pattern.shape[0]
    n_j = planner[4].shape[0]
    posterior = np.empty(n_h, dtype=np.float64)
    planned_values = np.empty(n_actions, dtype=np.float64)
    rewards = np.empty((n_patients * n_sets, n_actions, n_j))
    rewards_ready = np.zeros(n_patients, dtype=np.bool_)
    cached = n_patients * n_sets * n_h * n_j <= _CDF_CACHE_MAX
    cdf = np.empty((n_patients * n_sets if cached else 1, n_h, n_j))
    cdf_ready = np.zeros(n_patients, dtype=np.bool_)
    return planner, posterior, planned_values, rewards, rewards_ready, cdf, cdf_ready, cached


@njit(cache=True, inline="always", error_model="numpy")
def plan_episode(model, planning, cell: Cell, sd: float, anchors: Anchors, scratch):
    """Start the planner (a :func:`planner_scratch`) on session ``cell``: (its ``jmax``,
    whether its CDFs are the patient's kept ones); fills what the patient has not yet."""
    planner, _, _, rewards, rewards_ready, cdf, cdf_ready, cached = planning
    p = cell.patient
    n_sets = model.session.n_sets
    plan_jmax = belief_start(model, p, sd, cell.capacity, planner)
    if not rewards_ready[p]:
        for t in range(n_sets):
            set_rewards(model, anchors, t, rewards, p * n_sets + t, scratch)
        rewards_ready[p] = True
    keep = cached and cell.capacity == 1.0
    if keep and not cdf_ready[p]:
        for t in range(n_sets):
            fill_cdf(planner, t, sd, cdf, p * n_sets + t)
        cdf_ready[p] = True
    return plan_jmax, keep


@njit(cache=True, inline="always", error_model="numpy")
def planner_start(model, policy: int, planning, cell: Cell, ep: Episode, scratch):
    """:func:`plan_episode` of session ``cell`` for the belief policy; (0, False) for the
    others (the oracle reads the truth, not a posterior) and without the planner."""
    plan = NO_PLAN
    # Nested, not ``and``: numba prunes a branch on the compile-time constant alone.
    if PLANNER_ON:  # noqa: SIM102
        if policy == POLICY_BELIEF:
            plan = plan_episode(model, planning, cell, ep.sd, ep.anchors, scratch)
    return plan


@njit(cache=True, inline="always", error_model="numpy")
def plan_set(model, planning, p: int, s: int, sd: float, plan_jmax: int, keep: bool) -> int:
    """The belief policy's action at set ``s`` of patient ``p``'s session (after
    :func:`plan_episode`; the posterior holds the sets before ``s``)."""
    planner, posterior, planned_values, rewards, _, cdf, _, _ = planning
    c = p * model.session.n_sets + s
    if not keep:
        c = 0
        fill_cdf(planner, s, sd, cdf, 0)
    belief_action_values(
        planner,
        plan_jmax,
        cdf,
        c,
        rewards,
        p * model.session.n_sets + s,
        posterior,
        planned_values,
    )
    return best_action(planned_values)


@njit(cache=True, inline="always", error_model="numpy")
def planned_action(model, policy: int, planning, p: int, s: int, ep: Episode, row, plan, scratch):
    """The action a policy that plans with the model takes at set ``s``: the oracle's, from
    the hidden true baseline (``ORACLE_ON``), or the belief policy's, from its posterior
    (``PLANNER_ON``; ``plan``: its :func:`plan_episode`); 0 for every other policy and
    in a module compiled without either (they do not read it)."""
    planned = 0
    # Nested, not ``and``: numba prunes a branch on the compile-time constant alone.
    if ORACLE_ON:  # noqa: SIM102
        if policy == POLICY_ORACLE:  # the one rule that needs the hidden truth
            planned = oracle_pick(model, ep.anchors, s, row.baseline[s], scratch)
    if PLANNER_ON:  # noqa: SIM102
        if policy == POLICY_BELIEF:
            planned = plan_set(model, planning, p, s, ep.sd, plan[0], plan[1])
    return planned


@njit(cache=True, inline="always", error_model="numpy")
def plans_ahead(policy: int) -> None:
    """Refuse the oracle in a module compiled without ``ORACLE_ON`` and the belief policy
    in one without ``PLANNER_ON``: its drivers would not plan it."""
    # Nested, not ``and``: numba prunes a branch on the compile-time constant alone.
    if not ORACLE_ON:  # noqa: SIM102
        if policy == POLICY_ORACLE:
            raise ValueError("the oracle runs in the oracle's kernels")
    if not PLANNER_ON:  # noqa: SIM102
        if policy == POLICY_BELIEF:
            raise ValueError("the belief policy runs in the planner's kernels")


@njit(cache=True, nogil=True, error_model="numpy", **NO_CFUNC)
def play_episodes(model, policy: int, q_table, hyp, cells, records, spare, lo: int, hi: int, out):
    """Simulate sessions ``lo..hi-1`` of ``cells``; their rewards go to ``out``.

    ``q_table`` is the table policy's, ``hyp`` the belief policy's ``HypothesisArrays``
    (read only in a module compiled with ``PLANNER_ON``: its posterior is kept set by set,
    the same numbers :func:`belief_values` rebuilds for a stepped session).

    ``records`` is a [episodes, sets] ``SetLog`` that gets every set, or None for rewards
    only: then the sessions are played into ``spare``, a one-row [1, sets] scratch log
    (None with ``records``: one log fewer to unbox and type),
    and only what the robot perceived is written (state codes only for a Q-table). numba
    compiles the two cases apart (a branch on ``records is None`` is decided by its type),
    so the rewards-only loop has no record writes. Each episode seeds its own generators
    from (seed, offset + index), so results do not depend on how episodes are split over
    threads; the GIL is released, so the caller runs chunks on several threads
    (docs/architecture.md).
    """
    states = records is not None or policy == POLICY_TABLE
    # Each ``model.session`` read copies its arrays' reference counts into the compiled
    # code: the parts of the model used here are bound once.
    session = model.session
    goals = session.goal
    n_sets = session.n_sets
    st = model.state  # observed_state's parts of the model
    pct_of_goal = session.pct_of_goal
    parts = (session, model.reward, model.perception, model.safety)  # play_set's
    actions = model.actions
    n_actions = actions.shape[0]
    zero = nearest_action(actions, 0.0)
    # Instructed reps per (set, action), once per batch: the rounding is on each set's
    # critical path.
    instructed_at = np.empty((n_sets, n_actions), dtype=np.int64)
    for s in range(n_sets):
        for a in range(n_actions):
            instructed_at[s, a] = instructed_reps(goals[s], actions[a])
    values = np.empty(model.cohort.knot_set.shape[1], dtype=np.float64)
    multiplier = np.empty(n_sets, dtype=np.float64)
    # Only the planning policies score a set ahead; without them, no [1, T] allocation to
    # compile (one np.empty specialisation: 0.1 s of a cold first simulation).
    scratch = np.empty((1, model.reward.n_terms)) if ORACLE_ON or PLANNER_ON else None
    belief = batch_belief(model, model.state.hypotheses, cells) if BELIEF_ON else None
    plans_ahead(policy)
    # A compile-time constant: only the planning policies' module plans.
    planning = planner_scratch(model, hyp, cells) if PLANNER_ON else None
    # One row of views for the whole batch: each view costs reference counting. (Scratch
    # allocated here instead made this kernel's first compile 1.5x as long.) The index is
    # an int64, not the literal 0, which would compile log_row a second time.
    if spare is not None:  # None (with records) is decided at compile time
        row = log_row(spare, lo - lo)
    for e in range(lo, hi):
        if records is not None:
            row = log_row(records, e)
        cell = cell_at(cells, e, np.uint64(cells.offset + e))
        ep = episode_start(model, cell, values, row.baseline, multiplier)
        policy_rng = ep.policy_rng
        perception_rng = ep.perception_rng
        if EXPLORE_ON:  # a compile-time constant: a plan that does not explore draws nothing
            explore_rng = ep.explore_rng
            propensity = 1.0
        # Each call below inlined for nothing would still copy ``model`` (a reference count
        # for each of its 40-odd arrays): the compile-time constant prunes it here.
        jmax = state_belief_start(model, cell, ep.sd, belief) if BELIEF_ON else 0
        plan = planner_start(model, policy, planning, cell, ep, scratch) if PLANNER_ON else NO_PLAN
        heuristic = zero
        last_pe = np.nan
        total = 0.0
        for s in range(n_sets):
            state = 0
            if states:
                state = observed_state(
                    st, pct_of_goal, ep.tolerance, s, row, last_pe, ep.carried, belief
                )
                row.state[s] = state
            planned = 0
            if ORACLE_ON or PLANNER_ON:  # compile-time constants
                planned = planned_action(
                    model, policy, planning, cell.patient, s, ep, row, plan, scratch
                )
            turn = (zero, heuristic, heuristic, planned)
            a, policy_rng, uniform = choose(policy, state, q_table, turn, policy_rng, n_actions)
            if EXPLORE_ON:
                a, propensity, explore_rng = explore(model, s, a, uniform, row, explore_rng)
            choice = SetInput(a, instructed_at[s, a], actions[a], -1, np.nan, 0, 0, -1, np.nan)
            r, perception_rng, truth = play_set(
                parts, ep.anchors, s, choice, row, perception_rng, ep.pain, ep.rom_rng
            )
            if records is not None:  # decided at compile time
                record_set(row, s, r, truth)
                if EXPLORE_ON:
                    row.propensity[s] = propensity
            # Nested, not ``and``: numba prunes a branch on the compile-time constant alone.
            if BELIEF_ON:  # noqa: SIM102
                if states:
                    belief_observe(model, ep.anchors, s, row, ep.sd, jmax, belief)
            if PLANNER_ON:  # noqa: SIM102
                if policy == POLICY_BELIEF:  # (planning is None only without PLANNER_ON)
                    belief_observe(model, ep.anchors, s, row, ep.sd, plan[0], planning[0])  # type: ignore[index]
            heard = row.reported[s]
            if not np.isnan(heard):
                last_pe = heard
            total += r
            # The heuristic's next action, from the action taken: the heuristic policy's
            # own, or a table's (its fallback in a state it never visited). Written out in
            # each driver, not a helper: an inlined call reading arrays only inside a
            # branch costs reference counting on every set (10x slower batches).
            if policy == POLICY_HEURISTIC or policy == POLICY_TABLE:
                heuristic = heuristic_next(
                    actions, a, goals[s], row.instructed[s], row.observed[s], heard
                )
        out[e] = total


# --- a policy's actions along logged sessions (off-policy evaluation) --------------------


@njit(cache=True, nogil=True, error_model="numpy", **NO_CFUNC)
def replay_actions(model, policy: int, q_table, hyp, cells, logged, out) -> None:
    """The action built-in ``policy`` would pick before every set of logged sessions.

    ``logged`` is a [episodes, sets] ``SetLog`` of what was done: ``action`` (-1: typed in,
    read as the nearest action to the instruction), ``instructed``, ``observed``,
    ``reported`` (NaN: nothing heard) and ``baseline`` (read by the oracle only). Each set's
    state is built from the sets before it, as the robot would have, and the policy acts
    on it with :func:`choose`; its heuristic (and a table's fallback) steps from the
    logged action. ``out[e, s]`` gets the action and ``logged.state[e, s]`` the state.
    """
    goals = model.session.goal
    actions = model.actions
    n_actions = actions.shape[0]
    zero = nearest_action(actions, 0.0)
    values = np.empty(model.cohort.knot_set.shape[1], dtype=np.float64)
    multiplier = np.empty(model.session.n_sets, dtype=np.float64)
    drawn = np.empty(model.session.n_sets, dtype=np.int64)
    st = model.state  # observed_state's parts of the model
    pct_of_goal = model.session.pct_of_goal
    scratch = np.empty((1, model.reward.n_terms)) if ORACLE_ON or PLANNER_ON else None
    belief = batch_belief(model, model.state.hypotheses, cells) if BELIEF_ON else None
    plans_ahead(policy)
    planning = planner_scratch(model, hyp, cells) if PLANNER_ON else None
    for e in range(cells.patient.shape[0]):
        row = log_row(logged, e)
        cell = cell_at(cells, e, np.uint64(cells.offset + e))
        # The session's generators and carried digit; its drawn baselines are not read.
        ep = episode_start(model, cell, values, drawn, multiplier)
        policy_rng = ep.policy_rng
        # Each call below inlined for nothing would still copy ``model`` (a reference count
        # for each of its 40-odd arrays): the compile-time constant prunes it here.
        jmax = state_belief_start(model, cell, ep.sd, belief) if BELIEF_ON else 0
        plan = planner_start(model, policy, planning, cell, ep, scratch) if PLANNER_ON else NO_PLAN
        heuristic = zero
        last_pe = np.nan
        for s in range(model.session.n_sets):
            state = observed_state(
                st, pct_of_goal, ep.tolerance, s, row, last_pe, ep.carried, belief
            )
            row.state[s] = state
            planned = 0
            if ORACLE_ON or PLANNER_ON:  # compile-time constants
                planned = planned_action(
                    model, policy, planning, cell.patient, s, ep, row, plan, scratch
                )
            turn = (zero, heuristic, heuristic, planned)
            a, policy_rng, _ = choose(policy, state, q_table, turn, policy_rng, n_actions)
            out[e, s] = a
            if BELIEF_ON:
                belief_observe(model, ep.anchors, s, row, ep.sd, jmax, belief)
            if PLANNER_ON:  # noqa: SIM102
                if policy == POLICY_BELIEF:  # (planning is None only without PLANNER_ON)
                    belief_observe(model, ep.anchors, s, row, ep.sd, plan[0], planning[0])  # type: ignore[index]
            heard = row.reported[s]
            if not np.isnan(heard):
                last_pe = heard
            taken = row.action[s]
            if taken < 0:
                taken = nearest_action(actions, row.instructed[s] / goals[s] - 1.0)
            if policy == POLICY_HEURISTIC or policy == POLICY_TABLE:
                heuristic = heuristic_next(
                    actions, taken, goals[s], row.instructed[s], row.observed[s], heard
                )


# --- one session stepped from Python (SessionCore) -------------------------------------


@njit(cache=True, error_model="numpy", **NO_CFUNC)
def session_start(model, cell: Cell, log: SetLog, multiplier) -> None:
    """Draw the session's baselines into ``log.baseline`` (and the multipliers)."""
    values = np.empty(model.cohort.knot_set.shape[1], dtype=np.float64)
    episode_start(model, cell, values, log.baseline, multiplier)


@njit(cache=True, error_model="numpy", **NO_CFUNC)
def session_state(model, cell: Cell, s: int, log: SetLog, last_pe: float) -> int:
    """The state code before set ``s`` of session ``cell`` (its noise and capacity scale:
    the belief feature's; its carried PE: the last_session_pe feature's)."""
    p = cell.patient
    tolerance = model.cohort.tolerance[p]
    carried = carried_digit(model, cell)
    if BELIEF_ON:  # the posterior from scratch: a stepped session keeps no weights
        sd = session_noise(model.cohort, cell)
        belief = belief_scratch(model, model.state.hypotheses, sd, cell.capacity)
        jmax = state_belief_start(model, cell, sd, belief)
        anchors = patient_anchors(model.cohort, p)
        for j in range(s):
            belief_observe(model, anchors, j, log, sd, jmax, belief)
        code = observed_state(
            model.state, model.session.pct_of_goal, tolerance, s, log, last_pe, carried, belief
        )
    else:
        code = observed_state(
            model.state, model.session.pct_of_goal, tolerance, s, log, last_pe, carried, None
        )
    return code


@njit(cache=True, error_model="numpy", **NO_CFUNC)
def session_choose(model, policy: int, p: int, s: int, state: int, q_table, log, turn, rng, terms):
    """:func:`choose` for patient ``p`` at set ``s`` of a stepped session (``turn``: the
    fixed, heuristic and fallback actions; the oracle's is added here)."""
    oracle = 0
    if policy == POLICY_ORACLE:
        oracle = oracle_pick(model, patient_anchors(model.cohort, p), s, log.baseline[s], terms)
    fixed, heuristic, fallback = turn
    turn = (fixed, heuristic, fallback, oracle)
    return choose(policy, state, q_table, turn, rng, model.actions.shape[0])


@njit(cache=True, error_model="numpy", **NO_CFUNC)
def session_explore(model, s: int, a: int, uniform: bool, log: SetLog, rng):
    """:func:`explore` for a stepped session (an exploring live robot, a stepped policy)."""
    return explore(model, s, a, uniform, log, rng)


@njit(cache=True, error_model="numpy", **NO_CFUNC)
def session_play(
    model,
    p: int,
    s: int,
    choice: SetInput,
    log: SetLog,
    rng: np.uint64,
    pain_rng: np.uint64,
    rom_rng: np.uint64,
):
    """:func:`play_set` and :func:`record_set` for patient ``p`` (``pain_rng``, ``rom_rng``:
    the session's STREAM_PAIN and STREAM_ROM generators); returns (reward, perception
    generator)."""
    pain = (pain_rng, model.cohort.pain_mentioned[p], model.cohort.pain_strong[p])
    anchors = patient_anchors(model.cohort, p)
    parts = (model.session, model.reward, model.perception, model.safety)
    reward, rng, truth = play_set(parts, anchors, s, choice, log, rng, pain, rom_rng)
    record_set(log, s, reward, truth)
    return reward, rng


@njit(cache=True, error_model="numpy", **NO_CFUNC)
def session_outcome(model, p: int, s: int, instructed: int, action: float, baseline: int, terms):
    """:func:`outcome` for patient ``p`` (a preview that changes only ``terms[0]``)."""
    anchors = patient_anchors(model.cohort, p)
    truth = (baseline, -1, np.nan)
    return outcome(model.session, model.reward, anchors, s, instructed, action, truth, terms, 0)


@njit(cache=True, error_model="numpy", **NO_CFUNC)
def session_shield(model, s: int, requested: int, log: SetLog):
    """(instructed reps, rule code, the rule of a rest due before it or 0) the plan's
    limits give set ``s`` for ``requested`` reps, from the sets already in ``log``."""
    reps, rule = shield(model.safety, model.session, s, requested, log)
    return reps, rule, rest_due(model.safety, s, log)


# --- sessions played set by set in batches: a policy outside the kernels acts between sets --


@njit(cache=True, nogil=True, error_model="numpy", **NO_CFUNC)
def batch_begin(model, cells, episodes, log: SetLog, streams, lo: int, hi: int) -> None:
    """Start sessions ``lo..hi-1`` of ``cells`` in ``log`` ([episodes, sets]), session
    ``e`` with the random streams of episode number ``episodes[e]``: their baselines, and
    their perception, pain and ROM generators into ``streams[e]`` (uint64 [E, 3]).

    With :func:`batch_states` and :func:`batch_play` this plays a batch set by set, one
    call per set, so that a policy outside the kernels (a neural network) acts on every
    session's state in one call: the same sessions as :func:`session_start`,
    :func:`session_state` and :func:`session_play` step one at a time.
    """
    values = np.empty(model.cohort.knot_set.shape[1], dtype=np.float64)
    multiplier = np.empty(model.session.n_sets, dtype=np.float64)
    for e in range(lo, hi):
        ep = episode_start(
            model, cell_at(cells, e, episodes[e]), values, log.baseline[e], multiplier
        )
        streams[e, 0] = ep.perception_rng
        streams[e, 1] = ep.pain[0]
        streams[e, 2] = ep.rom_rng
        for s in range(model.session.n_sets):
            log.reported[e, s] = np.nan


@njit(cache=True, nogil=True, error_model="numpy", **NO_CFUNC)
def batch_states(model, cells, s: int, log: SetLog, last_pe, lo: int, hi: int, out) -> None:
    """The state code before set ``s`` of sessions ``lo..hi-1`` into ``out[e]`` and the log
    (``last_pe[e]``: the last PE heard, NaN: none yet)."""
    for e in range(lo, hi):
        row = log_row(log, e)
        cell = cell_at(cells, e, np.uint64(cells.offset + e))
        code = session_state(model, cell, s, row, last_pe[e])
        row.state[s] = code
        out[e] = code


@njit(cache=True, nogil=True, error_model="numpy", **NO_CFUNC)
def batch_play(model, cells, s: int, chosen, log: SetLog, streams, last_pe, returns, lo, hi):
    """Play set ``s`` of sessions ``lo..hi-1`` with action indices ``chosen[e]`` and record
    it; add each reward to ``returns[e]`` and keep the PE heard in ``last_pe[e]``."""
    session = model.session
    goal = session.goal[s]
    parts = (session, model.reward, model.perception, model.safety)  # play_set's
    actions = model.actions
    for e in range(lo, hi):
        a = chosen[e]
        p = cells.patient[e]
        row = log_row(log, e)
        choice = SetInput(
            a, instructed_reps(goal, actions[a]), actions[a], -1, np.nan, 0, 0, -1, np.nan
        )
        pain = (streams[e, 1], model.cohort.pain_mentioned[p], model.cohort.pain_strong[p])
        anchors = patient_anchors(model.cohort, p)
        reward, rng, truth = play_set(
            parts, anchors, s, choice, row, streams[e, 0], pain, streams[e, 2]
        )
        record_set(row, s, reward, truth)
        streams[e, 0] = rng
        heard = row.reported[s]
        if not np.isnan(heard):
            last_pe[e] = heard
        returns[e] += reward


# --- tabular Q-learning ------------------------------------------------------------------


@njit(cache=True, error_model="numpy", **NO_CFUNC)
def q_learning(model, settings, seed: np.uint64, q, visits, returns, contexts) -> int:
    """Train ``q`` in place for ``settings.steps`` set-steps; return the finished episodes.

    Episode ``e`` draws its (patient, pattern) cell uniformly from the STREAM_TRAIN stream
    of (seed, e) or, when the ``contexts`` table (a ``Cells``) has rows, one row of it
    uniformly (patient, pattern, capacity scale, carried PE: a course's sessions); that
    stream then also drives exploration. Its baselines and what the robot perceives come
    from the STREAM_PATIENT and STREAM_PERCEPTION streams exactly as in simulation. States
    are built from what the robot perceived, rewards from the truth. ``returns[e]`` gets
    each finished episode's reward. A run stops mid-episode when the budget is spent.
    """
    seed = np.uint64(seed)
    cohort = model.cohort
    session = model.session
    n_sets = session.n_sets
    parts = (session, model.reward, model.perception, model.safety)  # play_set's
    actions = model.actions
    n_actions = actions.shape[0]
    values = np.empty(cohort.knot_set.shape[1], dtype=np.float64)
    multiplier = np.empty(n_sets, dtype=np.float64)
    log = session_log(n_sets, model.reward.n_terms)
    log.instructed[:] = 0
    log.reported[:] = np.nan
    n_contexts = contexts.patient.shape[0]
    belief = batch_belief(model, model.state.hypotheses, contexts) if BELIEF_ON else None
    step = 0
    episode = 0
    while step < settings.steps:
        rng = stream_state(seed, np.uint64(episode), np.uint64(STREAM_TRAIN))
        capacity = 1.0
        carried_pe = np.nan
        if n_contexts == 0:
            rng, p = next_index(rng, cohort.tolerance.shape[0])
            rng, k = next_index(rng, cohort.pattern_kind.shape[0])
        else:
            rng, i = next_index(rng, n_contexts)
            p = contexts.patient[i]
            k = contexts.pattern[i]
            capacity = contexts.capacity[i]
            carried_pe = contexts.carried_pe[i]
        cell = Cell(p, k, seed, np.uint64(episode), -1.0, capacity, carried_pe)
        ep = episode_start(model, cell, values, log.baseline, multiplier)
        perception_rng = ep.perception_rng
        last_pe = np.nan
        total = 0.0
        jmax = state_belief_start(model, cell, ep.sd, belief)
        state = observed_state(
            model.state,
            model.session.pct_of_goal,
            ep.tolerance,
            0,
            log,
            last_pe,
            ep.carried,
            belief,
        )
        for s in range(n_sets):
            if step >= settings.steps:
                return episode
            eps = epsilon_at(step, settings.eps_start, settings.eps_end, settings.eps_decay)
            rng, u = next_uniform(rng)
            if u < eps:
                rng, a = next_index(rng, n_actions)
            else:
                a = greedy_action(q, state)
            instructed = instructed_reps(model.session.goal[s], actions[a])
            choice = SetInput(a, instructed, actions[a], -1, np.nan, 0, 0, -1, np.nan)
            r, perception_rng, _ = play_set(
                parts, ep.anchors, s, choice, log, perception_rng, ep.pain, ep.rom_rng
            )
            if BELIEF_ON:
                belief_observe(model, ep.anchors, s, log, ep.sd, jmax, belief)
            if not np.isnan(log.reported[s]):
                last_pe = log.reported[s]
            target = r
            next_state = 0
            if s + 1 < n_sets:
                next_state = observed_state(
                    model.state,
                    model.session.pct_of_goal,
                    ep.tolerance,
                    s + 1,
                    log,
                    last_pe,
                    ep.carried,
                    belief,
                )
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


@njit(cache=True, inline="always", error_model="numpy")
def set_rewards(model, anchors: Anchors, t: int, out, r: int, terms) -> None:
    """``out[r, a, j]``: the reward of action ``a`` at set ``t`` if the baseline is ``j``
    reps (every ``j`` the last axis holds; ``terms`` ([1, T]) is scratch)."""
    actions = model.actions
    goal = model.session.goal[t]
    for a in range(actions.shape[0]):
        ins = instructed_reps(goal, actions[a])
        for j in range(out.shape[2]):
            truth = (j, -1, np.nan)
            out[r, a, j] = outcome(
                model.session, model.reward, anchors, t, ins, actions[a], truth, terms, 0
            )[2]


@njit(cache=True, inline="always", error_model="numpy")
def fill_cdf(belief, t: int, sd: float, out, c: int) -> None:
    """``out[c, h, j]``: P(baseline <= j) at set ``t`` under hypothesis ``h`` of
    ``belief`` (baseline noise ``sd``), for every ``j`` the last axis holds."""
    mu = belief[0]
    for h in range(mu.shape[0]):
        value = 0.0
        for j in range(out.shape[2]):
            if value < 1.0:  # once 1 it stays 1 (the CDF is monotone): no more to compute
                value = baseline_cdf(j + 0.5, mu[h, t], sd)
            out[c, h, j] = value


@njit(cache=True, inline="always", error_model="numpy")
def belief_action_values(
    belief, jmax: int, cdf, c: int, rewards, r: int, out_posterior, out_values
) -> None:
    """Expected reward of each action at a set under ``belief`` (a :func:`belief_scratch`
    holding the posterior after the sets before it) into ``out_values``; ``cdf[c]`` is the
    set's :func:`fill_cdf` and ``rewards[r]`` its :func:`set_rewards` (both for baselines
    up to at least ``jmax``); ``out_posterior`` gets the normalised posterior."""
    mu, _, _, logw, like, _, _, _ = belief
    n_h = mu.shape[0]
    top = logw.max()
    total = 0.0
    for h in range(n_h):
        out_posterior[h] = math.exp(logw[h] - top)
        total += out_posterior[h]
    for h in range(n_h):
        out_posterior[h] /= total
    # Posterior predictive of this set's baseline, j = 0..jmax (jmax: "or more"), in the
    # scratch ``like`` (sized for the largest jmax; observe_set uses it only after this).
    pred = like
    for j in range(jmax + 1):
        pred[j] = 0.0
    for h in range(n_h):
        w = out_posterior[h]
        if w < 1e-15:
            continue
        prev = 0.0
        for j in range(jmax):
            below = cdf[c, h, j]
            pred[j] += w * (below - prev)
            prev = below
            if prev == 1.0:  # every later term adds exactly 0.0: the same sums, sooner
                break
        pred[jmax] += w * (1.0 - prev)
    for a in range(out_values.shape[0]):
        value = 0.0
        for j in range(jmax + 1):
            if pred[j] < 1e-15:
                continue
            value += pred[j] * rewards[r, a, j]
        out_values[a] = value


@njit(cache=True, inline="always", error_model="numpy")
def best_action(values) -> int:
    """The index of the highest value (the first on ties, as ``np.argmax``)."""
    best = 0
    for a in range(1, values.shape[0]):
        if values[a] > values[best]:
            best = a
    return best


@njit(cache=True, error_model="numpy", **NO_CFUNC)
def belief_values(model, cell: Cell, hyp, t: int, log: SetLog, out_posterior, out_values) -> None:
    """Expected reward of each action at set ``t`` under the posterior from sets ``< t``.

    ``hyp`` is the policy's ``HypothesisArrays``; ``cell`` gives the patient, the baseline
    noise and the day's capacity scale it reasons with. ``log.instructed``,
    ``log.observed`` and ``log.reported`` are what the robot asked for, counted and heard
    (NaN: no score heard), through the model's perception error. ``out_posterior`` gets
    the normalised posterior. The posterior is the ``belief_capacity`` feature's own; the
    batch kernel keeps the same posterior set by set (``PLANNER_ON``) instead of rebuilding it.
    """
    p = cell.patient
    sd = session_noise(model.cohort, cell)
    belief = belief_scratch(model, hyp, sd, cell.capacity)
    jmax = belief_start(model, p, sd, cell.capacity, belief)
    anchors = patient_anchors(model.cohort, p)
    for s in range(t):
        belief_observe(model, anchors, s, log, sd, jmax, belief)
    terms = np.empty((1, model.reward.n_terms), dtype=np.float64)
    rewards = np.empty((1, model.actions.shape[0], jmax + 1), dtype=np.float64)
    set_rewards(model, anchors, t, rewards, 0, terms)
    cdf = np.empty((1, hyp.pattern.shape[0], jmax + 1), dtype=np.float64)
    fill_cdf(belief, t, sd, cdf, 0)
    belief_action_values(belief, jmax, cdf, 0, rewards, 0, out_posterior, out_values)

"""A slow, obviously-correct pure-Python twin of tabular Q-learning.

It trains on the pydantic models (plan, cohort, reward, state and actions) with the twin's
own equations (:mod:`.model`) and SplitMix64 (:mod:`.rng`), following the numba training
loop's order of draws, so the two tables agree to rounding. Written out plainly:

* Episode ``e`` draws its patient, then its pattern, uniformly from the STREAM_TRAIN
  stream of (seed, e) or, given a table of contexts (a course's sessions), one row of it
  uniformly (patient, pattern, capacity scale, carried PE); that stream then drives
  exploration. Baselines come from the
  STREAM_PATIENT stream and what the robot perceives from the STREAM_PERCEPTION stream,
  exactly as in a simulated session.
* At global step ``t`` the agent explores with probability
  ``eps_start + (eps_end - eps_start) * min(1, t / max(1, decay_fraction * steps))``:
  one uniform decides, a second picks the action; otherwise it takes the first action
  of highest value.
* States are built from the reps observed and the PE reported; rewards from the true ones.
* ``Q[s, a] += alpha * (r + gamma * max Q[s'] - Q[s, a])``, without the bootstrap after
  the last set; ``alpha`` is the constant learning rate, or ``max(1 / visits, floor)``.
* Training stops mid-episode once ``steps`` set-steps are spent.
"""

from __future__ import annotations

from collections.abc import Sequence

from ..schema import ExercisePlan, PatientProfile, PerformancePattern
from ..schema.policy import ActionSpec, StateSpec
from ..schema.reward import RewardSpec
from ..schema.sensing import PerceptionSpec
from .model import baselines, n_states, pe_asked, perceive, set_outcome, state_code
from .rng import STREAM_PATIENT, STREAM_PERCEPTION, STREAM_TRAIN, SplitMix

__all__ = ["q_learning"]


def q_learning(
    plan: ExercisePlan,
    patients: Sequence[PatientProfile],
    patterns: Sequence[PerformancePattern],
    reward: RewardSpec,
    *,
    steps: int,
    gamma: float,
    learning_rate: float | None,
    min_learning_rate: float,
    eps_start: float,
    eps_end: float,
    decay_fraction: float,
    seed: int,
    state: StateSpec | None = None,
    actions: ActionSpec | None = None,
    noise_sd: float | None = None,
    perception: PerceptionSpec | None = None,
    contexts: Sequence[tuple[int, int, float, float | None]] = (),
) -> list[list[float]]:
    """Train a Q-table in plain Python; one row per state code, one column per action.

    Args:
        plan, patients, patterns, reward: the session and cohort, in the compiled model's
            order (patient ``p`` and pattern ``k`` are drawn by index into these).
        steps: set-steps to train for.
        gamma: discount factor.
        learning_rate: a constant step size, or None for ``1 / visits``.
        min_learning_rate: the floor of ``1 / visits``.
        eps_start, eps_end, decay_fraction: the linear exploration schedule.
        seed: the run's seed.
        state, actions: the declared state features and action grid (default: the paper's).
        noise_sd: baseline noise for every patient (default: each patient's own).
        perception: the robot's perception error (default: perfect perception).
        contexts: rows (patient index, pattern index, capacity scale, carried PE or None)
            to draw each episode's session from; empty: patients and patterns uniformly.
    """
    state = state or StateSpec()
    grid = (actions or ActionSpec()).grid()
    goals = plan.goal_per_set()
    n_sets, n_actions = plan.n_sets, len(grid)
    q = [[0.0] * n_actions for _ in range(n_states(state, plan))]
    visits = [[0] * n_actions for _ in q]
    decay = max(1.0, decay_fraction * steps)
    step = 0
    episode = 0
    while step < steps:
        rng = SplitMix(seed, episode, STREAM_TRAIN)
        capacity, carried = 1.0, None
        if contexts:
            p, k, capacity, carried = contexts[rng.index(len(contexts))]
            patient, pattern = patients[p], patterns[k]
        else:
            patient = patients[rng.index(len(patients))]
            pattern = patterns[rng.index(len(patterns))]
        sd = patient.noise_sd if noise_sd is None else noise_sd
        base = baselines(pattern, goals, sd, SplitMix(seed, episode, STREAM_PATIENT), capacity)
        sense = SplitMix(seed, episode, STREAM_PERCEPTION)
        instructed = [0] * n_sets
        observed = [0] * n_sets
        last_pe: float | None = None
        for s in range(n_sets):
            if step >= steps:
                return q
            code = state_code(
                state, plan, s, patient.tolerance, observed, instructed, last_pe, carried
            )
            eps = eps_start + (eps_end - eps_start) * min(1.0, step / decay)
            explore = rng.uniform() < eps
            # Explore: a second draw picks the action; exploit: the first maximum.
            a = rng.index(n_actions) if explore else q[code].index(max(q[code]))
            ins, ach, pe, r, _ = set_outcome(
                reward, patient, goals[s], base[s], grid[a], s + 1, n_sets
            )
            observed_now, reported = perceive(perception, sense, ach, pe, pe_asked(plan, s))
            instructed[s], observed[s] = ins, observed_now
            if reported is not None:
                last_pe = reported
            target = r
            if s + 1 < n_sets:
                nxt = state_code(
                    state, plan, s + 1, patient.tolerance, observed, instructed, last_pe, carried
                )
                target += gamma * max(q[nxt])
            visits[code][a] += 1
            alpha = (
                learning_rate
                if learning_rate is not None
                else max(1.0 / visits[code][a], min_learning_rate)
            )
            q[code][a] += alpha * (target - q[code][a])
            step += 1
        episode += 1
    return q

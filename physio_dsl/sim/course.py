"""Play a course: every simulated patient's sessions, one session index at a time.

Each session is played by the batch kernel (the same per-set step as any session) with the
session's capacity scale and the mean PE heard in the patient's previous attended session
(the ``last_session_pe`` state feature); between sessions :mod:`.course_rules` moves each
patient between stages. Session ``k`` of course ``c`` is episode ``k x courses + c`` of the
run's seed, and its missed/pattern draws come from a generator seeded by (seed, k): the same
course file and seed give bit-identical courses. :func:`physio_dsl.courses.simulate_course`
resolves the policy by name; training on a course (``train.course``) replays it with the
heuristic to get its session contexts.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..compile import CompiledModel
from ..compile.evaluation import plan_model
from ..loader.course import CourseBundle
from ..schema.policy import ActionSpec, StateSpec
from .course_rules import SessionSummary, capacity_on, next_stage
from .simulate import simulate_policy

__all__ = ["CourseResult", "course_models", "play_course"]

_DRAWS = 0x636F75727365  # "course": the stream of missed sessions and pattern draws


@dataclass
class CourseResult:
    """Per (course, session) arrays, [courses, sessions]; NaN where a session was missed."""

    bundle: CourseBundle
    policy: str
    seed: int
    days: np.ndarray  # [K] day of each session
    stage: np.ndarray  # int [N, K] 0-based stage the session was played at
    attended: np.ndarray  # bool [N, K]
    pattern: np.ndarray  # int [N, K] index into bundle.patterns
    capacity: np.ndarray  # float [N, K] capacity scale
    carried_pe: np.ndarray  # float [N, K] mean heard PE of the previous attended session
    mean_pe: np.ndarray  # float [N, K] mean heard exertion (NaN: none heard or missed)
    achieved_percent: np.ndarray  # float [N, K] counted / instructed reps x 100
    instructed: np.ndarray  # float [N, K] mean instructed reps per played set
    baseline: np.ndarray  # float [N, K] mean baseline reps per set (the day's capacity)
    reward: np.ndarray  # float [N, K] the session's reward
    event: np.ndarray  # object [N, K] "progressed", "regressed" or None after the session
    # With keep_sets: every attended session's per-set records, with course, session, day
    # and stage first (episode: the run's episode, k x courses + c).
    sets: list[dict[str, Any]] = field(default_factory=list)

    @property
    def n_courses(self) -> int:
        """Simulated patients."""
        return int(self.stage.shape[0])

    def first_progression(self) -> np.ndarray:
        """Per course, the 1-based session after which it first progressed (0: never)."""
        out = np.zeros(self.n_courses, dtype=np.int64)
        for c in range(self.n_courses):
            hits = [k for k, e in enumerate(self.event[c]) if e == "progressed"]
            out[c] = hits[0] + 1 if hits else 0
        return out


def course_models(
    bundle: CourseBundle, state: StateSpec | None, actions: ActionSpec | None
) -> list[CompiledModel]:
    """One compiled model per stage: the course's patient and patterns, the stage's plan,
    reward, noise and perception, and the policy's state and actions."""
    return [
        plan_model(stage, state, actions, patients=[bundle.patient], patterns=bundle.patterns)
        for stage in bundle.stages
    ]


def play_course(
    bundle: CourseBundle,
    models: Sequence[CompiledModel],
    policies: Sequence[Any],
    courses: int,
    seed: int,
    keep_sets: bool = False,
) -> CourseResult:
    """Simulate ``courses`` patients through the whole course, stage ``s`` played by
    ``policies[s]`` (a :class:`physio_dsl.agents.policies.Policy`) on ``models[s]``
    (``keep_sets``: keep every attended session's per-set records)."""
    spec = bundle.course
    n = int(courses)
    days = np.array(spec.session_days(), dtype=np.int64)
    k_total = days.shape[0]
    shape = (n, k_total)
    res = CourseResult(
        bundle=bundle,
        policy=policies[0].name,
        seed=seed,
        days=days,
        stage=np.zeros(shape, dtype=np.int64),
        attended=np.zeros(shape, dtype=bool),
        pattern=np.zeros(shape, dtype=np.int64),
        capacity=np.full(shape, np.nan),
        carried_pe=np.full(shape, np.nan),
        mean_pe=np.full(shape, np.nan),
        achieved_percent=np.full(shape, np.nan),
        instructed=np.full(shape, np.nan),
        baseline=np.full(shape, np.nan),
        reward=np.full(shape, np.nan),
        event=np.full(shape, None, dtype=object),
    )
    stage = np.full(n, spec.start_stage - 1, dtype=np.int64)
    streak = np.zeros(n, dtype=np.int64)
    last_day = np.full(n, -math.inf)
    last_pe = np.full(n, np.nan)  # the previous attended session's mean heard PE
    n_patterns = len(bundle.patterns)
    for k, day in enumerate(days.tolist()):
        draws = np.random.default_rng([seed, k, _DRAWS])
        missed = draws.random(n) < spec.missed_rate
        pattern = draws.integers(0, n_patterns, n)
        capacity = np.array(
            [capacity_on(spec, day, day - last_day[c], last_pe[c]) for c in range(n)]
        )
        carried = last_pe.copy()
        res.stage[:, k] = stage
        res.attended[:, k] = ~missed
        res.pattern[:, k] = pattern
        res.capacity[:, k] = capacity
        res.carried_pe[:, k] = carried
        for s in sorted(set(stage[~missed].tolist())):
            # Every course plays this stage's session (common random numbers: episode
            # k x n + c whatever the stage); only those at the stage keep it.
            sim = simulate_policy(
                models[s],
                policies[s],
                np.zeros(n, dtype=np.int64),
                pattern,
                seed=seed,
                episode_offset=k * n,
                capacity=capacity,
                carried_pe=carried,
            )
            here = np.flatnonzero((stage == s) & ~missed)
            if keep_sets:
                kept = set(here.tolist())
                name = bundle.stages[s].plan.name
                for rec in sim.records():
                    c = int(rec["episode"])
                    if c in kept:
                        head = {"course": c, "session": k + 1, "day": int(day), "stage": name}
                        res.sets.append({**head, **rec, "episode": k * n + c})
            for c in here.tolist():
                played = sim.instructed[c] > 0
                reported = sim.reported[c][~np.isnan(sim.reported[c])]
                total = int(sim.instructed[c][played].sum())
                observed = int(sim.observed[c][played].sum())
                res.mean_pe[c, k] = float(reported.mean()) if reported.size else np.nan
                res.achieved_percent[c, k] = 100.0 * observed / total if total else 0.0
                res.instructed[c, k] = float(sim.instructed[c][played].mean()) if total else 0.0
                res.baseline[c, k] = float(sim.baseline[c].mean())
                res.reward[c, k] = float(sim.returns[c])
        for c in np.flatnonzero(~missed).tolist():
            summary = SessionSummary(float(res.mean_pe[c, k]), float(res.achieved_percent[c, k]))
            step = next_stage(spec, int(stage[c]), int(streak[c]), summary, len(models))
            stage[c], streak[c] = step.stage, step.streak
            res.event[c, k] = step.event
            last_day[c] = day
            last_pe[c] = summary.mean_pe
    return res

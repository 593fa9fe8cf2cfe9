"""The sessions a policy trained on a course learns from: the course's own, as simulated.

``train.course`` trains on the sessions the course really produces: the course is played
once with the heuristic policy at the training seed (``physio course``'s simulation, the
course's own number of simulated patients), and every attended session, whatever its
stage, becomes one row of a table of contexts (pattern, capacity scale, the previous
session's mean heard PE; none for the first session): the days the patient really has
in the course, played on the training plan. Q-learning draws each training episode's row
uniformly from its STREAM_TRAIN stream (``kernels.session_template.q_learning``), so the
same config and seed give the same table and the same Q-table.
"""

from __future__ import annotations

import numpy as np

from ..compile.training import TrainingProblem
from ..errors import PhysioError
from ..kernels.buffers import Cells
from ..sim.course import course_models, play_course
from ..sim.kernel_inputs import cells
from .choice import AlgorithmChoice
from .policies import BuiltinPolicy

__all__ = ["course_contexts", "training_contexts"]


def training_contexts(
    name: str, problem: TrainingProblem, choice: AlgorithmChoice, seed: int
) -> Cells | None:
    """The course contexts ``name`` trains on (None without ``train.course``).

    Only tabular Q-learning draws course contexts (the PPO environment plays fresh single
    sessions), so a course with a learner that ``auto`` resolved to PPO is refused; the
    schema already refuses ``kind: ppo`` with a course.
    """
    if problem.course is None:
        return None
    if choice.kind != "q_learning":
        raise PhysioError(
            f"{name}: training on a course (train.course) needs tabular Q-learning, not "
            f"{choice.kind} ({choice.reason}); set algorithm.kind: q_learning"
        )
    return course_contexts(problem, seed)


def course_contexts(problem: TrainingProblem, seed: int) -> Cells:
    """The training contexts of ``problem``'s course (it must have one) at ``seed``."""
    course = problem.course
    if course is None:
        raise PhysioError("the policy config names no course to train on (train.course)")
    models = course_models(course, None, None)
    heuristic = [BuiltinPolicy("heuristic") for _ in models]
    played = play_course(course, models, heuristic, course.course.evaluate.courses, seed)
    rows = np.flatnonzero(played.attended.ravel())
    if rows.size == 0:
        raise PhysioError(
            f"every session of the course {course.course.name} is missed at seed {seed}: "
            "nothing to train on"
        )
    return cells(
        np.zeros(rows.size, dtype=np.int64),
        played.pattern.ravel()[rows],
        seed,
        0,
        None,
        played.capacity.ravel()[rows],
        played.carried_pe.ravel()[rows],
    )

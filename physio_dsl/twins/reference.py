"""A slow, obviously-correct pure-Python twin of the patient model, reward and session.

It reads the pydantic models directly (not the compiled arrays) and follows the paper's
equations line by line, with its own SplitMix64 in Python integers. Tests compare it with
the numba kernels on random inputs; ``physio bench`` times its equations, stepped as a
gymnasium environment (:mod:`physio_dsl.bench.twin_env`), against the kernels. Nothing here
imports numba.

This module is the twin's one entry point; the parts live by concept in
:mod:`.rng` (the random streams), :mod:`.expression` (reward expressions), :mod:`.model`
(the equations, state and perception) and :mod:`.session` (whole sessions).
The Q-learning twin is :mod:`.qlearning`.
"""

from __future__ import annotations

from .expression import eval_expression
from .model import (
    achieved_reps,
    baselines,
    instructed_reps,
    n_states,
    pe_asked,
    pe_score,
    perceive,
    reward_terms,
    set_outcome,
    state_code,
)
from .rng import SplitMix
from .session import run_session

__all__ = [
    "SplitMix",
    "instructed_reps",
    "achieved_reps",
    "pe_score",
    "reward_terms",
    "set_outcome",
    "eval_expression",
    "baselines",
    "state_code",
    "n_states",
    "pe_asked",
    "perceive",
    "run_session",
]

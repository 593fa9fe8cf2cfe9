"""The gymnasium environment over the compiled patient model; importing registers it.

``gymnasium.make("physio_dsl/PhysioSession-v0")`` then gives the paper's setup (plan
``plans/paper_uniform_10.yaml``, its cohort, the paper's state, actions and Eq. 2 reward).

The environment is built from a training problem (a policy config resolved against a plan
and cohort by :mod:`physio_dsl.loader.training`, compiled by
:mod:`physio_dsl.compile.training`) and shows a state code to an agent as
:mod:`.observation` says.
"""

from __future__ import annotations

import gymnasium

from .session_env import PhysioSessionEnv, observation_kind_for
from .vector import make_vec_env

__all__ = ["ENV_ID", "PhysioSessionEnv", "make_vec_env", "observation_kind_for"]

ENV_ID = "physio_dsl/PhysioSession-v0"

if ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point="physio_dsl.env.session_env:PhysioSessionEnv")

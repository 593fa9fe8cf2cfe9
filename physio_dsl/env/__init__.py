"""The gymnasium environment over the compiled patient model; importing registers it.

``gymnasium.make("physio_dsl/PhysioSession-v0")`` then gives the paper's setup (plan
``plans/paper_uniform_10.yaml``, its cohort, the paper's state, actions and Eq. 2 reward).

What the environment is built from lives here too, below the agents that learn in it:
the training problem (:mod:`.problem`, a policy config resolved against a plan and cohort,
compiled) and how a state code is shown to an agent (:mod:`.observation`). Where the
shipped content is: :mod:`physio_dsl.loader.shipped`, shared with the patient library.
"""

from __future__ import annotations

import gymnasium

from .session_env import PhysioSessionEnv, observation_kind_for
from .vector import make_vec_env

__all__ = ["ENV_ID", "PhysioSessionEnv", "make_vec_env", "observation_kind_for"]

ENV_ID = "physio_dsl/PhysioSession-v0"

if ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point="physio_dsl.env.session_env:PhysioSessionEnv")

"""The observation encodings agents train and load with: the environment's own.

They are defined in :mod:`physio_dsl.env.observation`, below the agents, so the environment
does not import the agents; agents' modules import them from here or from there.
"""

from __future__ import annotations

from ..env.observation import OBSERVATION_KINDS, ObservationEncoder, ObservationKind

__all__ = ["OBSERVATION_KINDS", "ObservationEncoder", "ObservationKind"]

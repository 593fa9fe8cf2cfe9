"""A PPO network's action in every state code, stored beside it: evaluation without torch.

A trained network is frozen and acts on the state code alone, so its most probable action
in each of the model's state codes is a table (648 rows for the paper's state, from one
forward pass). The table is kept in the policy folder as ``ppo_actions.json`` with the
SHA-256 of the network file it was computed from, the observation kind and the spec it
encodes, and the SHA-256 of the actions themselves; a table that does not match its
network or its own checksum, or that cannot be read, is refused (the loader says so and
computes it again from the network), never used.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from ..atomic import write_text_atomic
from ..compile import CompiledModel
from ..compile.arrays import HypothesisArrays
from ..sim.session import SessionCore
from .base import Policy
from .fingerprint import canonical_json

__all__ = [
    "ACTIONS_FILE",
    "TABLE_STATES",
    "StateCodeActions",
    "TabulatedNetwork",
    "table_key",
    "read_action_table",
    "write_action_table",
]

ACTIONS_FILE = "ppo_actions.json"
_FORMAT = "physio-ppo-actions/1"
# A trained network's actions are tabulated over every state code up to this many states
# (one forward pass of at most this many rows); a larger state space is run set by set.
TABLE_STATES = 1 << 16


def table_key(network_file: Path, observation: str, spec: dict[str, Any]) -> dict[str, Any]:
    """What a stored table must have been computed from: the network file's SHA-256, the
    observation kind and the spec (state encoding and action grid) it encodes."""
    return {
        "network_sha256": hashlib.sha256(network_file.read_bytes()).hexdigest(),
        "observation": observation,
        "spec_sha256": hashlib.sha256(canonical_json(spec).encode()).hexdigest(),
    }


def write_action_table(path: Path, key: dict[str, Any], actions: np.ndarray) -> None:
    """Write the table ``actions`` [n_states] of the network ``key`` describes to ``path``."""
    values = [int(a) for a in np.asarray(actions)]
    data = {"format": _FORMAT, **key, "actions": values, "actions_sha256": _digest(values)}
    write_text_atomic(path, json.dumps(data, separators=(",", ":")) + "\n")


def read_action_table(
    path: Path, key: dict[str, Any], n_states: int, n_actions: int
) -> np.ndarray | str:
    """The stored table at ``path`` (int64 [n_states], each in 0..n_actions-1) when it was
    computed from the network ``key`` describes; otherwise why not, in words."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        return f"unreadable ({type(exc).__name__}: {exc})"
    if not isinstance(data, dict) or data.get("format") != _FORMAT:
        return f"not a table of format {_FORMAT}"
    for field, expected in key.items():
        if data.get(field) != expected:
            return f"stale: its {field} is not this network's"
    values = data.get("actions")
    if data.get("actions_sha256") != _digest(values):
        return "corrupt: its actions do not match their checksum"
    actions = np.asarray(values)
    if (
        actions.ndim != 1
        or actions.dtype.kind not in "iu"
        or actions.shape[0] != n_states
        or (actions.size and (actions.min() < 0 or actions.max() >= n_actions))
    ):
        return f"corrupt: expected {n_states} action indices in 0..{n_actions - 1}"
    return actions.astype(np.int64)


def _digest(values: Any) -> str:
    """The SHA-256 of a JSON value as compact JSON (any value a file may hold)."""
    return hashlib.sha256(json.dumps(values, separators=(",", ":")).encode()).hexdigest()


class StateCodeActions:
    """What a policy that acts on the state code alone provides around its
    ``act_states(states) -> actions`` (state codes [N] to action indices [N]): the kernels
    play it set by set in batch through that; a stepped session asks it too."""

    kernel_name: str | None = None
    q_table: np.ndarray | None = None

    def act_states(self, states: np.ndarray) -> np.ndarray:
        """The action index in each of the state codes ``states`` [N]."""
        raise NotImplementedError

    def kernel_inputs(
        self, model: CompiledModel
    ) -> tuple[np.ndarray | None, HypothesisArrays | None]:
        """Nothing: the kernels do not run a network (they play it set by set in batch,
        through :meth:`act_states`)."""
        return None, None

    def act(self, core: SessionCore) -> int:
        """The most probable action in the current state."""
        return int(self.act_batch([core])[0])

    def act_batch(self, cores: list[SessionCore]) -> np.ndarray:
        """Actions for many stepped sessions, asked in one call."""
        return self.act_states(np.array([c.state() for c in cores], dtype=np.int64))


class TabulatedNetwork(StateCodeActions):
    """A trained PPO network played from its stored action table.

    The network is loaded (torch) only to show its action probabilities
    (:meth:`action_values`), through ``load_network``.
    """

    def __init__(self, name: str, table: np.ndarray, load_network: Callable[[], Policy]) -> None:
        self.name = name
        self.table = table
        self._load_network = load_network
        self._network: Policy | None = None

    def act_states(self, states: np.ndarray) -> np.ndarray:
        """The network's most probable action in each of the state codes ``states`` [N]."""
        return self.table[np.asarray(states, dtype=np.int64).reshape(-1)]  # type: ignore[no-any-return]

    def action_values(self, core: SessionCore) -> np.ndarray | None:
        """The network's action probabilities in the current state (loads the network)."""
        if self._network is None:
            self._network = self._load_network()
        return self._network.action_values(core)

"""Trained policy folders: written atomically, loaded with every mismatch refused in words.

A folder holds ``meta.json`` (what, how and on what it was trained), ``config.resolved.yaml``
(the config with every default and override filled in) and the policy itself:
``q_table.npz`` for tabular Q-learning (the table, and how often training visited each
state: ``state_visits``, absent from tables saved before it was recorded), ``ppo_model.zip``
(SB3) for PPO, with ``ppo_actions.json``: the network's action in every state code, which
evaluation reads without loading torch (:mod:`.action_table`).
"""

from __future__ import annotations

import json
import zipfile
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from ..atomic import write_folder_atomic
from ..compile import CompiledModel
from ..errors import PhysioError, note
from ..schema.policy import ActionSpec, StateSpec
from .action_table import (
    ACTIONS_FILE,
    TABLE_STATES,
    TabulatedNetwork,
    read_action_table,
    table_key,
    write_action_table,
)
from .base import Policy
from .fingerprint import spec_differences, spec_fingerprint
from .tabular import TablePolicy, visited_states

__all__ = [
    "FORMAT",
    "META_FILE",
    "CONFIG_FILE",
    "Q_TABLE_FILE",
    "PPO_FILE",
    "write_artifact",
    "trained_on",
    "read_meta",
    "artifact_specs",
    "load_policy",
]

FORMAT = "physio-policy/1"
META_FILE = "meta.json"
CONFIG_FILE = "config.resolved.yaml"
Q_TABLE_FILE = "q_table.npz"
PPO_FILE = "ppo_model.zip"
_POLICY_FILES = {"q_learning": Q_TABLE_FILE, "ppo": PPO_FILE}
_REQUIRED_META: dict[str, type | tuple[type, ...]] = {
    "format": str,
    "name": str,
    "algorithm": str,
    "policy_file": str,
    "spec": dict,
    "state": dict,
    "actions": dict,
    "config_hash": str,
}


def trained_on(model: CompiledModel, state: StateSpec, actions: ActionSpec) -> dict[str, Any]:
    """The part of ``meta.json`` that says what a table was trained on: the cohort, its
    patterns and noise, and the state and actions (declared, and as compiled)."""
    return {
        "patients": list(model.patient_ids),
        "patterns": list(model.pattern_ids),
        "noise_sd": [float(x) for x in model.cohort.noise_sd],
        "spec": spec_fingerprint(model),
        "state": state.model_dump(mode="json"),
        "actions": actions.model_dump(mode="json"),
    }


def write_artifact(
    out_dir: Path,
    meta: dict[str, Any],
    config_text: str,
    q_table: np.ndarray | None = None,
    ppo_agent: Any = None,
    state_visits: np.ndarray | None = None,
    ppo_actions: np.ndarray | None = None,
) -> Path:
    """Write a policy folder atomically: into a temporary sibling, then renamed into place.

    ``ppo_actions``: the PPO network's action in every state code, kept beside it with the
    saved network's hash (``meta`` gives its observation kind and spec).

    A reader never sees a half-written folder, and a failed write leaves any previous
    policy of the same name untouched.
    """

    def fill(tmp: Path) -> None:
        if q_table is not None:
            q = np.ascontiguousarray(q_table, np.float64)
            if state_visits is None:
                np.savez(tmp / Q_TABLE_FILE, q_table=q)
            else:
                visits = np.ascontiguousarray(state_visits, np.int64)
                np.savez(tmp / Q_TABLE_FILE, q_table=q, state_visits=visits)
        if ppo_agent is not None:
            ppo_agent.save(tmp / PPO_FILE)
            if ppo_actions is not None:
                key = table_key(tmp / PPO_FILE, meta["observation"], meta["spec"])
                write_action_table(tmp / ACTIONS_FILE, key, ppo_actions)
        (tmp / CONFIG_FILE).write_text(config_text, encoding="utf-8")
        (tmp / META_FILE).write_text(
            json.dumps(meta, indent=2, allow_nan=False) + "\n", encoding="utf-8"
        )

    return write_folder_atomic(out_dir, fill)


def read_meta(path: Path | str) -> dict[str, Any]:
    """The folder's ``meta.json``, checked for the fields a loader relies on."""
    folder = Path(path)
    if not folder.is_dir():
        raise PhysioError(f"'{folder}' is not a policy folder (expected a directory)")
    meta_path = folder / META_FILE
    if not meta_path.is_file():
        raise PhysioError(f"'{folder}' is not a trained policy: {META_FILE} is missing")
    try:
        meta = json.loads(meta_path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise PhysioError(f"{meta_path}: not valid JSON ({exc})") from None
    if not isinstance(meta, dict):
        raise PhysioError(f"{meta_path}: expected a JSON object")
    for key, kind in _REQUIRED_META.items():
        if not isinstance(meta.get(key), kind):
            raise PhysioError(f"{meta_path}: missing or malformed field '{key}'")
    if meta["format"] != FORMAT:
        raise PhysioError(
            f"{meta_path}: unsupported artifact format '{meta['format']}' (expected {FORMAT})"
        )
    if meta["algorithm"] not in _POLICY_FILES:
        raise PhysioError(f"{meta_path}: unknown algorithm '{meta['algorithm']}'")
    if meta["policy_file"] != _POLICY_FILES[meta["algorithm"]]:
        raise PhysioError(f"{meta_path}: unexpected policy file '{meta['policy_file']}'")
    return meta


def artifact_specs(path: Path | str) -> tuple[StateSpec, ActionSpec]:
    """The state and action spec a trained policy was trained with."""
    meta = read_meta(path)
    try:
        return StateSpec.model_validate(meta["state"]), ActionSpec.model_validate(meta["actions"])
    except ValueError as exc:
        raise PhysioError(
            f"{Path(path) / META_FILE}: malformed state/action spec ({exc})"
        ) from None


def _load_q_table(folder: Path, meta: dict[str, Any]) -> tuple[np.ndarray, np.ndarray | None]:
    """The Q-table and its per-state visit counts (None when the file has none)."""
    file = folder / Q_TABLE_FILE
    if not file.is_file():
        raise PhysioError(f"{file}: missing (the Q-table of this tabular policy)")
    try:
        with np.load(file, allow_pickle=False) as data:
            if "q_table" not in data.files:
                raise PhysioError(f"{file}: no 'q_table' array inside")
            q = np.array(data["q_table"])
            visits = np.array(data["state_visits"]) if "state_visits" in data.files else None
    except PhysioError:
        raise
    except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile) as exc:
        raise PhysioError(f"{file}: corrupt or truncated ({type(exc).__name__}: {exc})") from None
    spec = meta["spec"]
    expected = (spec.get("n_states"), len(spec.get("actions", [])))
    if q.dtype != np.float64 or q.shape != expected:
        raise PhysioError(
            f"{file}: expected a float64 Q-table of shape {expected}, got {q.dtype} {q.shape}"
        )
    if not np.all(np.isfinite(q)):
        raise PhysioError(f"{file}: the Q-table has non-finite values")
    if visits is not None and (
        visits.dtype != np.int64 or visits.shape != (q.shape[0],) or (visits < 0).any()
    ):
        raise PhysioError(
            f"{file}: expected state_visits as {q.shape[0]} counts >= 0 (int64), got "
            f"{visits.dtype} {visits.shape}"
        )
    return q, visits


def _load_ppo(folder: Path, meta: dict[str, Any], model: CompiledModel) -> Policy:
    """The folder's PPO policy: played from its stored action table when that table was
    computed from this network, else the network itself (its table computed and stored)."""
    from ..env.observation import OBSERVATION_KINDS

    file = folder / PPO_FILE
    if not file.is_file():
        raise PhysioError(f"{file}: missing (the network of this PPO policy)")
    observation = meta.get("observation")
    if observation not in OBSERVATION_KINDS:
        raise PhysioError(f"{folder / META_FILE}: missing or unknown 'observation'")
    n_states = int(model.state.n_states)
    if n_states > TABLE_STATES:
        return _load_network(folder, meta, model)
    key = table_key(file, str(observation), meta["spec"])
    table_file = folder / ACTIONS_FILE
    if table_file.is_file():
        stored = read_action_table(table_file, key, n_states, len(model.actions))
        if not isinstance(stored, str):
            return TabulatedNetwork(
                str(meta["name"]), stored, lambda: _load_network(folder, meta, model)
            )
        note(f"{table_file}: {stored}; computing it again from the network")
    network = _load_network(folder, meta, model)
    table = network.act_states(np.arange(n_states, dtype=np.int64))  # type: ignore[attr-defined]
    try:
        write_action_table(table_file, key, table)
    except PhysioError as exc:  # a read-only store: the network is used as it is
        note(f"{exc} (the network's action table is not kept)")
    return network


def _load_network(folder: Path, meta: dict[str, Any], model: CompiledModel) -> Policy:
    """The folder's PPO network through SB3 (imports torch)."""
    from .ppo import PPOPolicy

    file = folder / PPO_FILE
    try:
        from stable_baselines3 import PPO

        agent = PPO.load(file, device="cpu")
    except Exception as exc:  # SB3 raises many types for a damaged zip; none may escape
        raise PhysioError(
            f"{file}: cannot load the PPO model ({type(exc).__name__}: {exc})"
        ) from None
    policy = PPOPolicy(str(meta["name"]), agent, model, meta["observation"])
    if agent.observation_space != policy.encoder.space or agent.action_space.n != len(  # type: ignore[attr-defined]
        model.actions
    ):
        raise PhysioError(
            f"{file}: the network's spaces ({agent.observation_space}, {agent.action_space}) "
            f"do not fit this state and action set"
        )
    return policy


def load_policy(path: Path | str, model: CompiledModel) -> Policy:
    """Load a trained policy folder for ``model``; refuse a different state/action spec."""
    folder = Path(path)
    meta = read_meta(folder)
    diffs = spec_differences(meta["spec"], spec_fingerprint(model))
    if diffs:
        raise PhysioError(
            f"policy '{meta['name']}' ({folder}) was trained with a different state/action "
            "spec than this model: " + "; ".join(diffs)
        )
    if meta["algorithm"] == "q_learning":
        q, visits = _load_q_table(folder, meta)
        return TablePolicy(str(meta["name"]), q, visited_states(q, visits))
    return _load_ppo(folder, meta, model)


def resolved_config_text(config: dict[str, Any], header: str) -> str:
    """The resolved config as YAML with a comment header."""
    lines = "".join(f"# {line}\n" if line else "#\n" for line in header.splitlines())
    return lines + yaml.safe_dump(config, sort_keys=False, allow_unicode=True)

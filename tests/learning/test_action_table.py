"""A stored PPO action table is used only when it was computed from the network beside it."""

from __future__ import annotations

import json

import numpy as np
import pytest

from physio_dsl.agents.action_table import read_action_table, table_key, write_action_table

SPEC = {"features": ["set"], "cardinalities": [4], "n_states": 4, "actions": [-0.1, 0.0, 0.1]}


@pytest.fixture
def stored(tmp_path):
    network = tmp_path / "ppo_model.zip"
    network.write_bytes(b"the weights")
    key = table_key(network, "one_hot", SPEC)
    write_action_table(tmp_path / "ppo_actions.json", key, np.array([2, 0, 1, 1]))
    return network, tmp_path / "ppo_actions.json"


def test_a_table_of_this_network_is_read_back(stored) -> None:
    network, table = stored
    got = read_action_table(table, table_key(network, "one_hot", SPEC), 4, 3)
    assert isinstance(got, np.ndarray) and got.dtype == np.int64
    assert got.tolist() == [2, 0, 1, 1]


def test_another_network_observation_or_spec_makes_it_stale(stored) -> None:
    network, table = stored
    network.write_bytes(b"the weights, trained again")
    assert read_action_table(table, table_key(network, "one_hot", SPEC), 4, 3) == (
        "stale: its network_sha256 is not this network's"
    )
    network.write_bytes(b"the weights")
    assert "stale: its observation" in str(
        read_action_table(table, table_key(network, "scaled", SPEC), 4, 3)
    )
    wider = {**SPEC, "actions": [-0.2, 0.0, 0.2]}
    assert "stale: its spec_sha256" in str(
        read_action_table(table, table_key(network, "one_hot", wider), 4, 3)
    )


def _edited(table, change) -> None:
    data = json.loads(table.read_text())
    change(data)
    table.write_text(json.dumps(data))


def _with_checksum(data, actions) -> None:
    """The actions replaced and their checksum made to match (a table written wrongly)."""
    import hashlib

    data["actions"] = actions
    text = json.dumps(actions, separators=(",", ":"))
    data["actions_sha256"] = hashlib.sha256(text.encode()).hexdigest()


@pytest.mark.parametrize(
    ("change", "reason"),
    [
        (lambda d: d["actions"].__setitem__(0, 1), "do not match their checksum"),
        (lambda d: d.pop("format"), "not a table of format"),
        (lambda d: _with_checksum(d, [2, 0, 1]), "expected 4 action indices in 0..2"),
        (lambda d: _with_checksum(d, [2, 0, 1, 3]), "expected 4 action indices in 0..2"),
        (lambda d: _with_checksum(d, [2, 0, -1, 1]), "expected 4 action indices in 0..2"),
        (lambda d: _with_checksum(d, [2.0, 0.0, 1.0, 1.0]), "expected 4 action indices"),
        (lambda d: _with_checksum(d, [True, False, True, True]), "expected 4 action indices"),
    ],
)
def test_a_corrupt_table_is_refused_in_words(stored, change, reason) -> None:
    network, table = stored
    _edited(table, change)
    got = read_action_table(table, table_key(network, "one_hot", SPEC), 4, 3)
    assert isinstance(got, str) and reason in got


def test_an_unreadable_table_is_refused_in_words(stored) -> None:
    network, table = stored
    table.write_bytes(b"\xff\xfe not json")
    got = read_action_table(table, table_key(network, "one_hot", SPEC), 4, 3)
    assert isinstance(got, str) and got.startswith("unreadable")

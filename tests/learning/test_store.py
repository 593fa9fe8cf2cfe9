"""The policy store: physio train, run, eval and the picker share one folder of
``<name>-<config hash>`` policies; the name of a stored policy finds its newest folder."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from physio_dsl.agents import store
from physio_dsl.agents.policies import policy_specs, resolve_policy
from physio_dsl.cli import main
from physio_dsl.errors import PhysioError
from physio_dsl.report.learned import cached_or_trained

from .conftest import DATA


def test_the_store_folder_and_its_overrides(monkeypatch, tmp_path):
    monkeypatch.delenv(store.ENV_VAR, raising=False)
    assert store.policy_root() == Path("policies") / "trained"
    monkeypatch.setenv(store.ENV_VAR, str(tmp_path))
    assert store.policy_root() == tmp_path
    assert store.policy_root(tmp_path / "given") == tmp_path / "given"
    assert store.folder_name("paper_q", "0123456789abcdef") == "paper_q-0123456789ab"
    with pytest.raises(PhysioError, match="at least 12 digits"):
        store.folder_name("paper_q", "abc")


def test_train_writes_into_the_store_and_eval_finds_it_by_name(
    policy_store, tmp_path, capsys, tiny
) -> None:
    config = DATA / "tiny_q.yaml"
    assert main(["train", str(config), "--steps", "2000", "--seed", "2", "--json"]) == 0
    meta = json.loads(capsys.readouterr().out)
    folder = policy_store / f"tiny_q-{meta['config_hash'][:12]}"
    assert (folder / "meta.json").is_file() and (folder / "q_table.npz").is_file()
    assert store.locate("tiny_q") == folder
    # physio run reuses what physio train stored (same config, steps and seed: same hash)
    assert main(["train", str(config), "--json"]) == 0
    default = json.loads(capsys.readouterr().out)
    learned = cached_or_trained(config, DATA / "tiny_plan.yaml", log=lambda _: None)
    assert not learned.trained_now
    assert learned.artifact == policy_store / f"tiny_q-{default['config_hash'][:12]}"
    # the name means the newest folder of that name
    assert store.locate("tiny_q") == learned.artifact
    code = main(["eval", str(DATA / "tiny_plan.yaml"), "--policy", "tiny_q", "--json"])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    assert json.loads(captured.out)["policy"] == "tiny_q"
    assert policy_specs("tiny_q") == policy_specs(learned.artifact)
    assert resolve_policy("tiny_q", tiny.model).name == "tiny_q"


def test_run_trains_into_the_store_given(tmp_path) -> None:
    given = tmp_path / "store"
    learned = cached_or_trained(
        DATA / "tiny_q.yaml", DATA / "tiny_plan.yaml", given, log=lambda _: None
    )
    assert learned.trained_now
    assert learned.artifact == given / store.folder_name("tiny_q", learned.config_hash)
    again = cached_or_trained(
        DATA / "tiny_q.yaml", DATA / "tiny_plan.yaml", given, log=lambda _: None
    )
    assert not again.trained_now and again.artifact == learned.artifact


def test_the_newest_folder_of_a_name_wins_and_broken_ones_are_skipped(tmp_path) -> None:
    older = tmp_path / "tiny_q-aaaaaaaaaaaa"
    cached_or_trained(DATA / "tiny_q.yaml", DATA / "tiny_plan.yaml", tmp_path, log=lambda _: None)
    (trained,) = [p for p in tmp_path.iterdir() if p.name.startswith("tiny_q-")]
    shutil.copytree(trained, older)
    meta = json.loads((older / "meta.json").read_text())
    meta["created"] = "2000-01-01T00:00:00+00:00"
    (older / "meta.json").write_text(json.dumps(meta))
    shutil.copytree(older, tmp_path / "tiny_q")  # a folder named as before the store
    shutil.copytree(trained, tmp_path / "tiny_q-broken")
    (tmp_path / "tiny_q-broken" / "meta.json").write_text("{")
    assert store.find_trained("tiny_q", [tmp_path]) == trained
    assert store.find_trained("nobody", [tmp_path]) is None
    shutil.rmtree(trained)
    assert store.find_trained("tiny_q", [tmp_path]) in (older, tmp_path / "tiny_q")


def test_an_unknown_name_says_where_it_looked(tiny) -> None:
    with pytest.raises(PhysioError, match="nor a trained policy in"):
        resolve_policy("never_trained", tiny.model)
    assert policy_specs("never_trained") == (None, None)

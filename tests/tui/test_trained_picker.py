"""The policy picker lists trained policies that fit the plan, and skips broken folders."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from conftest import ROOT, screen_text
from textual.widgets import OptionList

from physio_dsl.agents.training import train_policy
from physio_dsl.loader import load_plan
from physio_dsl.walkthrough.runner import SessionRunner, trained_policies
from tui import make_app
from tui.screens import PickerScreen, policy_options

TINY = ROOT / "tests" / "data" / "valid" / "tiny_q.yaml"


def _plan_copy(folder: Path, sets_per_block: int = 3) -> Path:
    """The paper plan written to ``folder`` (cohort and policies still found)."""
    text = (ROOT / "plans" / "paper_uniform_10.yaml").read_text(encoding="utf-8")
    text = text.replace("../", f"{ROOT}/").replace(
        "sets_per_block: 3", f"sets_per_block: {sets_per_block}"
    )
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "plan.yaml"
    path.write_text(text, encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def root(tmp_path_factory) -> Path:
    """A working folder whose policy store (policies/trained) holds a tiny trained policy
    and every kind of broken folder, and a second store (other_store) with a renamed copy."""
    base = tmp_path_factory.mktemp("work")
    trained = base / "policies" / "trained"
    tiny = trained / "tiny_q"
    train_policy(TINY, steps=3000, out=tiny, progress=False, log=lambda _: None)
    copy = base / "other_store" / "tiny_copy"
    shutil.copytree(tiny, copy)
    meta = json.loads((copy / "meta.json").read_text())
    meta["name"] = "tiny_copy"
    (copy / "meta.json").write_text(json.dumps(meta))
    # broken: bad JSON, no meta.json, a missing field, a malformed state spec,
    # another action grid, no Q-table, a half-written (hidden) folder and a plain file
    for name in ("bad_json", "no_meta", "no_field", "bad_state", "other_actions", "no_table"):
        shutil.copytree(tiny, trained / name)
    (trained / "bad_json" / "meta.json").write_text("{not json")
    (trained / "no_meta" / "meta.json").unlink()
    _edit(trained / "no_field", lambda m: m.pop("spec"))
    _edit(trained / "bad_state", lambda m: m.update(state={"features": [{"kind": "nope"}]}))
    _edit(trained / "other_actions", lambda m: m["spec"].update(actions=[-0.1, 0.0, 0.1]))
    (trained / "no_table" / "q_table.npz").unlink()
    shutil.copytree(tiny, trained / ".tiny_q.tmp-123")
    (trained / "README").write_text("not a policy")
    return base


def _edit(folder: Path, change) -> None:  # type: ignore[no-untyped-def]
    meta = json.loads((folder / "meta.json").read_text())
    change(meta)
    (folder / "meta.json").write_text(json.dumps(meta))


def _stores(root: Path) -> list[Path]:
    return [root / "policies" / "trained", root / "other_store"]


def test_lists_fitting_policies_and_skips_broken_ones(root, plan):
    found = trained_policies(load_plan(plan), _stores(root))
    assert [(t.name, t.algorithm, t.algorithm_label) for t in found] == [
        ("tiny_q", "q_learning", "Q-learning"),
        ("tiny_copy", "q_learning", "Q-learning"),
    ]
    assert found[0].path.resolve() == (root / "policies" / "trained" / "tiny_q").resolve()
    # the same folder reached twice is listed once
    assert len(trained_policies(load_plan(plan), _stores(root) * 2)) == 2


def test_a_policy_for_another_session_shape_is_not_listed(root, tmp_path):
    other = load_plan(_plan_copy(tmp_path, sets_per_block=4))  # 24 sets: another set feature
    assert other.plan.n_sets == 24
    assert trained_policies(other, _stores(root)) == ()


def test_default_roots_are_the_policy_store_and_the_plans_project(root, tmp_path, monkeypatch):
    plan = _plan_copy(tmp_path / "proj" / "plans")
    shutil.copytree(root / "policies", tmp_path / "proj" / "policies")
    monkeypatch.chdir(root)
    monkeypatch.delenv("PHYSIO_POLICY_DIR")
    found = trained_policies(load_plan(plan))
    # the store (policies/trained of the working folder), then the plan's project's store
    assert [t.name for t in found] == ["tiny_q", "tiny_q"]
    # inside the working folder a policy is shown relative to it
    assert str(found[0].path) == "policies/trained/tiny_q"
    assert found[1].path == (tmp_path / "proj" / "policies" / "trained" / "tiny_q").resolve()
    # PHYSIO_POLICY_DIR moves the store
    monkeypatch.setenv("PHYSIO_POLICY_DIR", str(root / "other_store"))
    assert [t.name for t in trained_policies(load_plan(plan))] == ["tiny_copy", "tiny_q"]


def test_the_runner_plays_a_listed_policy(root, plan):
    t = trained_policies(load_plan(plan), _stores(root))[0]
    r = SessionRunner.from_plan(plan, "low_performer", "struggling_day", str(t.path), 1)
    assert r.policy.name == "tiny_q" and r.agent.values_kind == "value"
    r.step()
    assert r.set_number == 2


def test_policy_options_keep_a_given_folder(root, plan):
    bundle = load_plan(plan)
    items, given = policy_options(bundle, None, _stores(root))
    assert [k for k, _, _ in items][:5] == ["fixed", "random", "heuristic", "oracle", "belief"]
    assert [label for _, label, _ in items][5:] == ["tiny_q", "tiny_copy"]
    assert items[5][2].startswith("trained Q-learning · ") and given is None
    # a listed folder given on the command line is preselected, not listed twice
    tiny = str(root / "policies" / "trained" / "tiny_q")
    items2, given2 = policy_options(bundle, tiny, _stores(root))
    assert items2 == items and given2 == items[5][0]
    # an unlisted one comes first
    items3, given3 = policy_options(bundle, "elsewhere/p", _stores(root))
    assert items3[0] == ("elsewhere/p", "elsewhere/p", "trained policy") and given3 == "elsewhere/p"


async def test_picker_shows_and_starts_a_trained_policy(root, plan, tmp_path):
    app = make_app(plan, animate=False, export_dir=tmp_path, policy_roots=_stores(root))
    async with app.run_test(size=(120, 40)) as pilot:
        assert isinstance(app.screen, PickerScreen)
        text = screen_text(app)
        assert "tiny_q" in text and "trained Q-learning" in text
        assert "bad_json" not in text and "other_actions" not in text
        await pilot.press("enter", "enter")
        await pilot.press(*["down"] * 5, "enter")  # built-ins first, then tiny_q
        await pilot.pause()
        r = app.runner
        assert r is not None and r.policy.name == "tiny_q"
        assert not app.screen.query(OptionList)
        assert "tiny_q" in screen_text(app)

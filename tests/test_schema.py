"""The schema: every field documented, shipped files valid, JSON Schemas in sync."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from pydantic import BaseModel

from physio_dsl.schema import DOCUMENT_KINDS, ExercisePlan, PatientProfile
from physio_dsl.schema.export import json_schemas, render_schema, schema_filename

ROOT = Path(__file__).resolve().parent.parent
SHIPPED = sorted(
    p for d in ("plans", "patients", "policies", "perception") for p in (ROOT / d).rglob("*.yaml")
)


def _models(model: type[BaseModel], seen: set[type]) -> None:
    if model in seen:
        return
    seen.add(model)
    for info in model.model_fields.values():
        for arg in _walk_types(info.annotation):
            if isinstance(arg, type) and issubclass(arg, BaseModel):
                _models(arg, seen)


def _walk_types(tp: object):
    yield tp
    for arg in getattr(tp, "__args__", ()) or ():
        yield from _walk_types(arg)
    for arg in getattr(tp, "__metadata__", ()) or ():
        yield from _walk_types(arg)


def test_every_field_of_every_model_has_a_description():
    seen: set[type] = set()
    for model in DOCUMENT_KINDS.values():
        _models(model, seen)
    assert len(seen) > 20
    missing = [
        f"{m.__name__}.{name}"
        for m in seen
        for name, info in m.model_fields.items()
        if not (info.description or "").strip()
    ]
    assert missing == []


@pytest.mark.parametrize("kind", list(DOCUMENT_KINDS))
def test_exported_schemas_match_the_models(kind):
    # Regenerate with: physio schema --out schemas
    path = ROOT / "schemas" / schema_filename(kind)
    assert path.read_text(encoding="utf-8") == render_schema(json_schemas()[kind])


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: str(p.relative_to(ROOT)))
def test_shipped_yaml_declares_its_schema_first(path):
    first = path.read_text(encoding="utf-8").splitlines()[0]
    assert first.startswith("# yaml-language-server: $schema=")
    target = (path.parent / first.split("$schema=", 1)[1].strip()).resolve()
    assert target.is_file(), target
    kind = json.loads(target.read_text())["$id"].removesuffix(".schema.json")
    assert f"\nkind: {kind}\n" in path.read_text(encoding="utf-8")


def test_goal_reps_forms_expand_to_one_number_per_set():
    common = {
        "kind": "plan",
        "name": "p",
        "ability": 2,
        "phases": ["assistive", "active"],
        "evaluate": {"patients": ["x"], "patterns": ["y"]},
    }
    assert ExercisePlan(**common, goal_reps=8).goal_per_set() == [8] * 18
    per_block = ExercisePlan(**common, goal_reps=[7, 7, 9, 7, 7, 7]).goal_per_set()
    assert per_block == [7] * 6 + [9] * 3 + [7] * 9
    by_exercise = ExercisePlan(
        **common, goal_reps={"abduction": 8, "flexion": 6, "rotation": 4}
    ).goal_per_set()
    assert by_exercise == ([8] * 3 + [6] * 3 + [4] * 3) * 2
    per_set = list(range(1, 19))
    assert ExercisePlan(**common, goal_reps=per_set).goal_per_set() == per_set


@pytest.mark.parametrize(
    ("feedback", "sets_per_block", "expected"),
    [
        ("after_block", 3, [False, False, True] * 6),
        ("after_block", 1, [True] * 6),
        ("after_set", 2, [True] * 12),
        ("never", 3, [False] * 18),
    ],
)
def test_the_feedback_schedule_says_after_which_sets_the_robot_asks(
    feedback, sets_per_block, expected
):
    from physio_dsl.compile import compile_session

    plan = ExercisePlan(
        kind="plan",
        name="p",
        ability=2,
        phases=["assistive", "active"],
        sets_per_block=sets_per_block,
        goal_reps=8,
        feedback=feedback,
        evaluate={"patients": ["x"], "patterns": ["y"]},
    )
    assert plan.asks_exertion() == expected
    # the compiled session (what the kernels run) asks after the same sets
    assert [bool(a) for a in compile_session(plan).ask_pe] == expected


def test_the_paper_tolerance_table_is_in_the_shipped_profiles():
    from physio_dsl.loader import load_document

    table = {"high": (1.3, 4.4), "average": (1.8, 5.5), "low": (2.4, 6.0)}  # paper Table I
    for tolerance, (under, over) in table.items():
        name = {"high": "high", "average": "average", "low": "low"}[tolerance]
        profile: PatientProfile = load_document(ROOT / "patients" / f"{name}_performer.yaml").model
        assert profile.tolerance == tolerance
        assert (profile.pe.under_1rep, profile.pe.over_1rep) == (under, over)
        assert profile.pe.optimal == 3.0 and profile.pe.saturation_reps == 5
        assert profile.noise_sd == 0.5


def test_the_document_header_is_declared_once() -> None:
    # kind first, then the identifier, title and description: every document kind with a
    # title and a description takes them from one of the two headers, none writes its own.
    from physio_dsl.schema import common

    headers = (common.RunDocument, common.LibraryDocument)
    seen: set[type] = set()
    for model in DOCUMENT_KINDS.values():
        _models(model, seen)
    assert list(common.RunDocument.model_fields) == ["kind", "name", "title", "description"]
    assert list(common.LibraryDocument.model_fields) == ["kind", "id", "title", "description"]
    for model in seen - set(headers):
        own = set(model.__dict__.get("__annotations__", {}))
        assert not {"title", "description"} <= own, f"{model.__name__} declares a header"
    for kind, model in DOCUMENT_KINDS.items():
        fields = list(model.model_fields)
        assert fields[0] == "kind", kind
        if {"title", "description"} <= set(fields):
            assert issubclass(model, headers), f"{kind}: a header of its own"
            assert fields[2:4] == ["title", "description"], kind

"""An unknown key anywhere in a document is named with the keys allowed there: those of the
model pydantic validated that mapping as, read here from the validated document itself."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import pytest
from pydantic import BaseModel

from physio_dsl.errors import InvalidDocument
from physio_dsl.loader.documents import validate_source
from physio_dsl.loader.yaml_source import SourceDoc, read_yaml
from physio_dsl.schema import DOCUMENT_KINDS

ROOT = Path(__file__).resolve().parents[1]
DOCUMENTS = sorted(
    p
    for folder in ("plans", "patients", "policies", "perception")
    for p in (ROOT / folder).rglob("*")
    if p.suffix in (".yaml", ".yml") and p.is_file() and "trained" not in p.parts
)
UNKNOWN = "zz_not_a_field"


def _mappings(data: Any, loc: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    found = [loc] if isinstance(data, dict) else []
    items = (
        data.items()
        if isinstance(data, dict)
        else enumerate(data)
        if isinstance(data, list)
        else ()
    )
    for key, value in items:
        found += _mappings(value, (*loc, key))
    return found


def _instance_at(model: BaseModel, data: Any, loc: tuple[Any, ...]) -> Any:
    """The validated object at ``loc``: the reference for which model took each mapping."""
    node: Any = model
    for part in loc:
        if isinstance(node, BaseModel):
            names = {(i.alias or n): n for n, i in type(node).model_fields.items()}
            node = getattr(node, names.get(part, part))
        else:
            node = node[part]
    return node


@pytest.mark.parametrize("path", DOCUMENTS, ids=lambda p: str(p.relative_to(ROOT)))
def test_an_unknown_key_names_the_keys_of_the_model_that_took_its_mapping(path):
    doc = read_yaml(path)
    if doc.data.get("kind") not in DOCUMENT_KINDS:
        pytest.skip("not a document kind")
    valid = validate_source(doc)
    checked = 0
    for loc in _mappings(doc.data):
        target = _instance_at(valid, doc.data, loc)
        if not isinstance(target, BaseModel):
            continue  # a mapping of values (goals per exercise, ...), not a model's
        allowed = sorted((i.alias or n) for n, i in type(target).model_fields.items())
        data = copy.deepcopy(doc.data)
        node = data
        for part in loc:
            node = node[part]
        node[UNKNOWN] = 1
        broken = SourceDoc(doc.path, doc.display, data, doc.positions, doc.key_positions, b"")
        with pytest.raises(InvalidDocument) as caught:
            validate_source(broken)
        messages = [p.message for p in caught.value.problems]
        assert f"unknown field '{UNKNOWN}' (allowed: {', '.join(allowed)})" in messages, (
            loc,
            messages,
        )
        checked += 1
    assert checked > 0


def test_a_mistyped_key_is_told_the_closest_allowed_one(tmp_path):
    plan = (
        (ROOT / "plans" / "paper_uniform_10.yaml")
        .read_text()
        .replace("sets_per_block:", "sets_per_blok:", 1)
    )
    path = tmp_path / "plan.yaml"
    path.write_text(plan)
    with pytest.raises(InvalidDocument) as caught:
        validate_source(read_yaml(path))
    assert any(
        p.message.startswith(
            "unknown field 'sets_per_blok'; did you mean 'sets_per_block'? (allowed: "
        )
        for p in caught.value.problems
    )


def test_an_unknown_key_leaves_the_other_errors_of_its_mapping_as_they_were(tmp_path):
    # The explanation rebuilds the error list: a bound or a choice beside the unknown key
    # keeps the context its message is made from.
    text = (ROOT / "patients" / "average_performer.yaml").read_text()
    path = tmp_path / "patient.yaml"
    path.write_text(text.replace("noise_sd:", "zz_extra: 1\nnoise_sd: -5 #", 1))
    with pytest.raises(InvalidDocument) as caught:
        validate_source(read_yaml(path))
    messages = [p.message for p in caught.value.problems]
    assert any(m.startswith("unknown field 'zz_extra' (allowed: ") for m in messages), messages
    assert "must be at least 0.0, got -5" in messages, messages

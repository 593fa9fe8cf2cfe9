"""Each model's validator is built once: a model that several document kinds hold is built
before them (``schema.SHARED_MODELS``), and each kind's validator reuses it."""

from __future__ import annotations

import typing
from typing import Any

from pydantic import BaseModel

from physio_dsl.schema import DOCUMENT_KINDS, SHARED_MODELS


def _models_in(annotation: Any) -> set[type[BaseModel]]:
    """The model classes an annotation names, at any depth of unions, lists and mappings."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return {annotation}
    return {m for arg in typing.get_args(annotation) for m in _models_in(arg)}


def _held(model: type[BaseModel]) -> set[type[BaseModel]]:
    """Every model inside ``model``'s fields, a shared model counted but not entered (its
    validator, built first, is reused whole)."""
    found: set[type[BaseModel]] = set()
    todo = [model]
    while todo:
        current = todo.pop()
        for info in current.model_fields.values():
            for inner in _models_in(info.annotation) - found:
                found.add(inner)
                if inner not in SHARED_MODELS:
                    todo.append(inner)
    return found


def test_every_model_held_by_two_document_kinds_is_built_before_them():
    holders: dict[type[BaseModel], list[str]] = {}
    for kind, model in DOCUMENT_KINDS.items():
        for inner in _held(model) | {model}:
            holders.setdefault(inner, []).append(kind)
    shared = {m.__name__: kinds for m, kinds in holders.items() if len(kinds) > 1}
    assert sorted(shared) == sorted(m.__name__ for m in SHARED_MODELS), shared


def test_the_shared_models_are_built_when_the_schema_is_imported():
    for model in SHARED_MODELS:
        assert model.__pydantic_complete__, model.__name__

"""An unknown key named with the keys allowed where it was written.

pydantic's own message ("Extra inputs are not permitted") does not say what *is* allowed,
and clinicians mistype keys. The model that took a mapping is found from the error's
location by walking the document model's field types (through lists, mappings and unions:
a union's branch is named in the location by its tag, its class or its validator), so
the models themselves carry no validator for it: a wrap validator on every model, which
every validation ran, cost ``physio validate`` 1% of its start. Imported only when a
document has an error.
"""

import types
import typing
from collections.abc import Iterator, Mapping
from typing import Any, Literal, Union

from pydantic import BaseModel, ValidationError
from pydantic_core import InitErrorDetails, PydanticCustomError

from .common import closest_hint

__all__ = ["explain_unknown_fields", "field_names", "models_at"]

Loc = tuple[int | str, ...]
_SEQUENCES = (list, tuple, set, frozenset)


def field_names(model: type[BaseModel]) -> list[str]:
    """The keys a mapping validated as ``model`` may hold, sorted."""
    return sorted((info.alias or name) for name, info in model.model_fields.items())


def explain_unknown_fields(model: type[BaseModel], exc: ValidationError) -> ValidationError:
    """``exc`` (from validating data as ``model``) with each unknown key's error saying
    ``unknown field 'x'; did you mean 'y'? (allowed: ...)``; ``exc`` itself when it has none,
    or when the one model at a key's place cannot be told (pydantic's message then stands)."""
    errors = exc.errors()
    if not any(e["type"] == "extra_forbidden" for e in errors):
        return exc
    details: list[InitErrorDetails] = []
    for err in errors:
        kind, msg = err["type"], err["msg"]
        owners = models_at(model, tuple(err["loc"][:-1])) if kind == "extra_forbidden" else []
        if len(owners) == 1:
            key = str(err["loc"][-1])
            allowed = field_names(owners[0])
            msg = (
                f"unknown field '{key}'{closest_hint(key, allowed)} (allowed: {', '.join(allowed)})"
            )
            kind = "unknown_field"
        # Every other error as pydantic gave it, its context kept (the messages read it).
        context = None if kind == "unknown_field" else err.get("ctx")
        details.append(
            InitErrorDetails(
                type=PydanticCustomError(kind, msg, context),
                loc=err["loc"],
                input=err.get("input"),
            )
        )
    return ValidationError.from_exception_data(exc.title, details)


def models_at(model: type[BaseModel], loc: Loc) -> list[type[BaseModel]]:
    """The models that can have validated the mapping at ``loc`` (a pydantic error's
    location) of data validated as ``model``; one, unless the location is ambiguous."""
    here: list[Any] = [model]
    for part in loc:
        here = [found for annotation in here for found in _step(annotation, part)]
    models = [m for annotation in here for m in _members(annotation) if _is_model(m)]
    return list(dict.fromkeys(models))


def _step(annotation: Any, part: int | str) -> Iterator[Any]:
    """What the value at ``part`` inside a value of type ``annotation`` can be."""
    members = _members(annotation)
    if len(members) > 1 and isinstance(part, str):
        # In a union, a part that names branches is their label (the same mapping,
        # narrowed), even where it is also a field of another branch.
        named = [m for m in members if _is_model(m) and _names_branch(m, part)]
        if named:
            yield from named
            return
    for member in members:
        if _is_model(member):
            fields = {(info.alias or name): info for name, info in member.model_fields.items()}
            if part in fields:
                yield fields[part].annotation
            continue
        origin, args = typing.get_origin(member), typing.get_args(member)
        if origin in _SEQUENCES and isinstance(part, int) and args:
            yield (
                args[0]
                if origin is not tuple or args[-1] is Ellipsis
                else args[min(part, len(args) - 1)]
            )
        elif isinstance(origin, type) and issubclass(origin, Mapping) and len(args) == 2:
            yield args[1]


def _members(annotation: Any) -> list[Any]:
    """The types a value of ``annotation`` can have: unions and ``Annotated`` unwrapped."""
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        return _members(typing.get_args(annotation)[0])
    if origin is Union or origin is types.UnionType:
        return [m for arg in typing.get_args(annotation) for m in _members(arg)]
    return [annotation]


def _is_model(member: Any) -> bool:
    return isinstance(member, type) and issubclass(member, BaseModel)


def _names_branch(model: type[BaseModel], label: str) -> bool:
    """True when ``label`` names ``model`` as a union branch: its discriminator's value
    (``kind: q_learning``), its class name, or a validator's label ending in it."""
    if label == model.__name__ or label.endswith(f", {model.__name__}]"):
        return True
    for info in model.model_fields.values():
        if typing.get_origin(info.annotation) is Literal and label in typing.get_args(
            info.annotation
        ):
            return True
    return False

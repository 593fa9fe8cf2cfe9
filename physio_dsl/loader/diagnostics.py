"""Turn pydantic validation errors into ``FILE:LINE:COL: LOC: MESSAGE`` problems."""

from __future__ import annotations

import re
from typing import Any

from pydantic import ValidationError

from ..errors import Problem
from ..schema.common import MODES, TOLERANCES, closest_hint
from .yaml_source import Loc, SourceDoc, field_words

__all__ = ["problems_from_validation"]

_TYPE_NAMES = {
    "int_type": "a whole number",
    "int_parsing": "a whole number",
    "int_from_float": "a whole number",
    "float_type": "a number",
    "float_parsing": "a number",
    "string_type": "text",
    "list_type": "a list",
    "tuple_type": "a list",
    "dict_type": "a mapping",
    "model_type": "a mapping",
    "model_attributes_type": "a mapping",
    "bool_type": "true or false",
    "literal_error": None,
}

# Errors that only say "this union branch wanted a collection" (a scalar was written).
_COLLECTION_TYPES = frozenset(
    {"list_type", "tuple_type", "dict_type", "model_type", "model_attributes_type"}
)

# What the allowed keys of a ``dict[Literal[...], ...]`` are called, by their values.
_KEY_NOUNS = {MODES: "phase", TOLERANCES: "tolerance"}


def _data_path(data: Any, loc: tuple[Any, ...], *, missing: bool = False) -> tuple[Loc, bool]:
    """Follow ``loc`` through the data, skipping pydantic's union-branch markers.

    Returns the path of real keys and indexes, and whether a union branch was passed.
    Only a ``missing`` error names a key that is not in the data (the missing field); any
    other unknown part is a union branch tag such as ``constrained-int``.
    """
    path: list[str | int] = []
    node = data
    via_union = False
    for i, part in enumerate(loc):
        if (
            isinstance(node, dict)
            and part in node
            or isinstance(node, list)
            and isinstance(part, int)
            and 0 <= part < len(node)
        ):
            node = node[part]
            path.append(part)
        elif isinstance(node, dict) and part == node.get("kind"):
            via_union = True  # the tag of a discriminated union: not a real key
        elif missing and i == len(loc) - 1 and isinstance(node, dict) and "[" not in str(part):
            path.append(part)  # a missing field: point at its parent, name the field
        else:
            via_union = True  # a union branch tag such as "int", "list[...]", "constant"
    return tuple(path), via_union


def _message(err: dict[str, Any]) -> str:
    kind = err["type"]
    msg = str(err["msg"])
    if kind == "missing":
        return f"required field '{err['loc'][-1]}' is missing"
    if kind in ("value_error", "assertion_error"):
        for prefix in ("Value error, ", "Assertion failed, "):
            if msg.startswith(prefix):
                msg = msg[len(prefix) :]
    if kind in _TYPE_NAMES and _TYPE_NAMES[kind] is not None and "input" in err:
        shown = repr(err["input"])
        if len(shown) > 60:
            shown = shown[:57] + "..."
        return f"expected {_TYPE_NAMES[kind]}, got {shown}"
    ctx = err.get("ctx") or {}
    got = _short(err.get("input"))
    bounds = {
        "greater_than_equal": ("at least", "ge"),
        "greater_than": ("more than", "gt"),
        "less_than_equal": ("at most", "le"),
        "less_than": ("less than", "lt"),
    }
    if kind in bounds and bounds[kind][1] in ctx:
        word, key = bounds[kind]
        return f"must be {word} {ctx[key]}, got {got}"
    if kind == "literal_error" and "expected" in ctx:
        allowed = tuple(re.findall(r"'([^']*)'", str(ctx["expected"])))
        return (
            f"must be one of {ctx['expected']}, got {got}{did_you_mean(err.get('input'), allowed)}"
        )
    if kind == "too_short" and "min_length" in ctx:
        return f"needs at least {ctx['min_length']} item(s), got {ctx.get('actual_length', 0)}"
    if kind == "too_long" and "max_length" in ctx:
        return f"allows at most {ctx['max_length']} item(s), got {ctx.get('actual_length')}"
    if kind == "string_pattern_mismatch":
        return f"must be a lower-case identifier (letters, digits, _), got {got}"
    if kind == "union_tag_invalid":
        return msg.replace("Input tag", "kind").replace(" found using 'kind'", "")
    if kind == "union_tag_not_found":
        return "missing 'kind:' (it says which type of entry this is)"
    return msg[0].lower() + msg[1:] if msg[:1].isupper() and msg[1:2].islower() else msg


def problems_from_validation(exc: ValidationError, doc: SourceDoc) -> list[Problem]:
    """One problem per distinct error, positioned at the offending key or value."""
    raw = []
    for err in exc.errors():
        path, via_union = _data_path(doc.data, tuple(err["loc"]), missing=err["type"] == "missing")
        raw.append((path, via_union, err))
    problems: list[Problem] = []
    seen: set[tuple[Loc, str]] = set()
    for path, via_union, err in raw:
        if err["loc"][-1:] == ("[key]",) and path:
            # A mapping key that is not allowed: name it, at the key, under its mapping.
            problem = _key_problem(doc, path, dict(err))
            if (path[:-1], problem.message) not in seen:
                seen.add((path[:-1], problem.message))
                problems.append(problem)
            continue
        if via_union and err["type"] in _TYPE_NAMES:
            # A union branch that failed only because the value has another shape: drop it
            # when a branch of the right shape got further, else merge the expectations.
            deeper = any(
                p[: len(path)] == path and (len(p) > len(path) or e["type"] not in _TYPE_NAMES)
                for p, _, e in raw
                if e is not err
            )
            if deeper:
                continue
            branches = [
                e["type"]
                for p, u, e in raw
                if p == path and u and e["type"] in _TYPE_NAMES and _TYPE_NAMES[e["type"]]
            ]
            written = err.get("input")
            if (
                written is not None
                and not isinstance(written, dict | list)
                and any(b not in _COLLECTION_TYPES for b in branches)
            ):
                # A scalar was written: the list and mapping branches were not meant.
                if err["type"] in _COLLECTION_TYPES:
                    continue
                branches = [b for b in branches if b not in _COLLECTION_TYPES]
            expected = sorted({str(_TYPE_NAMES[b]) for b in branches})
            message = f"expected {' or '.join(expected)}, got {_short(err.get('input'))}"
        else:
            message = _message(dict(err))
        key = (path, message)
        if key in seen:
            continue
        seen.add(key)
        at_key = err["type"] in ("unknown_field", "extra_forbidden")
        problems.append(doc.problem(path, message, at_key=at_key))
    return problems


def _key_problem(doc: SourceDoc, path: Loc, err: dict[str, Any]) -> Problem:
    """A key of a mapping that is not allowed: positioned at the key, named by its mapping."""
    key = path[-1]
    parent = field_words(path[:-1])
    line, col = doc.position(path, at_key=True)
    ctx = err.get("ctx") or {}
    if err["type"] == "literal_error" and "expected" in ctx:
        allowed = tuple(re.findall(r"'([^']*)'", str(ctx["expected"])))
        noun = _KEY_NOUNS.get(allowed, "key")
        hint = did_you_mean(key, allowed)
        message = f"unknown {noun} {str(key)!r}{hint} (allowed: {', '.join(allowed)})"
    elif err["type"] == "unknown_exercise" and "allowed" in ctx:
        # A goal key that is not one of the plan's blocks (schema/plan.py).
        allowed = tuple(str(ctx["allowed"]).split(", "))
        hint = did_you_mean(key, allowed)
        message = f"unknown exercise {str(key)!r}{hint} (allowed: {', '.join(allowed)})"
    else:
        said = _message(err)
        message = f"each key {said}" if said.startswith("must ") else f"key {str(key)!r}: {said}"
    return Problem(doc.display, line, col, parent, message)


def did_you_mean(written: Any, allowed: tuple[str, ...]) -> str:
    """``; did you mean 'x'?`` for a misspelt or wrongly capitalised choice, else ``""``."""
    if not isinstance(written, str) or not allowed:
        return ""
    same = [a for a in allowed if a.lower() == written.strip().lower()]
    return closest_hint(written, allowed, likely=same)


def _short(value: Any) -> str:
    shown = repr(value)
    return shown if len(shown) <= 60 else shown[:57] + "..."

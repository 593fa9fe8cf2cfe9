"""Load a sweep: its base policy config, its plan, and a search space checked against both.

Every searched path must name a declared field of the base policy config, with defaults
filled in and the reward written out (so ``reward.terms[0].weight`` works for a config
that names a reward file or none). The ends of every range, and every choice, must give a
valid policy config. Problems point at the sweep file's line and column.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, NamedTuple

from pydantic import ValidationError

from ..errors import InvalidDocument, Problem
from ..schema import PolicyConfig
from ..schema.common import closest_hint
from ..schema.sweep import CategoricalParam, SearchParam, SweepSpec, parse_path
from .bundle import load_policy_config
from .documents import display_path, load_document
from .references import Resolver
from .yaml_source import SourceDoc

__all__ = ["SweepBundle", "load_sweep", "apply_overrides", "base_config_data", "PathError"]


class PathError(ValueError):
    """A field path that does not lead to a declared field."""


class SweepBundle(NamedTuple):
    """A validated sweep with its base config and plan resolved."""

    spec: SweepSpec
    base_path: Path
    plan_path: Path
    base_data: dict[str, Any]
    """The base policy config as data: defaults filled, reward inline, paths as written
    (relative to :attr:`base_dir`)."""
    source: SourceDoc

    @property
    def path(self) -> Path:
        """The file it was read from."""
        return self.source.path

    @property
    def base_dir(self) -> Path:
        """The folder the base config's relative paths are relative to."""
        return self.base_path.resolve().parent


def base_config_data(config: PolicyConfig, reward: Any) -> dict[str, Any]:
    """``config`` as JSON-ready data with every default filled and ``reward`` inline."""
    data: dict[str, Any] = config.model_dump(mode="json")
    data["reward"] = reward.model_dump(mode="json")
    return data


def _step(node: Any, part: str | int, done: tuple[str | int, ...]) -> Any:
    where = _join(done) or "the policy config"
    if isinstance(part, int):
        if not isinstance(node, list):
            raise PathError(f"{where} is not a list, so [{part}] names nothing")
        if not 0 <= part < len(node):
            raise PathError(f"{where} has {len(node)} item(s), so [{part}] names nothing")
        return node[part]
    if not isinstance(node, dict):
        kind = "a list (use [index])" if isinstance(node, list) else "a single value"
        raise PathError(f"{where} is {kind}, so '.{part}' names nothing")
    if part not in node:
        fields = sorted(k for k in node if k != "kind")
        hint = closest_hint(part, fields)
        owner = f"{where} ({node['kind']})" if "kind" in node and done else where
        raise PathError(f"'{part}' is not a field of {owner}{hint} (fields: {', '.join(fields)})")
    return node[part]


def _join(parts: tuple[str | int, ...]) -> str:
    out = ""
    for p in parts:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else p)
    return out


def field_value(data: dict[str, Any], path: str, whole: bool = False) -> Any:
    """The value at ``path`` in ``data``; :class:`PathError` when it is not a single field
    (with ``whole``, a list or mapping is a field too: it is replaced as a whole)."""
    parts = parse_path(path)
    node: Any = data
    for i, part in enumerate(parts):
        node = _step(node, part, parts[:i])
    if isinstance(node, dict | list) and not whole:
        shape = "a mapping" if isinstance(node, dict) else "a list"
        raise PathError(
            f"'{path}' is {shape}, not a single value; name one field inside it, or give "
            "whole lists or mappings as categorical choices"
        )
    if parts[-1] == "kind":
        raise PathError(f"'{path}' is a type tag; search the fields of a type instead")
    return node


def apply_overrides(data: dict[str, Any], overrides: dict[str, Any]) -> dict[str, Any]:
    """``data`` with the value at each dotted path replaced, ``data`` left as it was.

    Only the mappings and lists on each path are copied; the rest is shared with ``data``
    (checking a sweep validates two configs per searched field, and copying the whole
    config for each was most of that check's work), so deep-copy the result to edit it.
    """
    out = dict(data)
    for path, value in overrides.items():
        field_value(out, path, whole=True)  # raises when the path is not a field
        parts = parse_path(path)
        node: Any = out
        for part in parts[:-1]:
            child = node[part]
            node[part] = child = dict(child) if isinstance(child, dict) else list(child)
            node = child
        node[parts[-1]] = value
    return out


def _probe_values(param: SearchParam) -> list[Any]:
    if isinstance(param, CategoricalParam):
        return list(param.choices)
    return [param.low, param.high]


def _config_error(data: dict[str, Any]) -> str | None:
    try:
        PolicyConfig.model_validate(data)
    except ValidationError as exc:
        from ..schema.unknown_fields import explain_unknown_fields

        err = explain_unknown_fields(PolicyConfig, exc).errors()[0]
        where = _join(tuple(err["loc"]))
        msg = str(err["msg"]).removeprefix("Value error, ")
        return f"{where}: {msg}" if where else msg
    return None


def load_sweep(path: Path | str) -> SweepBundle:
    """Load a sweep, its base config and plan; raise with every problem found."""
    loaded = load_document(path, expected="sweep")
    spec: SweepSpec = loaded.model
    doc = loaded.source
    res = Resolver(doc)
    base_path = doc.path.parent / spec.base
    plan_path = res.plan_path(("plan",), spec.plan)
    base_data: dict[str, Any] | None = None
    if not base_path.is_file():
        res.problems.append(
            doc.problem(
                ("base",),
                f"policy config not found: '{spec.base}' (looked for {display_path(base_path)})",
            )
        )
    else:
        try:
            bundle = load_policy_config(base_path)
        except InvalidDocument as exc:
            res.problems.append(
                doc.problem(("base",), f"base policy config '{spec.base}' is invalid (see below)")
            )
            res.problems.extend(exc.problems)
        else:
            base_data = base_config_data(bundle.config, bundle.reward)
    if base_data is not None:
        for i, param in enumerate(spec.space):
            res.problems.extend(_check_param(doc, i, param, base_data, spec.base))
    res.raise_problems()
    assert plan_path is not None and base_data is not None
    return SweepBundle(spec, base_path, plan_path, base_data, source=doc)


def _check_param(
    doc: SourceDoc, i: int, param: SearchParam, base: dict[str, Any], base_ref: str
) -> list[Problem]:
    whole = isinstance(param, CategoricalParam) and param.structured
    try:
        current = field_value(base, param.path, whole=whole)
    except PathError as exc:
        return [
            doc.problem(
                ("space", i, "path"),
                f"unknown field path '{param.path}' in base config '{base_ref}': {exc}",
            )
        ]
    problems = []
    del current  # only its existence is checked; the type by validating the ends below
    for value in _probe_values(param):
        why = _config_error(apply_overrides(base, {param.path: value}))
        if why is not None:
            loc: tuple[str | int, ...] = ("space", i)
            problems.append(
                doc.problem(
                    loc,
                    f"{param.path} = {value!r} gives an invalid policy config ({why})",
                )
            )
    return problems

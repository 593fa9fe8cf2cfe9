"""Export the JSON Schemas editors and check-jsonschema use to validate YAML files."""

import json
from typing import Any

from . import DOCUMENT_KINDS

__all__ = ["json_schemas", "schema_filename", "render_schema"]

SCHEMA_DIALECT = "https://json-schema.org/draft/2020-12/schema"


def schema_filename(kind: str) -> str:
    """File name of a kind's schema, e.g. ``plan.schema.json``."""
    return f"{kind}.schema.json"


def json_schemas() -> dict[str, dict[str, Any]]:
    """The JSON Schema of every document kind, keyed by kind."""
    out: dict[str, dict[str, Any]] = {}
    for kind, model in DOCUMENT_KINDS.items():
        schema = model.model_json_schema(mode="validation")
        schema = {"$schema": SCHEMA_DIALECT, "$id": schema_filename(kind), **schema}
        out[kind] = schema
    return out


def render_schema(schema: dict[str, Any]) -> str:
    """Stable text form of a schema (sorted keys, two-space indent, final newline)."""
    return json.dumps(schema, indent=2, sort_keys=True, ensure_ascii=False) + "\n"

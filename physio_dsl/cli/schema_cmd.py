"""``physio schema``: write (or check) the JSON Schemas of every document kind."""

from __future__ import annotations

from pathlib import Path

from ..errors import PhysioError
from ..schema.export import json_schemas, render_schema, schema_filename
from .console import finish, say


def schema(out: Path, check: bool) -> None:
    """Write the JSON Schemas to ``out``, or with ``check`` exit 1 if they are stale."""
    stale = []
    for kind, body in json_schemas().items():
        target = out / schema_filename(kind)
        text = render_schema(body)
        if check:
            current = target.read_text(encoding="utf-8") if target.is_file() else None
            if current != text:
                stale.append(str(target))
            continue
        try:
            out.mkdir(parents=True, exist_ok=True)
            tmp = target.with_suffix(".json.tmp")
            tmp.write_text(text, encoding="utf-8")
            tmp.replace(target)
        except OSError as exc:
            raise PhysioError(f"cannot write {target}: {exc.strerror or exc}") from None
        say(f"wrote {target}")
    if stale:
        for path in stale:
            say(("out of date:", "red"), f" {path} (run: physio schema --out {out})")
        finish(1)

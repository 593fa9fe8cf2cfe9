"""``physio schema``: write (or check) the JSON Schemas of every document kind."""

from __future__ import annotations

from pathlib import Path

import typer

from ..errors import PhysioError
from .app import app
from .console import err_console, finish


@app.command()
def schema(
    out: Path = typer.Option(Path("schemas"), "--out", help="Folder to write the schemas to."),
    check: bool = typer.Option(
        False, "--check", help="Write nothing; exit 1 if the files differ from the models."
    ),
) -> None:
    """Write plan, patient, pattern, reward and policy JSON Schemas (for editors and CI)."""
    from ..schema.export import json_schemas, render_schema, schema_filename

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
        err_console.print(f"wrote {target}")
    if stale:
        for path in stale:
            err_console.print(f"[red]out of date:[/red] {path} (run: physio schema --out {out})")
        finish(1)

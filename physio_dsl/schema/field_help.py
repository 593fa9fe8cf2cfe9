"""Field help of the schema models: the string literal under each field, read from the source.

The strings become each field's ``description`` (editor help, through the JSON Schema).
Parsing the schema's sources with :mod:`ast` at every start cost ``physio validate`` a
tenth of its time, so ``field_help.json`` (package data) keeps what the parse gives, module
by module, with the digest of the source it was read from. A module whose source does not
match its digest (edited since) is parsed instead, so the help is always its source's; a
test fails while the file is stale. Rewrite it with :func:`write_help_file`
(``python -c "from physio_dsl.schema.field_help import write_help_file; write_help_file()"``).
"""

from __future__ import annotations

import ast
import hashlib
import inspect
from pathlib import Path
from typing import Any

__all__ = [
    "HELP_FILE",
    "help_file_text",
    "module_docstrings",
    "parse_docstrings",
    "write_help_file",
]

HELP_FILE = Path(__file__).with_name("field_help.json")

# class qualname -> field name -> docstring
Docstrings = dict[str, dict[str, str]]

_recorded: dict[str, Any] | None = None


def parse_docstrings(source: str) -> Docstrings:
    """The string under each annotated attribute of every class in ``source`` (nested
    classes by dotted qualname), as pydantic's ``use_attribute_docstrings`` reads them.

    Raises:
        SyntaxError: when ``source`` is not Python.
    """
    found: Docstrings = {}
    _class_docstrings(ast.parse(source).body, "", found)
    return found


def _class_docstrings(body: list[ast.stmt], prefix: str, out: Docstrings) -> None:
    for node in body:
        if not isinstance(node, ast.ClassDef):
            continue
        qualname = f"{prefix}{node.name}"
        fields: dict[str, str] = {}
        for stmt, after in zip(node.body, node.body[1:], strict=False):
            if (
                isinstance(stmt, ast.AnnAssign)
                and isinstance(stmt.target, ast.Name)
                and isinstance(after, ast.Expr)
                and isinstance(after.value, ast.Constant)
                and isinstance(after.value.value, str)
            ):
                fields[stmt.target.id] = inspect.cleandoc(after.value.value)
        out[qualname] = fields
        _class_docstrings(node.body, f"{qualname}.", out)


def _digest(source: bytes) -> str:
    return hashlib.blake2b(source, digest_size=16).hexdigest()


def _recorded_help() -> dict[str, Any]:
    global _recorded
    if _recorded is None:
        try:
            import json  # here: validate's start does not read the help

            _recorded = json.loads(HELP_FILE.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            _recorded = {}  # a missing or broken file: every module is parsed
    return _recorded


def module_docstrings(module: str, path: str) -> Docstrings:
    """The field docstrings of the classes of ``module`` (its source file ``path``): as
    recorded when the source is the one recorded, else parsed from it; none when the file
    cannot be read or parsed."""
    try:
        with open(path, "rb") as fh:
            raw = fh.read()
    except OSError:
        return {}
    entry = _recorded_help().get(module)
    if isinstance(entry, dict) and entry.get("source") == _digest(raw):
        classes: Docstrings = entry["classes"]
        return classes
    try:
        return parse_docstrings(raw.decode("utf-8"))
    except (SyntaxError, UnicodeDecodeError):
        return {}


def help_file_text() -> str:
    """What ``field_help.json`` holds for the sources of this package as they are now."""
    out: dict[str, Any] = {}
    for path in sorted(HELP_FILE.parent.glob("*.py")):
        module = "physio_dsl.schema" + ("" if path.stem == "__init__" else f".{path.stem}")
        raw = path.read_bytes()
        out[module] = {"source": _digest(raw), "classes": parse_docstrings(raw.decode("utf-8"))}
    import json

    return json.dumps(out, indent=1, sort_keys=True, ensure_ascii=False) + "\n"


def write_help_file() -> None:
    """Rewrite ``field_help.json`` from the sources as they are now."""
    HELP_FILE.write_text(help_file_text(), encoding="utf-8")

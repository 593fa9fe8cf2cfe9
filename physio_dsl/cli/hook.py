"""The ``physio-validate`` pre-commit hook: ``physio validate`` on the YAML files that are
physio documents.

pre-commit hands over every staged ``*.yaml``/``*.yml`` file, including ones that are not
physio's (``.pre-commit-config.yaml``, CI workflows, other tools' settings). ``physio
validate`` rejects a YAML file without a ``kind:``, so the hook passes on only the files
that declare a physio kind at the top level (or a misspelling of one: ``kind: plna`` is
checked and reported), or whose ``$schema`` line names one of physio's schemas (a file
that lost its ``kind:`` is still checked). Other tools' files with a ``kind:`` of their
own (``kind: Deployment``) are left alone. Problems print as ``physio
validate`` prints them, ``FILE:LINE:COL: LOC: MESSAGE``, and the exit code is 1; warnings
(``FILE:LINE:COL: warning: ...``) stop the commit only with ``--strict``.

Run as ``python -m physio_dsl.cli.hook [--strict] FILE...`` (what ``.pre-commit-hooks.yaml``
does; ``physio init`` configures it with ``--strict``).
"""

from __future__ import annotations

import difflib
import re
import sys
from pathlib import Path

from ..schema import DOCUMENT_KINDS
from ..schema.export import schema_filename

__all__ = ["is_physio_document", "main"]

_KIND = re.compile(rb"^[\"']?kind[\"']?[ \t]*:[ \t]*[\"']?([^\s\"'#]*)", re.MULTILINE)
_SCHEMA = re.compile(rb"^#\s*yaml-language-server:\s*\$schema=(\S+)", re.MULTILINE)
_OURS = tuple(schema_filename(kind).encode() for kind in DOCUMENT_KINDS)


def is_physio_document(path: Path) -> bool:
    """True when ``path`` declares a physio ``kind:`` (or a misspelt one) at the top level,
    or physio's ``$schema`` line."""
    try:
        data = path.read_bytes()
    except OSError:
        return True  # let validate report it
    kind = _KIND.search(data)
    if kind is not None:
        value = kind.group(1).decode("utf-8", "replace")
        if not value or value in DOCUMENT_KINDS:
            return True
        if difflib.get_close_matches(value, list(DOCUMENT_KINDS), n=1, cutoff=0.7):
            return True
    match = _SCHEMA.search(data)
    return bool(match and match.group(1).rstrip(b"\"'").endswith(_OURS))


def main(argv: list[str] | None = None) -> int:
    """Validate the physio documents among ``argv``; 0 when all are valid (or none are
    physio's), else 1. ``--strict`` (``args: [--strict]`` in the hook's configuration)
    counts warnings as problems."""
    from ..loader.validate import validate_paths

    args = sys.argv[1:] if argv is None else argv
    strict = "--strict" in args
    files = [Path(a) for a in args if a != "--strict" and is_physio_document(Path(a))]
    if not files:
        return 0
    report = validate_paths(files)
    for finding in report.findings():
        print(finding.format(), file=sys.stderr)
    return 0 if report.passes(strict) else 1


if __name__ == "__main__":
    sys.exit(main())

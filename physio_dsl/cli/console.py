"""Consoles: rich human output on stderr; stdout is kept for machine-readable output."""

from __future__ import annotations

import json
import sys
from typing import Any

from rich.console import Console

err_console = Console(stderr=True, soft_wrap=True)


def print_json(data: Any) -> None:
    """Write ``data`` as JSON on stdout (one document, newline-terminated)."""
    sys.stdout.write(json.dumps(data, indent=2, sort_keys=False, allow_nan=False) + "\n")
    sys.stdout.flush()


def finish(code: int) -> None:
    """End a command with ``code`` (typer ignores return values in standalone mode)."""
    if code:
        import typer

        raise typer.Exit(code)

"""Consoles: rich human output on stderr; stdout is kept for machine-readable output.

Every human message goes through :func:`say` (or :func:`error`), the one place text reaches
the rich console, and table cells and titles through :func:`styled`. Neither reads markup:
a path, an id or an error message holding ``[perception]`` or ``[bold]`` prints literally.
Style comes from ``(text, style)`` parts, never from markup inside a message. (The text is
assembled as a rich ``Text`` rather than escaped with ``rich.markup.escape``, which doubles
a backslash that ends a message.)

rich is imported only when something is drawn for a terminal (a table, a progress bar, or a
message on a terminal); a message on a pipe or a file is the same text, written directly.
"""

from __future__ import annotations

import os
import sys
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from rich.console import Console
    from rich.text import Text

__all__ = ["console", "say", "error", "styled", "print_json", "finish"]

Part = str | tuple[str, str]

_console: Console | None = None


def console() -> Console:
    """The rich console on stderr (created on first use)."""
    global _console
    if _console is None:
        from rich.console import Console

        _console = Console(stderr=True, soft_wrap=True, highlight=False, emoji=False)
    return _console


def _styled_output() -> bool:
    # What rich itself would style: a terminal, or a terminal forced by the environment.
    if _console is not None:
        return True
    if os.environ.get("FORCE_COLOR") or os.environ.get("TTY_COMPATIBLE") == "1":
        return True
    isatty = getattr(sys.stderr, "isatty", None)
    return bool(isatty and isatty())


def styled(*parts: Part) -> Text:
    """Rich text of ``parts``: strings are literal text, ``(text, style)`` pairs styled.

    For table cells and titles too, where a plain string would be read as markup.
    """
    from rich.text import Text

    return Text.assemble(*parts)


def say(*parts: Part) -> None:
    """Print one message on stderr; see :func:`styled` for ``parts``."""
    if _styled_output():
        console().print(styled(*parts))
    else:
        sys.stderr.write("".join(p if isinstance(p, str) else p[0] for p in parts) + "\n")
        sys.stderr.flush()


def error(message: str, label: str = "error") -> None:
    """Print ``label: message`` on stderr, the label in red."""
    say((f"{label}:", "red"), f" {message}")


def print_json(data: Any) -> None:
    """Write ``data`` as JSON on stdout (one document, newline-terminated)."""
    import json  # here: validate's start prints no JSON unless asked

    sys.stdout.write(json.dumps(data, indent=2, sort_keys=False, allow_nan=False) + "\n")
    sys.stdout.flush()


def finish(code: int) -> None:
    """End a command with ``code`` (typer ignores return values in standalone mode)."""
    if code:
        raise SystemExit(code)

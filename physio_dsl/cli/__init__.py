"""The ``physio`` command line: thin commands that parse, call the library and print.

Machine output (``--json``, JSONL) goes to stdout or files; human output goes to stderr.
No traceback reaches a user: input errors exit 1 with a message, usage errors exit 2.
Commands are declared in :mod:`.commands`; each imports its implementation when it runs.
"""

from __future__ import annotations

import os
import sys

from ..errors import InvalidDocument, PhysioError

# Importing the declarations registers every command on ``app``.
from . import commands as _commands  # noqa: F401
from .app import app
from .console import error, say

__all__ = ["app", "main"]


def main(argv: list[str] | None = None) -> int:
    """Run the CLI with ``argv`` (default: ``sys.argv[1:]``) and return the exit code."""
    args = sys.argv[1:] if argv is None else argv
    try:
        app(args=args, prog_name="physio", standalone_mode=True)
    except SystemExit as exc:  # typer exits with the command's code (2 on usage errors)
        code = exc.code
        return code if isinstance(code, int) else (0 if code is None else 1)
    except KeyboardInterrupt:
        say("interrupted")
        return 130
    except InvalidDocument as exc:
        for problem in exc.problems:
            print(problem.format(), file=sys.stderr)
        return 1
    except PhysioError as exc:
        error(str(exc))
        return 1
    except BrokenPipeError:
        return 1
    except Exception as exc:  # the last line of defence: never show a traceback
        if os.environ.get("PHYSIO_DEBUG"):
            raise
        error(
            f"{type(exc).__name__}: {exc}\n"
            "(set PHYSIO_DEBUG=1 to see the traceback, and please report it)",
            label="internal error",
        )
        return 1
    return 0


def entry() -> None:
    """Console-script entry point."""
    sys.exit(main())

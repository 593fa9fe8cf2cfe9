"""The ``physio`` command line: thin commands that parse, call the library and print.

Machine output (``--json``, JSONL) goes to stdout or files; human output goes to stderr.
No traceback reaches a user: input errors exit 1 with a message, usage errors exit 2.
Commands are declared in :mod:`.commands`; each imports its implementation when it runs.

``physio validate PATH... [--json] [--strict]``, which pre-commit and CI run on every change, skips
typer: parsing it here spares importing typer and declaring every command, a large part of
its start-up. Any other form of it (``--help``, an unknown option, no path) goes to typer,
which parses and reports exactly as for every command. It also runs without pydantic
plugins (unless ``PYDANTIC_DISABLE_PLUGINS`` says otherwise): looking for them reads the
entry points of every installed package, and no plugin changes what is valid; so that
``importlib.metadata`` is not imported either, pydantic's plugin loader is stood in for
meanwhile by one that finds none. The
cyclic garbage collector is off meanwhile: validate leaves next to no cyclic garbage (432
objects for the shipped files and the invalid examples), and the collector would only scan
again and again what the imports made (2-4% of validate's CPU time). When ``physio validate``
is done, exit handlers run and the streams are flushed, and the process ends without the
interpreter's teardown (``os._exit``), which only freed what the run made.
"""

from __future__ import annotations

import atexit
import gc
import os
import sys
import types
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..errors import InvalidDocument, PhysioError
from .console import error, say

if TYPE_CHECKING:
    import typer

__all__ = ["app", "main"]


def __getattr__(name: str) -> Any:
    # ``app`` with every command registered, made on first use (typer is slow to import).
    if name == "app":
        return _typer_app()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _typer_app() -> typer.Typer:
    from . import commands as _commands  # noqa: F401  (registers every command on app)
    from .application import app

    return app


_VALIDATE_FLAGS = ("--json", "--strict")


def _plain_validate(args: list[str]) -> tuple[list[Path], bool, bool] | None:
    """The paths, ``--json`` and ``--strict`` of ``validate PATH... [--json] [--strict]``,
    parsed as typer parses them; None for any other command line."""
    if not args or args[0] != "validate":
        return None
    paths = [a for a in args[1:] if a not in _VALIDATE_FLAGS]
    if not paths or any(not a or a.startswith("-") for a in paths):
        return None
    return [Path(a) for a in paths], "--json" in args[1:], "--strict" in args[1:]


# pydantic's plugin loader: importing it imports importlib.metadata (a fifth of pydantic's
# own start) before it reads the switch that turns the search off.
_PLUGIN_LOADER = "pydantic.plugin._loader"


def _no_plugins() -> tuple[()]:
    """What pydantic's ``get_plugins`` returns while ``PYDANTIC_DISABLE_PLUGINS=__all__``."""
    return ()


def _validate_lean(paths: list[Path], json_out: bool, strict: bool) -> None:
    """``physio validate`` with pydantic's plugin search off, unless the environment sets it
    (the schema builds its first validator on import, so the switch comes first), and the
    cyclic garbage collector off until it returns.

    While the switch is physio's, pydantic's plugin loader is stood in for by a module whose
    ``get_plugins`` returns what the loader returns under that switch, no plugin, without
    importing ``importlib.metadata``; pydantic's own loader comes back when validate returns.
    """
    collecting = gc.isenabled()
    gc.disable()
    key = "PYDANTIC_DISABLE_PLUGINS"
    given = os.environ.get(key)
    stand_in = None
    if given is None:
        os.environ[key] = "__all__"
        if _PLUGIN_LOADER not in sys.modules:
            stand_in = types.ModuleType(_PLUGIN_LOADER, _no_plugins.__doc__)
            stand_in.get_plugins = _no_plugins  # type: ignore[attr-defined]
            sys.modules[_PLUGIN_LOADER] = stand_in
    try:
        from .validate import validate

        validate(paths, json_out, strict)
    finally:
        if given is None:
            del os.environ[key]
        if stand_in is not None and sys.modules.get(_PLUGIN_LOADER) is stand_in:
            del sys.modules[_PLUGIN_LOADER]
        if collecting:
            gc.enable()


def main(argv: list[str] | None = None) -> int:
    """Run the CLI with ``argv`` (default: ``sys.argv[1:]``) and return the exit code."""
    args = sys.argv[1:] if argv is None else argv
    try:
        validate_args = _plain_validate(args)
        if validate_args is not None:
            _validate_lean(*validate_args)
        else:
            _typer_app()(args=args, prog_name="physio", standalone_mode=True)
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


# The schema's field help: descriptions for editors (the JSON Schema) and the library.
_FIELD_HELP = "physio_dsl.schema.field_help"


def _no_field_help(module: str, path: str) -> dict[str, dict[str, str]]:
    """What the field help module finds for a module when there is no help to find."""
    return {}


def entry() -> None:
    """Console-script entry point."""
    args = sys.argv[1:]
    ends_after_validate = _plain_validate(args) is not None
    if ends_after_validate and _FIELD_HELP not in sys.modules:
        # This process validates and ends: no field's description is read (checking does
        # not use them), so the schema is declared without them, by a stand-in field help
        # module that finds none; reading the recorded help, and importing json for it,
        # were 3% of validate's start. The library and every other command keep them.
        stand_in = types.ModuleType(_FIELD_HELP, _no_field_help.__doc__)
        stand_in.module_docstrings = _no_field_help  # type: ignore[attr-defined]
        stand_in.Docstrings = dict  # type: ignore[attr-defined]
        sys.modules[_FIELD_HELP] = stand_in
    code = main(args)
    if ends_after_validate:
        # The process ends here. Exit handlers run and the streams are flushed as ever,
        # then the operating system takes the rest: validate holds no file or thread, and
        # the interpreter's teardown of what it made (modules, schema, documents) only
        # freed memory (8 M instructions, 1% of a run). Other commands exit the usual way.
        atexit._run_exitfuncs()
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        except OSError:  # a closed pipe: the output is lost, and says so by the code
            code = code or 1
        os._exit(code)
    sys.exit(code)

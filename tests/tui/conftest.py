"""Shared fixtures for the walkthrough tests: the paper plan and a screen-text helper."""

from __future__ import annotations

import asyncio
import inspect
import io
import sys
from pathlib import Path

import pytest
from rich.console import Console

ROOT = Path(__file__).resolve().parents[2]
PLAN = ROOT / "plans" / "paper_uniform_10.yaml"

# pytest puts tests/ on sys.path, where this folder would pass for a namespace package
# called ``tui``; the repository root first makes ``import tui`` find the real package.
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))


@pytest.fixture
def plan() -> Path:
    """The paper's evaluation plan (10 reps x 18 sets)."""
    return PLAN


def screen_text(app) -> str:  # type: ignore[no-untyped-def]
    """The app's current screen as plain text, one line per terminal row."""
    console = Console(
        width=app.size.width,
        height=app.size.height,
        file=io.StringIO(),
        record=True,
        color_system=None,
        force_terminal=False,
    )
    console.print(app.screen._compositor.render_update(full=True))
    return console.export_text()


def pytest_pyfunc_call(pyfuncitem: pytest.Function) -> bool | None:
    """Run ``async def`` tests in a fresh event loop (no asyncio plugin is a dependency)."""
    if not inspect.iscoroutinefunction(pyfuncitem.obj):
        return None
    names = pyfuncitem._fixtureinfo.argnames
    kwargs = {name: pyfuncitem.funcargs[name] for name in names}
    asyncio.run(pyfuncitem.obj(**kwargs))
    return True

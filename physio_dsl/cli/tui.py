"""``physio tui``: step through a session set by set in a terminal UI."""

from __future__ import annotations

from pathlib import Path

import typer

from ..errors import PhysioError
from .app import app


@app.command()
def tui(
    plan: Path = typer.Argument(..., help="Exercise plan YAML file."),
    patient: str | None = typer.Option(
        None,
        "--patient",
        help="Patient id or tolerance in the plan's cohort, or a patient YAML file.",
    ),
    pattern: str | None = typer.Option(
        None,
        "--pattern",
        help="Performance pattern id in the plan's cohort, or a pattern YAML file.",
    ),
    policy: str | None = typer.Option(
        None,
        "--policy",
        help="fixed, random, heuristic, oracle, belief, or a trained policy folder.",
    ),
    seed: int = typer.Option(
        0, "--seed", min=0, help="Seed of the session (r in the app moves to the next)."
    ),
) -> None:
    """Open the session walkthrough: what the robot says, shows and demonstrates each set.

    Without --patient, --pattern and --policy it asks for them first. Press ? in the app for
    the keys.
    """
    try:
        import textual  # noqa: F401
    except ImportError:
        raise PhysioError("the terminal UI needs Textual: pip install 'physio-dsl[tui]'") from None
    from tui import make_app

    make_app(plan, patient=patient, pattern=pattern, policy=policy, seed=seed).run()

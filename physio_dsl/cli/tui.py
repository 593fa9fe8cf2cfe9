"""``physio tui``: step through a session set by set in a terminal UI."""

from __future__ import annotations

from pathlib import Path

from ..errors import InvalidDocument, PhysioError


def tui(
    plan: Path,
    patient: str | None,
    pattern: str | None,
    policy: str | None,
    seed: int | None,
) -> None:
    """Open the walkthrough app on ``plan`` (the plan's evaluate.seed unless ``seed``)."""
    try:
        import textual  # noqa: F401
    except ImportError:
        raise PhysioError("the terminal UI needs Textual: pip install 'physio-dsl[tui]'") from None
    from tui import make_app

    from ..loader import load_document

    if seed is None:
        try:
            seed = int(load_document(plan, expected="plan").model.evaluate.seed)
        except InvalidDocument:
            seed = 0  # make_app reports the plan's problems
    make_app(plan, patient=patient, pattern=pattern, policy=policy, seed=seed).run()

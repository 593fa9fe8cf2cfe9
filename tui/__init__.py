"""Textual walkthrough of a simulated physiotherapy session (``physio tui``).

The app only renders a :class:`physio_dsl.walkthrough.runner.SessionRunner`; it imports
``physio_dsl``'s public modules and nothing imports it back.
"""

from __future__ import annotations

from .app import PhysioApp, SessionSpec, make_app

__all__ = ["PhysioApp", "SessionSpec", "make_app"]

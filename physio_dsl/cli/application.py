"""The Typer application every command module registers on."""

from __future__ import annotations

import typer

app = typer.Typer(
    name="physio",
    help="Simulation DSL and reinforcement learning for social-robot-led physiotherapy.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    context_settings={"help_option_names": ["-h", "--help"]},
)

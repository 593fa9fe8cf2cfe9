"""Options several commands share, defined once so their names, ranges and help agree.

Seeds: every ``--seed`` takes 0 to 2**63 - 1. A command that reads a plan or a policy config
defaults to the seed the document declares (``evaluate.seed`` / ``train.seed``), which is 0
unless the document sets another; a command with no such document defaults to 0.
"""

from __future__ import annotations

from typing import Any

import typer

from ..errors import PhysioError

__all__ = [
    "SEED_MAX",
    "NOISE_SD_MAX",
    "EPISODES_MAX",
    "SESSIONS_MAX",
    "seed_option",
    "noise_sd_option",
    "episodes_option",
    "sessions_option",
    "refuse_episodes_with_sessions",
    "plan_argument",
    "logs_argument",
    "out_folder_option",
    "json_option",
    "cohort_option",
]

SEED_MAX = 2**63 - 1
# The same bounds as the documents' noise_sd fields (patient, evaluate and train).
NOISE_SD_MAX = 10.0
# The same bound as a plan's evaluate.episodes.
EPISODES_MAX = 1_000_000
# physio eval --sessions and physio run --sessions: a cohort of N sessions in all.
SESSIONS_MAX = 10_000_000_000


def _check_seed(value: int | None) -> int | None:
    if value is not None and value > SEED_MAX:
        raise typer.BadParameter(f"{value} is too large (the largest seed is 2**63 - 1)")
    return value


def seed_option(what: str, default: str | None = "the plan's evaluate.seed") -> Any:
    """``--seed S``: ``what`` it seeds; ``default`` names the document's seed, None for 0."""
    return typer.Option(
        None if default else 0,
        "--seed",
        min=0,
        callback=_check_seed,
        show_default=False,
        help=f"{what} (default: {default}, 0 unless set)." if default else f"{what} (default: 0).",
    )


def noise_sd_option() -> Any:
    """``--noise-sd SD``: override every patient's baseline noise."""
    return typer.Option(
        None,
        "--noise-sd",
        min=0.0,
        max=NOISE_SD_MAX,
        show_default=False,
        help="Override every patient's baseline noise (sd, in reps; default: the plan's "
        "evaluate.noise_sd, else each patient's own).",
    )


def episodes_option(default: str | None = None) -> Any:
    """``--episodes N``: sessions per patient and daily pattern; ``default`` names where the
    command takes N from without it, None for 1."""
    return typer.Option(
        None if default else 1,
        "--episodes",
        min=1,
        max=EPISODES_MAX,
        help="Sessions per patient and daily pattern"
        + (f" (default: {default})." if default else "."),
    )


def sessions_option(help: str) -> Any:
    """``--sessions N``: a cohort of N sessions in all, streamed in chunks."""
    return typer.Option(None, "--sessions", min=1, max=SESSIONS_MAX, help=help, show_default=False)


def refuse_episodes_with_sessions(episodes: int | None, sessions: int | None) -> None:
    """A cohort is sized per cell (``--episodes``) or in all (``--sessions``), never both."""
    if sessions is not None and episodes is not None:
        raise PhysioError("give either --episodes (per cell) or --sessions (in all), not both")


def plan_argument(help: str = "Exercise plan YAML file.") -> Any:
    """The plan, always the first positional argument."""
    return typer.Argument(..., help=help, metavar="PLAN", show_default=False)


# The session logs physio fit and physio progress read (loader/session_logs.py reads them
# all; docs/fitting.md and docs/progress.md say what each command takes of each).
LOGS_HELP = (
    "Session logs: physio sim JSONL, physio run sets.jsonl.gz / sets.csv / sets.parquet, "
    "physio serve log folders (or their session.jsonl), physio course --sets report "
    "folders, or a minimal CSV (session, set, exercise, instructed_reps, achieved_reps, pe; "
    "physio progress also needs block and patient)."
)


def logs_argument(help: str = LOGS_HELP, metavar: str = "LOGS...") -> Any:
    """The session logs a command reads, its positional arguments (``help``: which kinds;
    by default those of :data:`LOGS_HELP`)."""
    return typer.Argument(..., help=help, metavar=metavar)


def out_folder_option(what: str) -> Any:
    """``--out DIR``, required: the folder a command writes ``what`` into."""
    return typer.Option(..., "--out", help=f"Folder for {what}.", metavar="DIR")


def json_option(what: str) -> Any:
    """``--json``: print ``what`` as JSON on stdout."""
    return typer.Option(False, "--json", help=f"Print {what} as JSON on stdout.")


def cohort_option(kind: str, default: str | None = None) -> Any:
    """``--patient`` or ``--pattern`` (``kind``): a document of the plan's cohort, by id, or
    a file; ``default`` says what the command takes without it."""
    what = {"patient": "Patient id or tolerance", "pattern": "Performance pattern id"}[kind]
    return typer.Option(
        None,
        f"--{kind}",
        help=f"{what} in the plan's cohort, or a {kind} YAML file"
        + (f" (default: {default})." if default else "."),
    )

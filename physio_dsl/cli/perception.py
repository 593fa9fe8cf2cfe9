"""``physio reps``, ``reps-eval``, ``pe`` and ``pe-eval``: exercise perception commands."""

from __future__ import annotations

from pathlib import Path

import typer

from ..errors import PhysioError
from .app import app
from .console import err_console, finish, print_json


def _times(times: list[float]) -> str:
    return ", ".join(f"{t:.1f}" for t in times)


@app.command()
def reps(
    path: Path = typer.Argument(
        ..., help="An x-IMU3 Inertial.csv, or a logged-data folder (a folder per device)."
    ),
    exercise: str = typer.Option(..., "--exercise", "-e", help="Exercise id, e.g. abduction."),
    catalogue: Path | None = typer.Option(
        None, "--catalogue", help="Exercise catalogue YAML (default: the built-in one)."
    ),
    json_out: bool = typer.Option(False, "--json", help="Print the count as JSON on stdout."),
) -> None:
    """Count the repetitions of one exercise set from its IMU recording."""
    from ..perception import count_reps, load_catalogue, load_recording

    cat = load_catalogue(catalogue)
    result = count_reps(load_recording(path), exercise, cat)
    if json_out:
        print_json(result.to_json())
    where = (
        f"{result.sensor.replace('_', ' ')} sensor '{result.device}', {result.duration_s:.1f} s "
        f"at {result.sample_rate_hz:.0f} Hz"
    )
    err_console.print(f"{exercise}: [bold]{result.reps}[/bold] rep(s) ({where})", highlight=False)
    if result.rep_times_s:
        err_console.print(f"  peaks at {_times(result.rep_times_s)} s", highlight=False)
    partial = [r.time_s for r in result.rejected if r.reason == "partial"]
    if partial:
        err_console.print(
            f"  {len(partial)} partial rep(s) not counted, at {_times(partial)} s", highlight=False
        )


@app.command("reps-eval")
def reps_eval(
    n: int = typer.Option(200, "--n", "-n", min=1, max=100_000, help="Number of synthetic sets."),
    seed: int = typer.Option(0, "--seed", help="Seed of the synthetic sets."),
    catalogue: Path | None = typer.Option(
        None, "--catalogue", help="Exercise catalogue YAML (default: the built-in one)."
    ),
    min_accuracy: float | None = typer.Option(
        None, "--min-accuracy", min=0.0, max=1.0, help="Exit 1 below this exact-count accuracy."
    ),
    json_out: bool = typer.Option(False, "--json", help="Print the results as JSON on stdout."),
) -> None:
    """Measure exact-count accuracy on synthetic x-IMU3 recordings with known counts."""
    from ..perception import load_catalogue
    from ..perception.reps_eval import evaluate_reps

    report = evaluate_reps(n=n, seed=seed, catalogue=load_catalogue(catalogue))
    summary = report.to_json()
    if json_out:
        print_json(summary)
    err_console.print(
        f"exact count on {summary['exact']}/{summary['n']} synthetic sets "
        f"([bold]{100 * report.accuracy:.1f}%[/bold]), seed {seed}; mean |error| "
        f"{summary['mean_abs_count_error']} reps; median peak-time error "
        f"{summary['median_timing_error_s']} s",
        highlight=False,
    )
    for ex, row in summary["by_exercise"].items():
        err_console.print(
            f"  {ex:<10} {100 * row['accuracy']:5.1f}% of {row['n']}", highlight=False
        )
    if min_accuracy is not None and report.accuracy < min_accuracy:
        err_console.print(f"[red]below --min-accuracy {min_accuracy}[/red]")
        finish(1)


@app.command()
def pe(
    texts: list[str] = typer.Argument(..., help="Patient answers, one argument each."),
    interpreter: str = typer.Option(
        "offline", "--interpreter", "-i", help="offline (rules, no network) or llm."
    ),
    json_out: bool = typer.Option(False, "--json", help="Print a JSON list on stdout."),
) -> None:
    """Read Borg CR10 perceived exertion (0-10) from patient answers; null when off-topic."""
    from ..perception.exertion import interpret_exertion, make_interpreter

    reader = make_interpreter(interpreter)
    readings = [(text, interpret_exertion(text, reader)) for text in texts]
    if json_out:
        print_json([reading.to_json(text) for text, reading in readings])
    for text, reading in readings:
        if reading.score is None:
            err_console.print(f"[yellow]off-topic[/yellow]  {text!r} (ask again)", highlight=False)
        else:
            why = "; ".join(reading.evidence)
            err_console.print(
                f"[bold]{reading.score:g}[/bold]  {text!r}  <- {why}", highlight=False
            )


@app.command("pe-eval")
def pe_eval(
    answers: Path | None = typer.Option(
        None, "--answers", help="Labelled answers CSV (default: perception/pe_answers.csv)."
    ),
    interpreter: str = typer.Option(
        "offline", "--interpreter", "-i", help="offline (rules, no network) or llm."
    ),
    json_out: bool = typer.Option(False, "--json", help="Print the results as JSON on stdout."),
) -> None:
    """Measure exertion agreement with the labels: exact, within 1, off-topic recall."""
    from ..perception.exertion import make_interpreter
    from ..perception.pe_eval import DEFAULT_ANSWERS, evaluate_pe, load_answers

    if answers is None and not DEFAULT_ANSWERS.is_file():
        raise PhysioError(f"no labelled answers at {DEFAULT_ANSWERS}; pass --answers FILE")
    report = evaluate_pe(make_interpreter(interpreter), load_answers(answers))
    summary = report.to_json()
    if json_out:
        print_json(summary)
    err_console.print(f"interpreter: {report.interpreter}", highlight=False)
    err_console.print(
        f"  {'split':<9} {'answers':>7} {'exact':>7} {'within 1':>9} {'off-topic':>10} "
        f"{'mean label':>11} {'mean score':>11}",
        highlight=False,
    )
    for name in ("all", *(k for k in summary if k not in ("all", "interpreter", "disagreements"))):
        row = summary[name]
        err_console.print(
            f"  {name:<9} {row['on_topic']:>7} {_pct(row['exact']):>7} {_pct(row['within_one']):>9}"
            f" {_pct(row['off_topic_recall']):>10} {row['mean_label']!s:>11} "
            f"{row['mean_score']!s:>11}",
            highlight=False,
        )
    for miss in summary["disagreements"]:
        err_console.print(
            f"  off by more than 1: {miss['id']} {miss['text']!r}: label {miss['label']}, "
            f"score {miss['score']}",
            highlight=False,
        )


def _pct(value: float | None) -> str:
    return "-" if value is None else f"{100 * value:.1f}%"

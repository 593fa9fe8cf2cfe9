"""``physio reps``, ``reps-eval``, ``pe`` and ``pe-eval``: exercise perception commands."""

from __future__ import annotations

from pathlib import Path

from ..errors import PhysioError
from .console import finish, print_json, say


def _times(times: list[float]) -> str:
    return ", ".join(f"{t:.1f}" for t in times)


def reps(path: Path, exercise: str, catalogue: Path | None, json_out: bool) -> None:
    """Count the repetitions of ``exercise`` in the recording at ``path``."""
    from ..perception import count_reps, load_catalogue, load_recording

    cat = load_catalogue(catalogue)
    result = count_reps(load_recording(path), exercise, cat)
    if json_out:
        print_json(result.to_json())
    where = (
        f"{result.sensor.replace('_', ' ')} sensor '{result.device}', {result.duration_s:.1f} s "
        f"at {result.sample_rate_hz:.0f} Hz"
    )
    say(f"{exercise}: ", (str(result.reps), "bold"), f" rep(s) ({where})")
    if result.rep_times_s:
        say(f"  peaks at {_times(result.rep_times_s)} s")
    partial = [r.time_s for r in result.rejected if r.reason == "partial"]
    if partial:
        say(f"  {len(partial)} partial rep(s) not counted, at {_times(partial)} s")


def reps_eval(
    count: int, seed: int, catalogue: Path | None, min_accuracy: float | None, json_out: bool
) -> None:
    """Exact-count accuracy on ``count`` synthetic recordings; exit 1 below ``min_accuracy``."""
    from ..perception import load_catalogue
    from ..perception.reps_eval import evaluate_reps

    report = evaluate_reps(n=count, seed=seed, catalogue=load_catalogue(catalogue))
    summary = report.to_json()
    if json_out:
        print_json(summary)
    say(
        f"exact count on {summary['exact']}/{summary['n']} synthetic sets (",
        (f"{100 * report.accuracy:.1f}%", "bold"),
        f"), seed {seed}; mean |error| {summary['mean_abs_count_error']} reps; median "
        f"peak-time error {summary['median_timing_error_s']} s",
    )
    for ex, row in summary["by_exercise"].items():
        say(f"  {ex:<10} {100 * row['accuracy']:5.1f}% of {row['n']}")
    if min_accuracy is not None and report.accuracy < min_accuracy:
        say((f"below --min-accuracy {min_accuracy}", "red"))
        finish(1)


def pe(texts: list[str], interpreter: str, json_out: bool) -> None:
    """Read the perceived exertion of each answer in ``texts``."""
    from ..perception.exertion import interpret_exertion, make_interpreter

    reader = make_interpreter(interpreter)
    readings = [(text, interpret_exertion(text, reader)) for text in texts]
    if json_out:
        print_json([reading.to_json(text) for text, reading in readings])
    for text, reading in readings:
        if reading.score is None:
            say(("off-topic", "yellow"), f"  {text!r} (ask again)")
        else:
            why = "; ".join(reading.evidence)
            say((f"{reading.score:g}", "bold"), f"  {text!r}  <- {why}")


def pe_eval(answers: Path | None, interpreter: str, json_out: bool) -> None:
    """Agreement of the exertion interpreter with the labelled answers."""
    from ..perception.exertion import make_interpreter
    from ..perception.pe_eval import DEFAULT_ANSWERS, evaluate_pe, load_answers

    if answers is None and not DEFAULT_ANSWERS.is_file():
        raise PhysioError(f"no labelled answers at {DEFAULT_ANSWERS}; pass --answers FILE")
    report = evaluate_pe(make_interpreter(interpreter), load_answers(answers))
    summary = report.to_json()
    if json_out:
        print_json(summary)
    say(f"interpreter: {report.interpreter}")
    say(
        f"  {'split':<9} {'answers':>7} {'exact':>7} {'within 1':>9} {'off-topic':>10} "
        f"{'mean label':>11} {'mean score':>11}"
    )
    skip = ("all", "interpreter", "disagreements", "by_category")
    for name in ("all", *(k for k in summary if k not in skip)):
        row = summary[name]
        say(
            f"  {name:<9} {row['on_topic']:>7} {_pct(row['exact']):>7} {_pct(row['within_one']):>9}"
            f" {_pct(row['off_topic_recall']):>10} {row['mean_label']!s:>11} "
            f"{row['mean_score']!s:>11}"
        )
    say(f"  {'category':<18} {'answers':>7} {'exact':>7} {'within 1':>9} {'off-topic':>10}")
    for name, row in summary["by_category"].items():
        n_off, hits = row["off_topic"], round((row["off_topic_recall"] or 0) * row["off_topic"])
        say(
            f"  {name:<18} {row['n']:>7} {_pct(row['exact']):>7} "
            f"{_pct(row['within_one']):>9} {f'{hits}/{n_off}' if n_off else '-':>10}"
        )
    for miss in summary["disagreements"]:
        say(
            f"  off by more than 1: {miss['id']} {miss['text']!r}: label {miss['label']}, "
            f"score {miss['score']}"
        )


def _pct(value: float | None) -> str:
    return "-" if value is None else f"{100 * value:.1f}%"

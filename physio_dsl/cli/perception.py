"""``physio reps``, ``reps-eval``, ``pe`` and ``pe-eval``: exercise perception commands."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..errors import PhysioError
from .console import finish, print_json, say

if TYPE_CHECKING:
    from ..schema.perception import ExerciseCatalogue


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
    if result.reps_per_minute is not None and result.seconds_per_rep is not None:
        say(
            f"  pace {result.reps_per_minute:.1f} reps/min ({result.seconds_per_rep:.2f} s per rep)"
        )
    if result.rom is not None:
        rom = result.rom
        trend = (
            f", trend {rom.slope_deg_per_rep:+.1f}°/rep "
            f"({rom.change_deg:+.0f}° first to last third)"
            if rom.slope_deg_per_rep is not None and rom.change_deg is not None
            else ""
        )
        say(
            f"  range of motion {rom.range_mean_deg:.0f} ± {rom.range_sd_deg:.0f}° over "
            f"{rom.reps} rep(s){trend}; peak speed {rom.speed_mean_dps:.0f}°/s"
        )
    partial = [r.time_s for r in result.rejected if r.reason == "partial"]
    if partial:
        say(f"  {len(partial)} partial rep(s) not counted, at {_times(partial)} s")


def reps_eval(
    folder: Path | None,
    count: int,
    seed: int,
    catalogue: Path | None,
    min_accuracy: float | None,
    json_out: bool,
) -> None:
    """Exact-count accuracy on a labelled folder, or on ``count`` synthetic recordings.

    Exits 1 below ``min_accuracy``.
    """
    from ..perception import load_catalogue

    if folder is not None:
        _reps_eval_labelled(folder, load_catalogue(catalogue), min_accuracy, json_out)
        return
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
    rng = summary["range_error_deg"]
    if rng["reps"]:
        say(
            f"  range of motion error over {rng['reps']} rep(s): mean |error| "
            f"{rng['mean_abs']}°, worst {rng['worst']}°"
        )
    for ex, row in summary["by_exercise"].items():
        say(f"  {ex:<10} {100 * row['accuracy']:5.1f}% of {row['n']}")
    if min_accuracy is not None and report.accuracy < min_accuracy:
        say((f"below --min-accuracy {min_accuracy}", "red"))
        finish(1)


def _reps_eval_labelled(
    folder: Path, catalogue: ExerciseCatalogue, min_accuracy: float | None, json_out: bool
) -> None:
    """``reps-eval DIR``: exact, within one and mean |error| per exercise of a labels.csv."""
    from ..perception.reps_eval import evaluate_labelled

    report = evaluate_labelled(folder, catalogue)
    summary = report.to_json()
    if json_out:
        print_json(summary)
    say(f"{folder}: {summary['n']} labelled set(s) counted")
    say(f"  {'exercise':<18} {'sets':>4} {'exact':>7} {'within 1':>9} {'mean |err|':>10}")
    rows = {**summary["by_exercise"], "all": {k: summary[k] for k in _SCORE_KEYS}}
    for ex, row in rows.items():
        say(
            f"  {ex:<18} {row['n']:>4} {row['exact']:>3}/{row['n']:<3} {row['within_1']:>5}/"
            f"{row['n']:<3} {row['mean_abs_error']:>10.2f}"
        )
    for s in report.sets:
        if s.counted is not None and s.error:
            say(f"  miss: {s.file} ({s.exercise}) counted {s.counted}, true {s.truth}")
    skipped = [s for s in report.sets if s.skipped]
    for s in skipped:
        say(("  skipped: ", "yellow"), f"{s.file} ({s.exercise}): {s.skipped}")
    if min_accuracy is not None and report.exact_rate < min_accuracy:
        say((f"below --min-accuracy {min_accuracy}", "red"))
        finish(1)


_SCORE_KEYS = ("n", "exact", "within_1", "mean_abs_error")


def pe(texts: list[str], interpreter: str, json_out: bool) -> None:
    """Read the perceived exertion of each answer in ``texts``."""
    from ..perception.exertion import interpret_exertion, make_interpreter

    reader = make_interpreter(interpreter)
    readings = [(text, interpret_exertion(text, reader)) for text in texts]
    if json_out:
        print_json([reading.to_json(text) for text, reading in readings])
    for text, reading in readings:
        pain = ""
        if reading.pain != "none":
            pain = f"  [pain: {reading.pain}" + (
                f", {reading.body_part}]" if reading.body_part else "]"
            )
        if reading.score is None:
            say(("off-topic", "yellow"), f"  {text!r} (ask again){pain}")
        else:
            why = "; ".join(reading.evidence)
            say((f"{reading.score:g}", "bold"), f"  {text!r}  <- {why}{pain}")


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
    skip = (
        "all",
        "interpreter",
        "disagreements",
        "by_category",
        "pain",
        "pain_disagreements",
        "pain_moved",
    )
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
    if "pain" in summary:
        _say_pain(summary)
    for miss in summary["disagreements"]:
        say(
            f"  off by more than 1: {miss['id']} {miss['text']!r}: label {miss['label']}, "
            f"score {miss['score']}"
        )


def _say_pain(summary: dict[str, Any]) -> None:
    """The pain lines of ``pe-eval``: recall, per class, the body part, pain words alone."""
    pain = summary["pain"]
    classes = ", ".join(
        f"{level} {_pct(row['recall'])} of {row['n']}" for level, row in pain["by_class"].items()
    )
    say(
        f"  pain: recall {_pct(pain['recall'])} of {pain['with_pain']} with pain; per class "
        f"{classes}; false alarms {pain['false_alarms']}"
    )
    part, alone = pain["body_part"], pain["pain_words_alone"]
    say(f"  body part: {_pct(part['agree'])} of {part['n']} named")
    say(
        f"  pain words alone: {_pct(alone['within_one'])} of {alone['pairs']} within 1 point "
        f"(largest change {alone['max_change']}; {alone['skipped_off_topic']} off-topic "
        "without them)"
    )
    for miss in summary["pain_disagreements"]:
        say(
            f"  pain: {miss['id']} {miss['text']!r}: label {miss['pain']} "
            f"({miss['body_part'] or '-'}), read {miss['read']} ({miss['read_part'] or '-'})"
        )
    for moved in summary["pain_moved"]:
        say(
            f"  pain words moved the score: {moved['id']} {moved['text']!r} {moved['score']} "
            f"-> {moved['without']!r} {moved['without_score']}"
        )


def _pct(value: float | None) -> str:
    return "-" if value is None else f"{100 * value:.1f}%"

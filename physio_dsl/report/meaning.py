"""``report.md``'s opening: what each policy's numbers mean, in plain words.

One paragraph per evaluated policy, every clause computed from the run's own per-(tolerance,
daily pattern) figures: the mean episode reward, then the day on which the policy asked the
most of the patients (relative to what they could do that day) and the day on which it
asked the least, each named as such and averaged over the tolerance groups, in reps a
clinician would say ("about one rep more", "half a rep fewer", or "close to what the patient
could do" within a quarter of a rep), with that day's mean exertion as a score of 10 and in
the Borg CR10 words of :mod:`physio_dsl.schema.borg`. A day is called by its daily pattern's
title ("a struggling day", "a slow decline day"), as everywhere in the report.
"""

from __future__ import annotations

from typing import Any

from ..schema.borg import borg_words

__all__ = [
    "CLOSE_REPS",
    "day_title",
    "day_words",
    "exertion_words",
    "meaning_paragraphs",
    "reps_in_words",
]

# Within this many reps of the baseline, an instruction is "close to what the patient could do".
CLOSE_REPS = 0.25

_NUMBERS = ("", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten")


def _halves(reps: float) -> str:
    """``reps`` (> 0.25) to the nearest half rep, in words: 'half a rep', 'about two reps'."""
    halves = max(1, round(abs(reps) * 2))
    whole, half = divmod(halves, 2)
    if whole == 0:
        return "half a rep"
    count = _NUMBERS[whole] if whole < len(_NUMBERS) else str(whole)
    if half:
        return f"about {count} and a half reps"
    return f"about {count} rep" + ("" if whole == 1 else "s")


def reps_in_words(diff: float) -> str:
    """Instructed − baseline reps as a clinician would say it of a day's instructions."""
    if abs(diff) <= CLOSE_REPS:
        return "close to what the patient could do"
    more = "more" if diff > 0 else "fewer"
    return f"{_halves(diff)} {more} than the patient could do"


def day_words(summary: dict[str, Any], pattern: str) -> str:
    """A daily pattern as a day, by its title: 'Struggling day' is 'a struggling day', 'Slow
    decline' 'a slow decline day' (the id's words when the summary has no titles)."""
    title = summary.get("pattern_titles", {}).get(pattern) or pattern.replace("_", " ")
    words = " ".join(title.split()).lower()
    if not words.endswith(" day") and words != "day":
        words += " day"
    return f"{'an' if words[:1] in 'aeiou' else 'a'} {words}"


def day_title(summary: dict[str, Any], pattern: str) -> str:
    """A daily pattern's title, as tables and figures show it ('Struggling day')."""
    return str(summary.get("pattern_titles", {}).get(pattern) or pattern)


def _by_pattern(policy: dict[str, Any]) -> list[tuple[str, float, float]]:
    """(pattern, instructed − baseline, PE), each averaged over the tolerance groups."""
    sums: dict[str, list[float]] = {}
    for cell in policy["cells"]:
        n = float(cell.get("episodes", 1)) or 1.0
        acc = sums.setdefault(cell["pattern"], [0.0, 0.0, 0.0])
        acc[0] += n
        acc[1] += n * cell["mean_instructed_minus_baseline"]
        acc[2] += n * cell["mean_pe"]
    return [(pattern, d / n, pe / n) for pattern, (n, d, pe) in sums.items()]


def exertion_words(pe: float) -> str:
    """A mean exertion as a clinician reads it: '5.7 of 10 (hard)'."""
    return f"{pe:.1f} of 10 ({borg_words(pe)})"


def _clause(diff: float, pe: float, also: str = "") -> str:
    return f"it {also}asked for {reps_in_words(diff)}, and exertion averaged {exertion_words(pe)}"


def _alike(days: list[tuple[str, float, float]]) -> str:
    """The clause for daily patterns on which a policy asked the same."""
    low, high = min(pe for *_, pe in days), max(pe for *_, pe in days)
    words = (
        borg_words(low)
        if borg_words(low) == borg_words(high)
        else (f"{borg_words(low)} to {borg_words(high)}")
    )
    scores = f"{low:.1f}" if f"{low:.1f}" == f"{high:.1f}" else f"{low:.1f}-{high:.1f}"
    return f"asked for {reps_in_words(days[0][1])}, and exertion averaged {scores} of 10 ({words})"


def _paragraph(summary: dict[str, Any], policy: dict[str, Any]) -> str:
    reward = policy["mean_episode_reward"]
    if summary["reward"] == "paper_eq2":
        text = (
            f"**`{policy['name']}`** averaged a reward of {reward:.1f} of a possible "
            f"{summary['plan']['n_sets']} per session."
        )
    else:
        text = f"**`{policy['name']}`** averaged a reward (`{summary['reward']}`) of {reward:.1f}."
    days = _by_pattern(policy)
    if not days:
        return text
    most = max(days, key=lambda d: d[1])
    least = min(days, key=lambda d: d[1])
    if len(days) > 1 and most[1] - least[1] < 0.005:
        return text + f" On every day simulated it {_alike(days)}."
    if least[0] == most[0]:
        return text + f" On {day_words(summary, most[0])} {_clause(most[1], most[2])}."
    also = "also " if reps_in_words(least[1]) == reps_in_words(most[1]) else ""
    return (
        text
        + f" On {day_words(summary, most[0])}, the day it asked the most of the patients, "
        + _clause(most[1], most[2])
        + f"; on {day_words(summary, least[0])}, the day it asked the least, "
        + _clause(least[1], least[2], also)
        + "."
    )


def meaning_paragraphs(summary: dict[str, Any]) -> list[str]:
    """One plain-language paragraph per evaluated policy, each followed by a blank line."""
    lines: list[str] = []
    for policy in summary["policies"]:
        lines += [_paragraph(summary, policy), ""]
    return lines

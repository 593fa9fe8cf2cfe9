"""``report.md``'s opening: what each policy's numbers mean, in plain words.

One paragraph per evaluated policy, every clause computed from the run's own per-(tolerance,
daily pattern) figures: the mean episode reward, then the daily pattern on which the policy
asked most above the patient's baseline and the one on which it asked least (each averaged
over the tolerance groups), in reps a clinician would say ("about one rep more", "half a rep
fewer", or "close to what the patient could do" within a quarter of a rep), with the mean
perceived exertion of that day in the Borg CR10 words of :mod:`physio_dsl.schema.borg`.
"""

from __future__ import annotations

from typing import Any

from ..schema.borg import borg_words

__all__ = ["CLOSE_REPS", "meaning_paragraphs", "reps_in_words"]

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


def _day(pattern: str) -> str:
    """A daily pattern's id as a day: 'struggling_day' is 'a struggling day'."""
    words = pattern.replace("_", " ")
    if words.endswith(" day"):
        return f"a {words}"
    return f"a `{pattern}` day"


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


def _clause(diff: float, pe: float) -> str:
    return f"asked for {reps_in_words(diff)}, and exertion was near {borg_words(pe)} (PE {pe:.1f})"


def _alike(days: list[tuple[str, float, float]]) -> str:
    """The clause for daily patterns on which a policy asked the same."""
    low, high = min(pe for *_, pe in days), max(pe for *_, pe in days)
    words = (
        borg_words(low)
        if borg_words(low) == borg_words(high)
        else (f"{borg_words(low)} to {borg_words(high)}")
    )
    scores = f"PE {low:.1f}" if f"{low:.1f}" == f"{high:.1f}" else f"PE {low:.1f}–{high:.1f}"
    return f"asked for {reps_in_words(days[0][1])}, and exertion was near {words} ({scores})"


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
        return text + f" On every daily pattern it {_alike(days)}."
    text += f" On {_day(most[0])} it {_clause(most[1], most[2])}"
    if least[0] == most[0]:
        return text + "."
    if reps_in_words(least[1]) == reps_in_words(most[1]):
        text += f"; on {_day(least[0])} it also {_clause(least[1], least[2])}"
    else:
        text += f"; on {_day(least[0])} it {_clause(least[1], least[2])}"
    return text + "."


def meaning_paragraphs(summary: dict[str, Any]) -> list[str]:
    """One plain-language paragraph per evaluated policy, each followed by a blank line."""
    lines: list[str] = []
    for policy in summary["policies"]:
        lines += [_paragraph(summary, policy), ""]
    return lines

"""The twin's safety shield: the plan's limits applied in plain Python, rule by rule.

Written from the rules as ``physio_dsl.schema.safety.SafetySpec`` documents them, not
from the kernel, so the tests can hold the kernel's shield against it.
"""

from __future__ import annotations

import math

from ..schema import ExercisePlan
from ..schema.safety import SafetySpec

__all__ = ["shield_set"]


def _limit(base: int, change: int | str, sign: int) -> int:
    """The most (sign +1) or least (sign -1) reps a change limit allows around ``base``."""
    if isinstance(change, int):
        return base + sign * change
    percent = float(change.strip().rstrip("%")) / 100.0
    value = base * (1.0 + sign * percent)
    # Round inwards, with a little slack so 10 x 1.2 is 12, not 11.999...
    return math.floor(value + 1e-9) if sign > 0 else math.ceil(value - 1e-9)


def shield_set(
    safety: SafetySpec | None,
    plan: ExercisePlan,
    s: int,
    requested: int,
    instructed: list[int],
    observed: list[int],
    reported: list[float | None],
    pains: list[str | None] | None = None,
) -> tuple[int, str | None]:
    """(instructed reps, rule name or None) for 0-based set ``s``; 0 reps: the set is skipped.

    ``instructed``, ``observed``, ``reported`` and ``pains`` hold the earlier sets (what the
    robot asked for, observed, reported as a score (None: none) and reported as pain: ``none``,
    ``mentioned``, ``strong`` or None when nothing was reported).
    """
    if safety is None:
        return requested, None
    layout = plan.session_layout()
    goals = plan.goal_per_set()
    block = layout[s][2]
    order = ["none", "mentioned", "strong"]
    # Which earlier sets' answers reported pain at the plan's stop_if_pain level.
    hurt = [
        safety.stop_if_pain is not None
        and p is not None
        and order.index(p) >= order.index(safety.stop_if_pain)
        for p in (pains or [None] * s)[:s]
    ]
    on_pain = safety.on_pain or "stop"
    if on_pain == "stop" and any(hurt):
        return 0, "stop_if_pain"
    earlier = [h for h in reported[:s] if h is not None]
    high = safety.max_sets_at_high_pe
    if high is not None and sum(1 for h in earlier if h >= high.pe_at_least) >= high.sets:
        return 0, "max_sets_at_high_pe"
    if on_pain == "end_block" and any(hurt[t] for t in range(s) if layout[t][2] == block):
        return 0, "stop_if_pain"
    threshold = safety.stop_if_pe_at_least
    ends_block = (safety.on_high_pe or "rest") == "end_block"
    if threshold is not None and ends_block:
        same_block = [reported[t] for t in range(s) if layout[t][2] == block]
        if any(h is not None and h >= threshold for h in same_block):
            return 0, "stop_if_pe_at_least"
    reps, rule = requested, None
    played = [t for t in range(s) if instructed[t] > 0]
    if played:
        prev = played[-1]
        base = instructed[prev]
        if goals[prev] != goals[s]:
            base = math.floor(base * goals[s] / goals[prev] + 0.5)
        if safety.max_increase is not None and reps > _limit(base, safety.max_increase, +1):
            reps, rule = _limit(base, safety.max_increase, +1), "max_increase"
        if safety.max_decrease is not None and reps < _limit(base, safety.max_decrease, -1):
            reps, rule = _limit(base, safety.max_decrease, -1), "max_decrease"
        last = reported[s - 1]
        rest = threshold is not None and not ends_block and last is not None
        heard_high = last is not None and threshold is not None and last >= threshold
        pain_rest = on_pain == "rest" and hurt[s - 1]
        if (pain_rest or (rest and heard_high)) and reps > base:
            # Pain is named when both call for the rest.
            reps, rule = base, "stop_if_pain" if pain_rest else "stop_if_pe_at_least"
    ease = safety.ease_off_after
    if ease is not None and s >= ease.sets:
        window = range(s - ease.sets, s)
        short = all(
            instructed[t] > 0 and observed[t] < ease.below_percent / 100.0 * instructed[t]
            for t in window
        )
        if short:
            cap = observed[s - 1]
            if goals[s - 1] != goals[s]:
                cap = math.floor(cap * goals[s] / goals[s - 1] + 0.5)
            if reps > cap:
                reps, rule = cap, "ease_off_after"
    if safety.max_reps is not None and reps > safety.max_reps:
        reps, rule = safety.max_reps, "max_reps"
    low = safety.min_reps if safety.min_reps is not None else 1
    if reps < low:
        reps = low
        if safety.min_reps is not None:
            rule = "min_reps"
    return reps, (None if reps == requested else rule)

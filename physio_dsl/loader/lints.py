"""``physio validate``'s warnings: what a valid file may say but a clinician would not mean.

Most are a plan's limits. A plan can be valid and still trap its patient: ``max_increase:
"20%"`` rounds down, so a set of 4 reps or fewer can never be asked for one more;
``max_increase: 25`` (meant as 25%) is more than the whole rep range and never limits
anything; ``max_reps: 8`` below a goal of 10 means that set never asks for its goal; a rest
(``rest_seconds``) or an ended block (``on_high_pe: end_block``) that the plan's other
settings never let happen. Each warning is a :class:`~physio_dsl.errors.Problem` of
severity ``warning`` at the field it is about; ``physio validate`` prints them
(``--strict`` counts them as problems) and ``physio show`` lists the same sentences under
Notes. Plain arithmetic on the validated plan, mirroring the safety step's rounding
(``physio_dsl.kernels.safety``): nothing numerical is imported.

A patient profile written before answer bands were named by the Borg table alone still
gives each band an ``up_to``: it is ignored (the band is the one its label names), with a
warning to remove it.
"""

from __future__ import annotations

from fractions import Fraction

from ..errors import Problem
from ..schema import ExercisePlan
from ..schema.safety import SafetySpec, change_of
from .yaml_source import Loc, SourceDoc

__all__ = ["goal_sets_words", "patient_warnings", "plan_warnings", "safety_findings"]


def _reps(n: int) -> str:
    return f"{n} rep" if n == 1 else f"{n} reps"


def _set_runs(sets: list[int]) -> str:
    """``[1, 2, 3, 7]`` as ``1-3, 7``."""
    runs: list[list[int]] = []
    for s in sets:
        if runs and s == runs[-1][-1] + 1:
            runs[-1].append(s)
        else:
            runs.append([s])
    return ", ".join(f"{r[0]}-{r[-1]}" if len(r) > 1 else str(r[0]) for r in runs)


def goal_sets_words(plan: ExercisePlan, sets: list[int]) -> str:
    """The goal of 1-based ``sets`` in words: ``sets 7-9 (3 reps)``, ``set 4 (6 reps)`` or,
    for sets of different goals, ``sets 1-3, 10 (goals 4 to 6 reps)``."""
    goals = plan.goal_per_set()
    values = sorted({goals[s - 1] for s in sets})
    which = f"set {sets[0]}" if len(sets) == 1 else f"sets {_set_runs(sets)}"
    if len(values) == 1:
        return f"{which} ({_reps(values[0])})"
    return f"{which} (goals {values[0]} to {_reps(values[-1])})"


def _percent(value: str) -> Fraction:
    """The fraction of a declared percentage (``"20%"`` is 1/5), exactly."""
    return Fraction(value.strip().rstrip("%").strip()) / 100


def _never_changed_below(fraction: Fraction) -> int:
    """The largest instruction of which ``fraction`` is less than one rep (so, rounded down
    as the safety step rounds, it allows no change): 4 for 20%."""
    whole = 1 / fraction
    return int(whole) - 1 if whole.denominator == 1 else int(whole)


def _lowest(safety: SafetySpec) -> int:
    """The fewest reps a played set may ask for (1 without ``min_reps``)."""
    return safety.min_reps if safety.min_reps is not None else 1


def _percent_trap(plan: ExercisePlan, safety: SafetySpec, field: str) -> str | None:
    """A percentage ``max_increase``/``max_decrease`` that rounds down to no rep at all for
    the small sets this plan can ask for."""
    value = getattr(safety, field)
    if not isinstance(value, str):
        return None
    fraction = _percent(value)
    if fraction <= 0 or fraction >= 1:
        return None  # 0% holds every set on purpose; 100% or more is at least one rep
    top = _never_changed_below(fraction)
    low = _lowest(safety)
    increase = field == "max_increase"
    # A set at min_reps cannot go lower anyway: max_decrease traps only above it.
    if top < low or (not increase and top <= low):
        return None
    shown = value.strip()
    sets = f"a set of {_reps(top)}" + ("" if top == low else " or fewer")
    verb = "add a rep to" if increase else "take a rep off"
    head = (
        f'"{shown}" can never {verb} {sets} ({shown} of {top} is {float(fraction * top):g}, '
        "rounded down to 0)"
    )
    goals = plan.goal_per_set()
    trapped = [s + 1 for s, g in enumerate(goals) if g <= top and (increase or g > low)]
    more = "more" if increase else "fewer"
    if trapped:
        where = f"at the goal of {goal_sets_words(plan, trapped)} no set can ask for {more} "
        where += "than the set before"
    elif increase:
        where = f"once a set asks for {top if top == low else f'{top} or fewer'}, the sets after "
        where += "it in that block can never ask for more"
    else:
        where = "such a set can never ask for fewer than the set before"
    if not increase:
        where += " (only the easing rules can lower it)"
    whole = max(1, int(fraction * min(goals)))
    return f"{head}: {where}; write whole reps instead ({field}: {whole})"


def _change_above_range(plan: ExercisePlan, safety: SafetySpec, field: str) -> str | None:
    """Whole reps ``max_increase``/``max_decrease`` more than any change a set can make."""
    value = getattr(safety, field)
    if value is None:
        return None
    reps, _ = change_of(value)
    if reps < 0:
        return None
    low = _lowest(safety)
    if safety.max_reps is not None:
        span = safety.max_reps - low
        what = f"the whole range a set may ask for ({low} to {safety.max_reps} reps)"
    else:
        span = max(plan.goal_per_set())
        what = f"the largest goal of the plan ({_reps(span)}), and no max_reps is set"
    if reps <= span:
        return None
    # 25 where "25%" was meant: a round number a percentage would be written as.
    meant = reps >= 10 and reps % 5 == 0 and reps <= 100
    hint = f'; if you meant a percentage, write {field}: "{reps}%"' if meant else ""
    return f"{field} {reps} is more than {what}: it can never limit a set{hint}"


def _goals_outside(plan: ExercisePlan, safety: SafetySpec) -> list[tuple[str, str]]:
    """``max_reps`` below a goal, ``min_reps`` above one: (field, sentence)."""
    goals = plan.goal_per_set()
    out: list[tuple[str, str]] = []
    if safety.max_reps is not None:
        over = [s + 1 for s, g in enumerate(goals) if g > safety.max_reps]
        if over:
            out.append(
                (
                    "max_reps",
                    f"max_reps {safety.max_reps} is below the goal of "
                    f"{goal_sets_words(plan, over)}: those sets can never ask for their goal",
                )
            )
    if safety.min_reps is not None:
        under = [s + 1 for s, g in enumerate(goals) if g < safety.min_reps]
        if under:
            out.append(
                (
                    "min_reps",
                    f"min_reps {safety.min_reps} is above the goal of "
                    f"{goal_sets_words(plan, under)}: those sets always ask for more than "
                    "their goal",
                )
            )
    return out


def _rules_that_cannot_apply(plan: ExercisePlan, safety: SafetySpec) -> list[tuple[str, str]]:
    """A rest, an ended block, easing or a stop that the plan's settings never let happen."""
    out: list[tuple[str, str]] = []
    asks = plan.asks_exertion()
    per_block = plan.sets_per_block
    stop = safety.stop_if_pe_at_least
    if "rest_seconds" in safety.model_fields_set:
        if stop is None:
            out.append(
                (
                    "rest_seconds",
                    f"rest_seconds {safety.rest_seconds} is never used: no stop_if_pe_at_least "
                    "asks for a rest (the rests between sets and blocks are set under rest:)",
                )
            )
        elif safety.on_high_pe == "end_block":
            out.append(
                (
                    "rest_seconds",
                    f"rest_seconds {safety.rest_seconds} is never used: with on_high_pe: end_block "
                    "a high exertion ends the block instead of a rest",
                )
            )
    if stop is not None:
        # A question with a set of the same block after it: only then is there a set to rest
        # before (rest) or to skip (end_block); a rest before the next block still happens.
        within = [s for s, asked in enumerate(asks) if asked and s % per_block < per_block - 1]
        if safety.on_high_pe == "end_block" and not within:
            why = (
                "each block has one set"
                if per_block == 1
                else "exertion is asked only after the last set of each block (feedback: "
                "after_block)"
            )
            out.append(
                (
                    "on_high_pe",
                    f"on_high_pe: end_block can never skip a set: {why}; ask after every set "
                    "(feedback: after_set), or rest instead (on_high_pe: rest)",
                )
            )
    ease = safety.ease_off_after
    if ease is not None and ease.sets >= plan.n_sets:
        out.append(
            (
                "ease_off_after",
                f"ease_off_after needs {ease.sets} short sets in a row before it acts, and the "
                f"session has only {plan.n_sets} sets: it can never apply",
            )
        )
    high = safety.max_sets_at_high_pe
    questions = sum(asks[:-1])
    if high is not None and high.sets > questions:
        out.append(
            (
                "max_sets_at_high_pe",
                f"max_sets_at_high_pe needs {high.sets} answers at exertion {high.pe_at_least:g} "
                f"or more before a set, but the robot asks only {questions} times before the last "
                "set: it can never end the session",
            )
        )
    return out


def safety_findings(plan: ExercisePlan) -> list[tuple[Loc, str]]:
    """Every warning about the plan's limits: (where in the plan, sentence), in field order."""
    safety = plan.safety
    if safety is None:
        return []
    found: list[tuple[str, str]] = []
    for field in ("max_increase", "max_decrease"):
        for check in (_percent_trap, _change_above_range):
            sentence = check(plan, safety, field)
            if sentence is not None:
                found.append((field, sentence))
    found += _goals_outside(plan, safety)
    found += _rules_that_cannot_apply(plan, safety)
    order = list(SafetySpec.model_fields)
    found.sort(key=lambda f: order.index(f[0]))
    return [(("safety", field), sentence) for field, sentence in found]


def plan_warnings(plan: ExercisePlan, source: SourceDoc) -> list[Problem]:
    """The plan's warnings as positioned problems of severity ``warning``."""
    out = []
    for loc, sentence in safety_findings(plan):
        p = source.problem(loc, sentence, at_key=True)
        out.append(Problem(p.file, p.line, p.col, p.loc, p.message, severity="warning"))
    return sorted(out, key=lambda p: (p.line, p.col))


def patient_warnings(source: SourceDoc) -> list[Problem]:
    """A profile's answer bands still written with ``up_to`` (now ignored): one warning, at
    the first, naming every band that has one."""
    bands = source.data.get("answers") if isinstance(source.data, dict) else None
    if not isinstance(bands, list):
        return []
    old = [i for i, band in enumerate(bands) if isinstance(band, dict) and "up_to" in band]
    if not old:
        return []
    which = ", ".join(str(i + 1) for i in old)
    p = source.problem(
        ("answers", old[0], "up_to"),
        f"up_to is no longer used (answer bands {which}): each band is the Borg CR10 band its "
        "label names, so a PE of 7 is answered from the 'very hard' band; remove up_to, and "
        "give the bands the table has that this profile lacks",
        at_key=True,
    )
    return [Problem(p.file, p.line, p.col, p.loc, p.message, severity="warning")]

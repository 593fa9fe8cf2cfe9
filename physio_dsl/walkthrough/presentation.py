"""How a walkthrough presents a session: set slots, the robot's instruction, features in words.

:func:`session_slots` is the session's structure (phase, block, set, goal, whether PE is
asked); :func:`set_instruction` is everything the robot does to instruct one set (voice,
caption, animation, demonstration); :func:`feature_label` says what a state feature's code
means.
"""

from __future__ import annotations

from ..schema import EXERCISES, TOLERANCES, ExercisePlan
from ..schema.policy import AvgRepsFeature, LastPEBandFeature
from ..sim.records import action_string
from .media import (
    ARM_WORDS,
    EXERCISE_NAME,
    MODE_HINT,
    PROP_NAME,
    VIEWS,
    animation_frames,
    demonstration,
    sensor_placement,
)
from .views import Instruction, SetSlot

__all__ = ["session_slots", "set_instruction", "feature_label"]


def session_slots(plan: ExercisePlan) -> tuple[SetSlot, ...]:
    """Every set's place in the session, in order (the same rules the compiler follows)."""
    asks = plan.asks_exertion()
    slots = []
    for s, (mode, exercise, block, in_block) in enumerate(plan.session_layout()):
        slots.append(
            SetSlot(
                set_number=s + 1,
                phase=plan.phases.index(mode) + 1,
                mode=mode,
                block=block + 1,
                exercise=exercise,
                set_in_block=in_block + 1,
                goal_reps=plan.goal_per_set()[s],
                asks_pe=asks[s],
                side=plan.side,
            )
        )
    return tuple(slots)


def set_instruction(
    slots: tuple[SetSlot, ...],
    t: int,
    reps: int,
    index: int,
    action: float,
    source: str,
    requested: int | None = None,
    shield: str | None = None,
) -> Instruction:
    """How the robot instructs set ``t`` (0-based) of ``reps`` reps.

    ``index`` is the action's index in the grid (-1 when a wizard typed the reps),
    ``action`` the adjustment of the goal, ``source`` ``"policy"`` or ``"wizard"``;
    ``requested`` what was asked for before the safety limits (default ``reps``) and
    ``shield`` the rule that changed it. ``reps`` 0: a safety rule skips the set.
    """
    slot = slots[t]
    mode, exercise, set_in_block = slot.mode, slot.exercise, slot.set_in_block
    name = EXERCISE_NAME[exercise]
    plural = "rep" if reps == 1 else "reps"
    arm = "both arms" if slot.side == "both" else f"your {ARM_WORDS[slot.side]}"
    movement = name.removeprefix("arm ")  # "with your right arm" names the arm
    spoken = f"Do {reps} {plural} of {mode} {movement} with {arm}."
    caption = f"{reps} × {mode.capitalize()} {name} — {MODE_HINT[mode]}"
    if reps == 0:
        spoken = f"Let's skip this set of {mode} {name}."
        caption = f"Skipped: {mode} {name} (safety limit {shield})"
    return Instruction(
        set_number=slot.set_number,
        n_sets=len(slots),
        phase=slot.phase,
        block=slot.block,
        n_blocks=slots[-1].block,
        set_in_block=set_in_block,
        sets_per_block=max(s.set_in_block for s in slots),
        mode=mode,
        exercise=exercise,
        goal_reps=slot.goal_reps,
        action_index=index,
        action=action,
        instructed_reps=reps,
        source=source,
        spoken=spoken,
        caption=caption,
        view=VIEWS[exercise][0],
        prop=PROP_NAME[mode],
        frames=animation_frames(exercise, mode, slot.side),
        demonstration=demonstration(exercise, mode, slot.side, reps),
        action_string=action_string(mode, exercise, set_in_block, reps),
        requested_reps=reps if requested is None else requested,
        shield=shield,
        side=slot.side,
        sensors=sensor_placement(slot.side),
    )


def feature_label(spec: object, name: str, code: int) -> str:
    """What a state feature's code means, in words (``spec``: the declared feature)."""
    if name == "set":
        return f"set {code + 1}"
    if name == "tolerance":
        return TOLERANCES[code]
    if name == "avg_reps" and isinstance(spec, AvgRepsFeature):
        low = spec.low_pct + code * spec.bin_pct
        return f"avg reps {low:g}-{low + spec.bin_pct - 0.1:g}%"
    if name == "last_pe_band" and isinstance(spec, LastPEBandFeature):
        if code == 0:
            return "no PE answer yet"
        edges = [0.0, *spec.edges, 10.0]
        return f"last PE {edges[code - 1]:g}-{edges[code]:g}"
    if name == "last_capped":
        return "did all reps last set" if code else "fell short last set"
    if name == "exercise":
        return EXERCISES[code]
    return f"{name.replace('_', ' ')} {code + 1}"

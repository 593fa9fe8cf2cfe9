"""What the robot says and shows in words: instructions, questions, feedback, rests, stops.

Pure text, one place for every sentence the robot speaks in a session, whoever drives it
(the walkthrough, the live runtime, a simulated session). Each exercise's own words (its
name, its demonstration) are its exercise catalogue entry's (``schema.perception``). The
Borg CR10 words and the exertion questions come from :mod:`physio_dsl.schema.borg`
(``physio show`` lists the same questions); the walkthrough's pictures (stick figures) are in
:mod:`physio_dsl.walkthrough.media`.
"""

from __future__ import annotations

import zlib
from collections.abc import Sequence

from ..schema import TOLERANCES
from ..schema.borg import ASK_AGAIN, BORG_CR10, EXERTION_QUESTIONS
from ..schema.borg import borg_words as borg_label
from ..schema.perception import ExerciseSensing
from ..schema.policy import AvgRepsFeature, LastPEBandFeature

__all__ = [
    "BORG_CR10",
    "QUESTIONS",
    "MODE_HINT",
    "DEMO_MODE",
    "ARM_WORDS",
    "SIDES",
    "ASK_AGAIN",
    "SET_REMINDER_WORDS",
    "SCALE_WORDS",
    "borg_label",
    "stable_pick",
    "question_text",
    "instruction_words",
    "demonstration",
    "sensor_placement",
    "feedback_words",
    "planned_rest_words",
    "safety_rest_words",
    "pain_rest_words",
    "pain_answer",
    "END_BLOCK_WORDS",
    "STOP_WORDS",
    "PAIN_END_BLOCK_WORDS",
    "PAIN_STOP_WORDS",
    "DEFAULT_REST_WORDS",
    "feature_label",
]

QUESTIONS = EXERTION_QUESTIONS
# A live set that has waited long for its count: the robot's reminder.
SET_REMINDER_WORDS = "Let me know when you have finished the set."
# After answers it could not read: what the robot says above the 0-10 scale.
SCALE_WORDS = (
    "Please show me on this scale how hard that was, from 0 (nothing at all) to 10 (maximal)."
)

MODE_HINT = {
    "assistive": "help the movement with your other arm or a stick",
    "active": "use only your affected arm",
    "resistive": "work against the resistance band",
}
# How the mode shows, per side: the other hand helps or stays still ("both": together).
DEMO_MODE = {
    "assistive": {
        "right": "the left hand helps it along",
        "left": "the right hand helps it along",
        "both": "the hands hold a stick together",
    },
    "active": {
        "right": "the left arm stays still",
        "left": "the right arm stays still",
        "both": "both move together, unaided",
    },
    "resistive": {
        "right": "slowly, as if against a band",
        "left": "slowly, as if against a band",
        "both": "slowly, as if against a band",
    },
}
SIDES: tuple[str, ...] = ("right", "left", "both")
ARM_WORDS = {"right": "right arm", "left": "left arm", "both": "both arms"}

END_BLOCK_WORDS = "That was hard work, so we will finish this exercise here."
STOP_WORDS = "You have worked very hard today, so we will stop the session here."
DEFAULT_REST_WORDS = "Let's take a short rest."
# What the robot says when the plan's stop_if_pain acts on a pain the patient reported.
PAIN_END_BLOCK_WORDS = (
    "You said it hurts, so we will finish this exercise here. Please tell your "
    "physiotherapist about the pain."
)
PAIN_STOP_WORDS = (
    "You said it hurts, so we will stop the session here. Please tell your physiotherapist "
    "about the pain."
)
# What a simulated patient adds to an answer that reports pain ("{part}": the body part);
# the exertion interpreter reads the first as pain mentioned, the second as strong.
PAIN_WORDS = {
    "mentioned": ("but my {part} aches a bit", "and I felt a twinge in my {part}"),
    "strong": ("but I had a sharp pain in my {part}", "and my {part} is killing me"),
}


def stable_pick(n: int, *keys: object) -> int:
    """A stable index in ``0..n-1`` from ``keys`` (same inputs, same pick, on every run)."""
    return zlib.crc32("/".join(str(k) for k in keys).encode()) % n


def question_text(seed: int, block: int, attempt: int = 1) -> str:
    """The exertion question after ``block`` (1-based) of a session with ``seed``; asked
    again (``attempt`` > 1) it starts with an apology."""
    text = QUESTIONS[stable_pick(len(QUESTIONS), seed, block, "question")]
    return f"{ASK_AGAIN} {text}" if attempt > 1 else text


def instruction_words(
    mode: str, name: str, side: str, reps: int, shield: str | None
) -> tuple[str, str]:
    """(what the robot says, the on-screen caption) to instruct ``reps`` reps of the
    exercise the robot calls ``name`` (its catalogue entry's ``spoken_name``); 0 reps: the
    set is skipped by the safety rule ``shield``."""
    if reps == 0:
        return (
            f"Let's skip this set of {mode} {name}.",
            f"Skipped: {mode} {name} (safety limit {shield})",
        )
    plural = "rep" if reps == 1 else "reps"
    arm = "both arms" if side == "both" else f"your {ARM_WORDS[side]}"
    movement = name.removeprefix("arm ")  # "with your right arm" names the arm
    spoken = f"Do {reps} {plural} of {mode} {movement} with {arm}."
    return spoken, f"{reps} × {mode.capitalize()} {name} — {MODE_HINT[mode]}"


def demonstration(exercise: ExerciseSensing, mode: str, side: str, reps: int) -> str:
    """What the robot's arm demonstrates for a set, on the patient's affected ``side``:
    the exercise's catalogue ``demonstration`` and how the mode shows."""
    return f"{exercise.movement(side)}; {DEMO_MODE[mode][side]} ({reps}×)."


def sensor_placement(side: str) -> str:
    """Where the IMUs go for a patient exercising ``side`` (wrist and upper arm)."""
    if side == "both":
        return "IMUs on the right wrist and right upper arm (both arms move alike)"
    return f"IMUs on the {side} wrist and {side} upper arm"


def feedback_words(instructed: int, achieved: int, pe: float | None) -> str:
    """What the robot says after a set: the reps done (or counted) against the reps
    instructed, and how it felt when it asked (``pe``; None when it did not ask)."""
    if instructed == 0:
        words = "That set is skipped."
    elif achieved > instructed:  # a live count past the instruction: say what was counted
        words = (
            f"Well done: {achieved} reps, {achieved - instructed} more than the {instructed} asked."
        )
    elif achieved == instructed:
        words = f"Well done: all {instructed} reps."
    else:
        words = f"Good effort: {achieved} of {instructed} reps."
    if pe is not None:
        words += f" That felt {borg_label(pe)}."
    return words


def planned_rest_words(seconds: int, between_blocks: bool) -> str:
    """The rest the plan schedules before the next set (or the next exercise)."""
    if between_blocks:
        return f"Well done. Rest for {seconds} seconds before the next exercise."
    return f"Rest for {seconds} seconds before the next set."


def safety_rest_words(seconds: int) -> str:
    """The rest the safety limits ask for after high exertion."""
    return f"That was hard work. Let's rest for {seconds} seconds before the next set."


def pain_rest_words(seconds: int) -> str:
    """The rest the safety limits ask for after the patient reported pain."""
    return f"You said it hurts. Let's rest for {seconds} seconds before the next set."


def pain_answer(answer: str, pain: str, part: str, *keys: object) -> str:
    """A simulated patient's ``answer`` with the ``pain`` it reports (``mentioned`` or
    ``strong``, in the ``part`` named) added to it; ``keys`` pick the words stably."""
    options = PAIN_WORDS[pain]
    words = options[stable_pick(len(options), *keys, pain)].format(part=part)
    return f"{answer.rstrip().rstrip('.!')}, {words}."


def feature_label(spec: object, name: str, code: int, exercises: Sequence[str]) -> str:
    """What a state feature's code means, in words (``spec``: the declared feature;
    ``exercises``: the exercise ids by code, ``CompiledModel.exercise_names``)."""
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
        return exercises[code]
    return f"{name.replace('_', ' ')} {code + 1}"

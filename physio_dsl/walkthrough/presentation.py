"""The robot's instruction as the walkthrough shows it: the engine's words with pictures."""

from __future__ import annotations

from dataclasses import dataclass, fields

from ..session.views import Instruction
from .media import PROP_NAME, VIEWS, animation_frames

__all__ = ["IllustratedInstruction", "illustrate"]


@dataclass(frozen=True)
class IllustratedInstruction(Instruction):
    """An instruction with what the robot's screen shows: the view, the prop, the frames."""

    view: str = ""
    prop: str = ""
    frames: tuple[tuple[str, ...], ...] = ()


def illustrate(instruction: Instruction) -> IllustratedInstruction:
    """``instruction`` with its on-screen animation (the exercise's catalogue animation in
    its view, the mode's prop)."""
    words = {f.name: getattr(instruction, f.name) for f in fields(Instruction)}
    return IllustratedInstruction(
        **words,
        view=VIEWS[instruction.animation][0],
        prop=PROP_NAME[instruction.mode],
        frames=animation_frames(instruction.animation, instruction.mode, instruction.side),
    )

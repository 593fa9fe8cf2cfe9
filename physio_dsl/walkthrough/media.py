"""What the walkthrough shows in pictures: the robot's on-screen stick figures.

The robot's words (instructions, questions, Borg CR10 labels) are the session engine's
(:mod:`physio_dsl.session.wording`); this module only draws.
"""

from __future__ import annotations

from ..errors import PhysioError
from ..session.wording import SIDES

__all__ = [
    "FRAME_WIDTH",
    "FRAME_HEIGHT",
    "PROP_NAME",
    "VIEWS",
    "animation_frames",
]


# ---------------------------------------------------------------------------------------
# On-screen animation: a 15 x 6 stick figure, one view per animation (an exercise's
# catalogue entry names its animation, schema.perception.ANIMATIONS), the affected (right)
# arm drawn per frame, and the mode's prop drawn as a line from an anchor to the hand.

VIEWS: dict[str, tuple[str, tuple[str, ...]]] = {
    "abduction": (
        "front view",
        ("", "       O", "      /|", "     / |", "      / \\", "     /   \\"),
    ),
    "flexion": ("side view", ("", "       O", "       |", "       |", "       |", "       |_")),
    "rotation": ("top view", ("", "", "  .---(O)---", "  |", "  |", "")),
    "internal_rotation": ("top view", ("", "", "  .---(O)---", "  |", "  |", "")),
    # Bent forward at the hips, the arm hanging from the shoulder.
    "pendulum": (
        "side view",
        ("", "   O____", "        |", "        |", "        |", "        |_"),
    ),
    "row": ("side view", ("", "       O", "       |", "       |", "       |", "       |_")),
}
# Affected-arm cells (row, col, char) per frame: start, middle, end of the movement.
_ARM: dict[str, tuple[tuple[tuple[int, int, str], ...], ...]] = {
    "abduction": (
        ((2, 8, "\\"), (3, 9, "\\")),
        ((2, 8, "-"), (2, 9, "-"), (2, 10, "-"), (2, 11, "-")),
        ((1, 9, "/"), (0, 10, "/")),
    ),
    "flexion": (
        ((3, 8, "\\"), (4, 8, "|")),
        ((2, 8, "-"), (2, 9, "-"), (2, 10, "-"), (2, 11, "-")),
        ((1, 8, "/"), (0, 8, "|")),
    ),
    "rotation": (
        ((2, 12, "."), (3, 12, "|"), (4, 12, "|")),
        ((2, 12, "."), (3, 13, "\\"), (4, 14, "\\")),
        ((2, 12, "."), (2, 13, "-"), (2, 14, "-")),
    ),
    # The forearm turns in, across the body.
    "internal_rotation": (
        ((2, 12, "."), (3, 12, "|"), (4, 12, "|")),
        ((2, 12, "."), (3, 11, "/"), (4, 10, "/")),
        ((2, 12, "."), (3, 11, "/"), (3, 10, "-"), (3, 9, "-")),
    ),
    # The hanging arm swings back, down, forward (the loop reads as a swing).
    "pendulum": (
        ((2, 4, "/"), (3, 3, "/")),
        ((2, 4, "|"), (3, 4, "|")),
        ((2, 4, "\\"), (3, 5, "\\")),
    ),
    # Reach forward, then draw the elbow back past the side.
    "row": (
        ((2, 8, "-"), (2, 9, "-"), (2, 10, "-"), (2, 11, "-")),
        ((2, 8, "-"), (2, 9, "-")),
        ((2, 6, "-"), (2, 5, "<")),
    ),
}
# Where the prop starts, by exercise: the other hand (stick) for assistive, a fixed point
# (band) for resistive; it runs to the affected hand.
_PROP_ANCHOR: dict[str, dict[str, tuple[int, int]]] = {
    "abduction": {"assistive": (3, 5), "resistive": (5, 9)},
    "flexion": {"assistive": (3, 6), "resistive": (5, 10)},
    "rotation": {"assistive": (4, 2), "resistive": (5, 10)},
    "internal_rotation": {"assistive": (4, 2), "resistive": (5, 14)},
    "pendulum": {"assistive": (4, 7), "resistive": (5, 4)},
    "row": {"assistive": (3, 6), "resistive": (2, 14)},
}
_PROP_CHAR = {"assistive": "=", "resistive": "~"}
PROP_NAME = {"assistive": "with a stick", "active": "arm only", "resistive": "with a band"}
FRAME_WIDTH = 15
FRAME_HEIGHT = 6


def animation_frames(exercise: str, mode: str, side: str = "right") -> tuple[tuple[str, ...], ...]:
    """The looped animation ``exercise`` (an exercise's catalogue ``animation``) in a mode:
    frames of ``FRAME_HEIGHT`` lines.

    The figure faces the viewer, so the patient's right arm is drawn on the right of the
    picture as the patient sees the robot mirror them; ``left`` mirrors the picture and
    ``both`` draws the affected arm on both sides.
    """
    if exercise not in VIEWS or mode not in PROP_NAME or side not in SIDES:
        raise PhysioError(f"no animation for {mode} {exercise} ({side})")
    base = VIEWS[exercise][1]
    frames = []
    for arm in _ARM[exercise]:
        grid = [list(line.ljust(FRAME_WIDTH)) for line in base]
        for r, c, ch in arm:
            grid[r][c] = ch
        if mode in _PROP_CHAR and side != "both":
            hand = arm[-1][:2]
            _draw_prop(grid, _PROP_ANCHOR[exercise][mode], hand, _PROP_CHAR[mode])
        if side == "left":
            grid = [_mirrored(row) for row in grid]
        elif side == "both":
            for r, c, ch in arm:
                mirror = _MIRROR_AXIS[exercise] * 2 - c
                if 0 <= mirror < FRAME_WIDTH and grid[r][mirror] in " /\\|-":
                    grid[r][mirror] = _FLIP.get(ch, ch)
        frames.append(tuple("".join(row).rstrip() for row in grid))
    # Down, middle, end, middle: the loop reads as one smooth repetition.
    return frames[0], frames[1], frames[2], frames[1]


# The column of the figure's spine, per view: "both" draws the arm mirrored about it.
_MIRROR_AXIS = {
    "abduction": 7,
    "flexion": 7,
    "rotation": 7,
    "internal_rotation": 7,
    "pendulum": 4,
    "row": 7,
}
_FLIP = {"/": "\\", "\\": "/", "(": ")", ")": "("}


def _mirrored(row: list[str]) -> list[str]:
    """A row of the picture mirrored left to right (slashes and brackets flipped)."""
    return [_FLIP.get(ch, ch) for ch in reversed(row)]


def _draw_prop(
    grid: list[list[str]], start: tuple[int, int], end: tuple[int, int], ch: str
) -> None:
    """A straight line of ``ch`` from ``start`` towards ``end``, only over blank cells."""
    (r0, c0), (r1, c1) = start, end
    steps = max(abs(r1 - r0), abs(c1 - c0))
    for i in range(steps):
        r = r0 + round((r1 - r0) * i / steps)
        c = c0 + round((c1 - c0) * i / steps)
        if grid[r][c] == " ":
            grid[r][c] = ch

"""The robot's motion table: which of its own motions plays each of the session's animations.

A live session's ``instruction`` names an animation ``<animation>-<mode>-<side>``
(``abduction-assistive-right``; ``<animation>`` is the exercise's catalogue ``animation``,
the exercise id for the paper's three); a robot integrator fills in, once, the name the robot's
own motion player knows it by (an ARI ``play_motion`` name, a Pepper behaviour), and every
instruction then carries it as ``motion``.
"""

from typing import Annotated, Literal

from pydantic import Field

from .common import Slug, StrictModel

__all__ = ["RobotSpec", "ANIMATION_ID"]

ANIMATION_ID = r"^[a-z][a-z0-9_]*-(assistive|active|resistive)-(left|right|both)$"
AnimationId = Annotated[str, Field(pattern=ANIMATION_ID, max_length=80)]


class RobotSpec(StrictModel):
    """A robot and the motion it plays for each animation of a session."""

    kind: Literal["robot"]
    """Document type; always ``robot``."""
    name: Slug
    """Identifier of the robot, e.g. ``ari``."""
    title: str = Field(default="", max_length=200)
    """Human-readable name, e.g. ``PAL Robotics ARI``."""
    motions: dict[AnimationId, Annotated[str, Field(min_length=1, max_length=200)]] = Field(
        min_length=1, max_length=512
    )
    """The robot's motion for each animation id (``<animation>-<mode>-<side>``, as the
    instruction's ``animation``); an animation missing here is sent with ``motion: null``."""

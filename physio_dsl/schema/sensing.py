"""What the robot perceives: the declared error of its rep counter and exertion interpreter.

The simulated patient does what the behaviour model says; the robot only sees it through
its sensors. A :class:`PerceptionSpec` declares how wrong they are, so policies can be
trained and evaluated on what the robot would really perceive. Every default is perfect
perception; leaving ``perception`` out altogether is perfect *and* exact (no rounding).
"""

from pydantic import Field

from .common import StrictModel

__all__ = ["RepCountError", "ExertionError", "PerceptionSpec"]


class RepCountError(StrictModel):
    """Errors of the IMU repetition counter, per set."""

    miss_rate: float = Field(default=0.0, ge=0.0, le=1.0)
    """Probability that each achieved repetition is independently missed by the counter."""
    extra_rate: float = Field(default=0.0, ge=0.0, le=1.0)
    """Probability of one spurious extra count in a set (a knock or a partial rep counted)."""


class ExertionError(StrictModel):
    """Errors of the exertion interpreter that turns the patient's answer into a Borg score."""

    bias: float = Field(default=0.0, ge=-10.0, le=10.0)
    """Added to the true PE (Borg CR10 points); the paper's GPT-4 rated 0.58 higher than the
    expert on average."""
    sd: float = Field(default=0.0, ge=0.0, le=10.0)
    """Standard deviation of the Gaussian error added to the true PE (Borg CR10 points)."""
    round: bool = True
    """Report whole numbers, as the interpreter does (round half up after the error is
    added); the result is always clipped to the scale, 0-10."""
    unrecognised_rate: float = Field(default=0.0, ge=0.0, le=1.0)
    """Probability that an answer is not understood: no score, and the robot keeps the
    previous one it heard."""


class PerceptionSpec(StrictModel):
    """How the robot's perception of reps and exertion differs from what really happened.

    The reward is always computed from the true achieved reps and the true PE (it measures
    what happened to the patient); the observed reps and reported PE are what the robot's
    state features, rules and models see.
    """

    reps: RepCountError = Field(default_factory=RepCountError)
    """Rep-counter errors (default: perfect counting)."""
    pe: ExertionError = Field(default_factory=ExertionError)
    """Exertion-interpreter errors (default: no error, whole-number scores)."""

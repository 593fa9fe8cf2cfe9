"""Range of motion and movement quality of each repetition, from the AHRS orientation.

Per repetition: the **range** is how far the limb turned about the set's counting axis,
measured on the orientation (not on the filtered counting signal, whose band-pass shrinks
slow movements): from the orientation at the low point before the repetition, the rotation
to every orientation up to the low point after it, projected onto the axis; the range is
the spread of that angle. For a lift or a rotation this is the angle turned through; for a
circle (the pendulum) it is the circle's diameter, since a circle through the start point
spans its diameter along any axis in its plane. Also per repetition: the **peak angular
speed** about the axis and the **duration**. Per set: the mean and standard deviation of
the range and its **trend**, the least-squares slope in degrees per repetition and the
change from the first third of the set to the last (a shrinking range is a sign of fatigue
that perceived exertion can miss). Repetitions cut by the edges of the recording are
reported but left out of the set's figures: only part of them was seen.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .orientation import step_rotation_vectors

__all__ = ["RepMotion", "SetMotion", "rep_motion", "set_motion", "range_about_axis"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class RepMotion:
    """How one repetition moved."""

    range_deg: float
    """Range of motion: the angle the limb turned through about the counting axis, degrees."""
    peak_speed_dps: float
    """Largest angular speed about the counting axis during the repetition, degrees/s."""
    duration_s: float
    """From the low point before the repetition to the low point after it, seconds."""
    cut: bool = False
    """True for a repetition cut by the start or end of the recording (partly seen)."""

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict, rounded for reading."""
        return {
            "range_deg": round(self.range_deg, 1),
            "peak_speed_dps": round(self.peak_speed_dps, 1),
            "duration_s": round(self.duration_s, 3),
            "cut": self.cut,
        }


@dataclass(frozen=True)
class SetMotion:
    """The set's range of motion over its whole repetitions (those not cut by an edge)."""

    reps: int
    """Number of repetitions the figures are over."""
    range_mean_deg: float
    """Mean range of motion, degrees."""
    range_sd_deg: float
    """Sample standard deviation of the range (0 for one repetition), degrees."""
    slope_deg_per_rep: float | None
    """Least-squares slope of the range against the repetition's number, degrees per
    repetition (negative: a shrinking range); None below three repetitions."""
    first_third_deg: float | None
    """Mean range of the first third of the repetitions, degrees; None below three."""
    last_third_deg: float | None
    """Mean range of the last third of the repetitions, degrees; None below three."""
    speed_mean_dps: float
    """Mean of the repetitions' peak angular speeds, degrees per second."""

    @property
    def change_deg(self) -> float | None:
        """The last third's mean range minus the first third's, degrees (negative: shrank)."""
        if self.first_third_deg is None or self.last_third_deg is None:
            return None
        return self.last_third_deg - self.first_third_deg

    @property
    def change_fraction(self) -> float | None:
        """``change_deg`` as a fraction of the first third's mean range (-0.2: 20% smaller)."""
        change = self.change_deg
        if change is None or not self.first_third_deg:
            return None
        return change / self.first_third_deg

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict, rounded for reading."""
        return {
            "reps": self.reps,
            "range_mean_deg": round(self.range_mean_deg, 1),
            "range_sd_deg": round(self.range_sd_deg, 1),
            "slope_deg_per_rep": _rounded(self.slope_deg_per_rep, 2),
            "first_third_deg": _rounded(self.first_third_deg, 1),
            "last_third_deg": _rounded(self.last_third_deg, 1),
            "change_deg": _rounded(self.change_deg, 1),
            "change_fraction": _rounded(self.change_fraction, 3),
            "speed_mean_dps": round(self.speed_mean_dps, 1),
        }


def _rounded(value: float | None, digits: int) -> float | None:
    return None if value is None else round(value, digits)


def range_about_axis(quaternion: Array, axis: Array, start: int, end: int) -> float:
    """The spread of the angle about ``axis`` over samples ``start..end`` (inclusive), in
    degrees.

    The angle is the sum of the orientation's sample-to-sample turns about the axis, so it
    does not wrap at 180 degrees as the rotation between two far-apart orientations would.
    """
    window = quaternion[start : end + 1]
    if window.shape[0] < 2:
        return 0.0
    angle = np.concatenate([np.zeros(1), np.cumsum(step_rotation_vectors(window) @ axis)])
    return float(np.ptp(angle))


def rep_motion(
    quaternion: Array,
    speed_dps: Array,
    axis: Array,
    windows: list[tuple[int, int, bool]],
    rate_hz: float,
) -> list[RepMotion]:
    """Range, peak speed and duration of each repetition.

    Args:
        quaternion: The AHRS orientation per grid sample, ``(n, 4)``.
        speed_dps: Angular velocity about ``axis`` per grid sample (filtered), ``(n,)``.
        axis: The counting axis in sensor axes (unit vector).
        windows: Per repetition, its first and last grid sample (the low points around it)
            and whether it was cut by an edge.
        rate_hz: The grid's sample rate.
    """
    out = []
    for start, end, cut in windows:
        speed = float(np.max(np.abs(speed_dps[start : end + 1]))) if end >= start else 0.0
        out.append(
            RepMotion(
                range_deg=range_about_axis(quaternion, axis, start, end),
                peak_speed_dps=speed,
                duration_s=(end - start) / rate_hz,
                cut=cut,
            )
        )
    return out


def set_motion(motion: list[RepMotion]) -> SetMotion | None:
    """The set's range figures over its whole repetitions; None without one."""
    whole = [m for m in motion if not m.cut]
    if not whole:
        return None
    ranges = np.array([m.range_deg for m in whole])
    n = ranges.shape[0]
    slope = first = last = None
    if n >= 3:
        slope = float(np.polyfit(np.arange(n, dtype=np.float64), ranges, 1)[0])
        third = n // 3
        first, last = float(ranges[:third].mean()), float(ranges[-third:].mean())
    return SetMotion(
        reps=n,
        range_mean_deg=float(ranges.mean()),
        range_sd_deg=float(ranges.std(ddof=1)) if n > 1 else 0.0,
        slope_deg_per_rep=slope,
        first_third_deg=first,
        last_third_deg=last,
        speed_mean_dps=float(np.mean([m.peak_speed_dps for m in whole])),
    )

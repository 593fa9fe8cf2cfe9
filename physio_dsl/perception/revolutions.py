"""Count the turns of a circling limb (the pendulum): the phase of the angle in a plane.

A limb that circles turns the sensor about an axis that itself turns: the gyroscope's
motion fills a plane, not a line, and a peak along any one axis marks a point of the circle
that depends on where the set began. So the angle is taken in the plane of the gyroscope's
two main axes (its first two principal components, integrated and high-passed like the
counting angle), each scaled to unit spread so an ellipse reads as a circle, and the
repetitions are its turns: the unwrapped phase over 2π. Only the phase swept while the
circle is at least ``partial_fraction`` of its typical radius counts, so the spiral out of
a still rest and back into it, or a hesitation, adds no turn. The circle's size is its
radius averaged over one turn: a real arm's circle is off-round and off-centre, so the
radius itself dips within a turn that is whole. A turn cut by an edge of the recording
counts when at least half of it is there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..schema.perception import ExerciseSensing
from .signal import highpass, integrate, rep_period_s

__all__ = ["Revolutions", "find_revolutions"]

Array = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class Revolutions:
    """The turns found in a set, as grid sample ranges."""

    spans: list[tuple[int, int, bool]]
    """Per turn: first and last grid sample and whether the recording's edge cut it."""
    axis: Array
    """The gyroscope's first principal axis (unit vector, sensor axes)."""
    angle: Array
    """The angle about ``axis`` (degrees), high-passed: the circle seen edge-on."""
    diameter_deg: float
    """The circle's typical diameter along ``axis``, degrees."""


def find_revolutions(gyro: Array, rate: float, spec: ExerciseSensing) -> Revolutions:
    """The turns of the circle in ``gyro`` (bias removed, low-passed, deg/s, ``(n, 3)``)."""
    centred = gyro - gyro.mean(axis=0)
    if not np.any(centred):
        zero = np.zeros(gyro.shape[0])
        return Revolutions([], np.array([1.0, 0.0, 0.0]), zero, 0.0)
    _, _, vt = np.linalg.svd(centred, full_matrices=False)
    raw = np.stack([integrate(gyro @ vt[j], rate) for j in (0, 1)], axis=1)
    # The circle's centre must hold still over a turn, or the phase wanders with it: the
    # drift is high-passed at a quarter of the turning rate when the set has one.
    period = rep_period_s(highpass(raw[:, 0], rate, spec.drift.highpass_hz), rate)
    cutoff = max(spec.drift.highpass_hz, 0.25 / period) if period else spec.drift.highpass_hz
    plane = highpass(raw, rate, cutoff)
    plane = plane - np.median(plane, axis=0)
    spread = plane.std(axis=0)
    # A sinusoid's peak-to-peak is 2√2 times its standard deviation.
    diameter = float(2.0 * np.sqrt(2.0) * spread[0])
    if diameter < spec.peaks.min_prominence or spread[1] <= 0:
        return Revolutions([], vt[0], plane[:, 0], diameter)
    unit = plane / spread
    radius = np.hypot(unit[:, 0], unit[:, 1])
    typical = float(np.median(radius[radius >= 0.2 * radius.max()]))
    size = _turn_average(radius, rate, period)
    # Where the radius is near zero the phase is noise, whatever the turn's average size.
    turning = (size[1:] >= spec.peaks.partial_fraction * typical) & (radius[1:] >= 0.2 * typical)
    step = np.diff(np.unwrap(np.arctan2(unit[:, 1], unit[:, 0]))) * turning
    swept = np.concatenate([np.zeros(1), np.cumsum(step)])
    if swept[-1] < 0:
        swept = -swept
    turns = int(np.floor(swept[-1] / (2 * np.pi) + 0.5))
    if turns <= 0:
        return Revolutions([], vt[0], plane[:, 0], diameter)
    moving = np.flatnonzero(turning)
    first, last = int(moving[0]), int(moving[-1]) + 1
    spans: list[tuple[int, int, bool]] = []
    start = first
    for k in range(1, turns + 1):
        crossed = np.flatnonzero(swept >= 2 * np.pi * k)
        end = int(crossed[0]) if crossed.size else last
        spans.append((start, max(start, end), not crossed.size))
        start = end
    return Revolutions(spans, vt[0], plane[:, 0], diameter)


def _turn_average(radius: Array, rate: float, period: float | None) -> Array:
    """``radius`` averaged over one turn (centred; as is without a period)."""
    n = int(round(period * rate)) if period else 1
    if n <= 1 or n > radius.shape[0]:
        return radius
    padded = np.pad(radius, (n // 2, n - 1 - n // 2), mode="edge")
    out: Array = np.convolve(padded, np.ones(n) / n, mode="valid")
    return out

"""The twin's random numbers: SplitMix64 in Python integers, seeded like the kernels.

Every (seed, episode, stream) triple gives its own generator, as in
:mod:`physio_dsl.kernels.rng`; the streams keep the patient's, the policy's, the robot's
perception's, Q-learning's and the patient's pain reports' draws apart.
"""

from __future__ import annotations

import math

__all__ = [
    "SplitMix",
    "STREAM_PATIENT",
    "STREAM_POLICY",
    "STREAM_PERCEPTION",
    "STREAM_TRAIN",
    "STREAM_PAIN",
    "STREAM_ROM",
]

MASK = (1 << 64) - 1
GOLDEN = 0x9E3779B97F4A7C15
STREAM_PATIENT, STREAM_POLICY, STREAM_PERCEPTION, STREAM_TRAIN = 1, 2, 3, 4
STREAM_PAIN = 5  # the simulated patient's pain reports: one uniform per set
STREAM_ROM = 7  # the robot's ROM measurement error: one Box-Muller normal per set


def _mix(z: int) -> int:
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    return z ^ (z >> 31)


class SplitMix:
    """SplitMix64 seeded from (seed, episode, stream), as in the kernels."""

    def __init__(self, seed: int, episode: int, stream: int) -> None:
        h = _mix((seed ^ GOLDEN) & MASK)
        h = _mix((h + episode * GOLDEN) & MASK)
        self.state = _mix((h + stream) & MASK)

    def uniform(self) -> float:
        self.state = (self.state + GOLDEN) & MASK
        return (_mix(self.state) >> 11) / 2.0**53

    def normal(self) -> float:
        u1 = self.uniform()
        u2 = self.uniform()
        return math.sqrt(-2.0 * math.log(1.0 - u1)) * math.cos(2.0 * math.pi * u2)

    def normal_pair(self) -> tuple[float, float]:
        """Marsaglia's polar method: draw points in the square until one is in the disc."""
        while True:
            x = 2.0 * self.uniform() - 1.0
            y = 2.0 * self.uniform() - 1.0
            r2 = x * x + y * y
            if 0.0 < r2 < 1.0:
                factor = math.sqrt(-2.0 * math.log(r2) / r2)
                return x * factor, y * factor

    def index(self, n: int) -> int:
        return min(int(self.uniform() * n), n - 1)

"""A counter-based random generator for kernels: SplitMix64, seeded per episode and stream.

Every episode derives its own generator from (run seed, episode index, stream), so results
do not depend on how episodes are spread over threads, and seeding costs a few integer
operations (re-seeding numba's global generator per episode is what makes naive kernels
slow). Streams keep the patient's randomness apart from the policy's, so every policy
meets exactly the same simulated patients for a given seed (common random numbers).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .jit_options import NO_CFUNC

__all__ = [
    "STREAM_PATIENT",
    "STREAM_POLICY",
    "STREAM_PERCEPTION",
    "STREAM_TRAIN",
    "STREAM_PAIN",
    "STREAM_EXPLORE",
    "STREAM_ROM",
    "mix64",
    "stream_state",
    "next_u64",
    "next_uniform",
    "uniform_at",
    "next_normal",
    "next_normal_pair",
    "next_index",
]

STREAM_PATIENT = 1
STREAM_POLICY = 2
STREAM_PERCEPTION = 3
STREAM_TRAIN = 4
STREAM_PAIN = 5  # the simulated patient's pain reports: apart, so no other draw moves
STREAM_EXPLORE = 6  # a behaviour policy's exploration: apart, so the patients stay the same
STREAM_ROM = 7  # the robot's ROM measurement error: apart, so no other draw moves

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_S30 = np.uint64(30)
_S27 = np.uint64(27)
_S31 = np.uint64(31)
_S11 = np.uint64(11)
_INV53 = 1.0 / 9007199254740992.0  # 2**-53
_TWO_PI = 6.283185307179586


@njit(cache=True, inline="always", error_model="numpy")
def mix64(z: np.uint64) -> np.uint64:
    """SplitMix64's finaliser: a bijective 64-bit hash."""
    z = (z ^ (z >> _S30)) * _M1
    z = (z ^ (z >> _S27)) * _M2
    return z ^ (z >> _S31)


@njit(cache=True, error_model="numpy", **NO_CFUNC)
def stream_state(seed: np.uint64, episode: np.uint64, stream: np.uint64) -> np.uint64:
    """Initial state of the generator for one episode and stream."""
    h = mix64(seed ^ _GOLDEN)
    h = mix64(h + episode * _GOLDEN)
    return mix64(h + stream)


@njit(cache=True, inline="always", error_model="numpy")
def next_u64(state: np.uint64) -> tuple[np.uint64, np.uint64]:
    """Advance the state; return (new state, 64 random bits)."""
    state = state + _GOLDEN
    return state, mix64(state)


@njit(cache=True, inline="always", error_model="numpy")
def next_uniform(state: np.uint64) -> tuple[np.uint64, float]:
    """A uniform float in [0, 1) with 53 random bits."""
    state, bits = next_u64(state)
    return state, float(bits >> _S11) * _INV53


@njit(cache=True, inline="always", error_model="numpy")
def uniform_at(state: np.uint64, k: int) -> float:
    """The uniform :func:`next_uniform` gives at the (k+1)-th draw from ``state``, without
    drawing the ones before (the generator is a counter: state + (k + 1) x golden)."""
    bits = mix64(state + np.uint64(k + 1) * _GOLDEN)
    return float(bits >> _S11) * _INV53


@njit(cache=True, inline="always", error_model="numpy")
def next_normal(state: np.uint64) -> tuple[np.uint64, float]:
    """A standard normal draw (Box-Muller, one of the pair; two uniforms)."""
    state, u1 = next_uniform(state)
    state, u2 = next_uniform(state)
    return state, np.sqrt(-2.0 * np.log(1.0 - u1)) * np.cos(_TWO_PI * u2)


@njit(cache=True, inline="always", error_model="numpy")
def next_normal_pair(state: np.uint64) -> tuple[np.uint64, float, float]:
    """Two independent standard normals (Marsaglia's polar method: no sin or cos)."""
    while True:
        state, u = next_uniform(state)
        state, v = next_uniform(state)
        x = 2.0 * u - 1.0
        y = 2.0 * v - 1.0
        r2 = x * x + y * y
        if 0.0 < r2 < 1.0:
            factor = np.sqrt(-2.0 * np.log(r2) / r2)
            return state, x * factor, y * factor


@njit(cache=True, inline="always", error_model="numpy")
def next_index(state: np.uint64, n: int) -> tuple[np.uint64, int]:
    """A uniform integer in [0, n)."""
    state, u = next_uniform(state)
    i = int(u * n)
    return state, min(i, n - 1)

"""The range of motion (ROM) of a set under the patient model's declared decline, and the
ROM the robot measures of it.

The decline is an assumption the profile declares (``rom`` in a patient profile;
docs/model.md, "Range of motion"): full up to the onset PE, then linear in the set's true
PE. The measurement error comes from the episode's own STREAM_ROM generator, two uniforms
per set whether or not the set is played (set ``s`` reads the stream's draws ``2s`` and
``2s + 1``), so measuring ROM moves no other random number.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .rng import uniform_at

__all__ = ["true_rom", "measured_rom", "last_rom"]

_TWO_PI = 2.0 * np.pi


@njit(cache=True, inline="always", error_model="numpy")
def true_rom(pe: float, full: float, onset: float, per_pe: float) -> float:
    """The set's ROM in degrees: ``full x (1 - per_pe x max(0, pe - onset))`` (NaN when the
    patient declares no decline: ``full`` is NaN)."""
    return full * (1.0 - per_pe * max(pe - onset, 0.0))


@njit(cache=True, inline="always", error_model="numpy")
def measured_rom(state: np.uint64, s: int, rom: float, sd: float) -> float:
    """What the robot measures of set ``s``'s ROM: ``rom`` plus a Gaussian error of ``sd``
    degrees (Box-Muller on the stream's draws 2s and 2s + 1), never below 0 (NaN stays
    NaN: no ROM model)."""
    u1 = uniform_at(state, 2 * s)
    u2 = uniform_at(state, 2 * s + 1)
    z = np.sqrt(-2.0 * np.log(1.0 - u1)) * np.cos(_TWO_PI * u2)
    measured = rom + sd * z
    return measured if (measured > 0.0) | np.isnan(measured) else 0.0


@njit(cache=True, inline="always", error_model="numpy")
def last_rom(measured: np.ndarray, s: int) -> float:
    """The ROM measured in the latest set before set ``s`` that had one (NaN: none)."""
    for j in range(s - 1, -1, -1):
        if not np.isnan(measured[j]):
            return measured[j]
    return np.nan

"""The pain a simulated patient reports in an answer, as a kernel pain code.

Pain codes (``physio_dsl.schema.safety.PAIN_LEVELS``): -1 nothing was heard (not asked,
a skipped set, an answer read without words), 0 none, 1 mentioned, 2 strong. The draws
come from the episode's own STREAM_PAIN generator, one uniform per set whether or not the
robot asks (set ``s`` reads the stream's draw ``s``), so reports of pain move no other
random number and a set's report does not depend on which sets before it were asked.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .rng import uniform_at

__all__ = ["PAIN_UNHEARD", "PAIN_NONE", "PAIN_MENTIONED", "PAIN_STRONG", "reported_pain"]

PAIN_UNHEARD = -1
PAIN_NONE = 0
PAIN_MENTIONED = 1
PAIN_STRONG = 2


@njit(cache=True, inline="always", error_model="numpy")
def reported_pain(state: np.uint64, s: int, mentioned_rate: float, strong_rate: float) -> int:
    """The pain code the patient's answer after set ``s`` reports: strong with
    probability ``strong_rate``, else mentioned with ``mentioned_rate``, else none."""
    u = uniform_at(state, s)
    code = PAIN_NONE
    if u < strong_rate + mentioned_rate:
        code = PAIN_MENTIONED
    if u < strong_rate:
        code = PAIN_STRONG
    return code

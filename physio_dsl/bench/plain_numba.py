"""The paper's model as a plain hand-written numba kernel: episode returns only.

What a competent user would write for this one session without the DSL: the plan
(18 sets of 10 reps), the Table I patients and the six patterns are constants, episodes
run in parallel (``prange``) and each seeds its own SplitMix64 generator from
(seed, episode), so results do not depend on the number of threads. The policy is random
(or one fixed action, for checking). ``physio bench`` times it against the project's
kernel, like with like.

It imports nothing from ``physio_dsl`` on purpose.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

__all__ = ["TOLERANCES", "PATTERNS", "simulate_returns"]

N_SETS = 18
GOAL = 10
N_ACTIONS = 15  # -70% ... +70% of the goal in 10% steps
NOISE_SD = 0.5

# Each table is written by name; its order gives the codes ``simulate_returns`` takes.
# Table I: PE one rep under / one rep over the baseline, by tolerance.
PE_ANCHORS = {"low": (2.4, 6.0), "average": (1.8, 5.5), "high": (1.3, 4.4)}
TOLERANCES = tuple(PE_ANCHORS)
UNDER_1REP = np.array([under for under, _ in PE_ANCHORS.values()])
OVER_1REP = np.array([over for _, over in PE_ANCHORS.values()])
# Instructed reps per action: max(1, round_half_up(10 x (1 + a))) = 3, 4, ..., 17.
INSTRUCTED = np.array([max(1, int(np.floor(GOAL * (1 + (i - 7) / 10) + 0.5))) for i in range(15)])
# Baseline multiplier per set, by pattern (drastic decline's row is "before the drop").
_s = np.arange(N_SETS) / (N_SETS - 1)
_MULTIPLIERS = {
    "struggling_day": np.full(N_SETS, 0.7),
    "drastic_decline": np.full(N_SETS, 1.0),
    "slow_decline": 1.0 - 0.3 * _s,
    "linear": np.full(N_SETS, 1.0),
    "good_day": np.full(N_SETS, 1.2),
    "linear_increase": 0.9 + 0.3 * _s,
}
PATTERNS = tuple(_MULTIPLIERS)
MULTIPLIER = np.stack(list(_MULTIPLIERS.values()))
DRASTIC_DECLINE = PATTERNS.index("drastic_decline")

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)


@njit(cache=True, inline="always")
def _mix(z: np.uint64) -> np.uint64:
    z = (z ^ (z >> np.uint64(30))) * _M1
    z = (z ^ (z >> np.uint64(27))) * _M2
    return z ^ (z >> np.uint64(31))


@njit(cache=True, inline="always")
def _uniform(state: np.uint64) -> tuple[np.uint64, float]:
    """SplitMix64: the next state and a uniform in [0, 1)."""
    state = state + _GOLDEN
    return state, float(_mix(state) >> np.uint64(11)) * (1.0 / 9007199254740992.0)


@njit(cache=True, parallel=True)
def simulate_returns(
    patient: np.ndarray,
    pattern: np.ndarray,
    seed: int,
    fixed_action: int = -1,
    noise_sd: float = NOISE_SD,
) -> np.ndarray:
    """Total reward of one session per episode.

    ``patient[e]`` indexes :data:`TOLERANCES`, ``pattern[e]`` :data:`PATTERNS`;
    ``fixed_action`` -1 picks uniformly among the 15 actions, 0..14 always that one.
    """
    n = patient.shape[0]
    out = np.empty(n)
    for e in prange(n):
        state = _mix(_mix(np.uint64(seed) ^ _GOLDEN) + np.uint64(e) * _GOLDEN)
        under1 = UNDER_1REP[patient[e]]
        over1 = OVER_1REP[patient[e]]
        k = pattern[e]
        drop = N_SETS + 1
        if k == DRASTIC_DECLINE:
            state, u = _uniform(state)
            drop = 4 + int(u * 12.0)  # uniform over sets 4..15
        total = 0.0
        spare = 0.0
        for s in range(N_SETS):
            # Box-Muller gives two normals per pair of uniforms: use the second next set.
            if s % 2 == 0:
                state, u1 = _uniform(state)
                state, u2 = _uniform(state)
                r = np.sqrt(-2.0 * np.log(1.0 - u1))
                z = r * np.cos(2.0 * np.pi * u2)
                spare = r * np.sin(2.0 * np.pi * u2)
            else:
                z = spare
            mult = MULTIPLIER[k, s] if s + 1 < drop else 0.6
            base = max(0, int(np.floor(GOAL * mult + noise_sd * z + 0.5)))
            if fixed_action >= 0:
                a = fixed_action
            else:
                state, u = _uniform(state)
                a = int(u * N_ACTIONS)
            ins = INSTRUCTED[a]
            # Eq. 1
            if base < 1:
                ach = 1
            elif ins >= base:
                ach = base
            else:
                ach = ins
            d = ins - base
            if d == 0:
                pe = 3.0
            elif d >= 5:
                pe = 10.0
            elif d <= -5:
                pe = 0.0
            elif d > 0:
                pe = over1 + (10.0 - over1) * (d - 1) / 4.0
            else:
                pe = under1 - under1 * (-d - 1) / 4.0
            # Eq. 2
            ratio = ach / max(base, 1)
            if pe < 2.0:
                alpha = 2.0
            elif pe <= 8.0:
                alpha = 3.0
            else:
                alpha = 2.0
            rew = 0.8 * ratio * ratio + 0.2 * (1.0 - (pe - 3.0) ** 2 / alpha)
            total += min(max(rew, -1.0), 1.0)
        out[e] = total
    return out

"""The paper's model as a plain pure-Python gymnasium environment, written by hand.

This is what a competent user would write without the DSL, for this one session only:
18 sets of 10 goal reps (plan ``paper_uniform_10``), the three Table I patients, the six
daily patterns, Eq. 1 and Eq. 2, and the paper's state. No generality, no configuration
files. ``physio bench`` times it as the honest pure-Python baseline; the tests check it
against hand-computed values and, statistically, against the project's simulator.

It imports nothing from ``physio_dsl`` on purpose.
"""

from __future__ import annotations

import math
import random
from collections.abc import Callable
from typing import Any

import gymnasium as gym
from gymnasium import spaces

__all__ = [
    "N_SETS",
    "SETS_PER_BLOCK",
    "GOAL",
    "ACTIONS",
    "TOLERANCES",
    "PATTERNS",
    "PE_ANCHORS",
    "round_half_up",
    "multipliers",
    "baseline_reps",
    "instructed_reps",
    "achieved_reps",
    "pe_score",
    "reward",
    "avg_bin",
    "observation",
    "PlainPhysioEnv",
]

N_SETS = 18
SETS_PER_BLOCK = 3  # the robot asks "How did you find that exercise?" after each block
GOAL = 10
ACTIONS = tuple(i / 10 for i in range(-7, 8))  # -70% ... +70% of the goal, 15 actions
NOISE_SD = 0.5

# Table I: PE when instructed one rep under / one rep over the baseline.
PE_ANCHORS = {"low": (2.4, 6.0), "average": (1.8, 5.5), "high": (1.3, 4.4)}
TOLERANCES = tuple(PE_ANCHORS)  # in this order the state's index 0, 1, 2

N_BINS = 12  # running average of achieved reps, % of goal: 30-39.9, ..., 140-149.9
N_STATES = N_SETS * len(TOLERANCES) * N_BINS  # 648


def round_half_up(x: float) -> int:
    """Round to the nearest integer, halves up (Python's round() rounds halves to even)."""
    return math.floor(x + 0.5)


def _drastic_decline(rng: random.Random) -> list[float]:
    drop = rng.randint(4, 15)  # at goal until this set (1-based), 60% from it on
    return [1.0 if s + 1 < drop else 0.6 for s in range(N_SETS)]


_LAST = N_SETS - 1
# The six daily patterns: baseline reps as a fraction of the goal, set by set.
_CURVES: dict[str, Callable[[random.Random], list[float]]] = {
    "struggling_day": lambda rng: [0.7] * N_SETS,
    "drastic_decline": _drastic_decline,
    "slow_decline": lambda rng: [1.0 - 0.3 * s / _LAST for s in range(N_SETS)],
    "linear": lambda rng: [1.0] * N_SETS,
    "good_day": lambda rng: [1.2] * N_SETS,
    "linear_increase": lambda rng: [0.9 + 0.3 * s / _LAST for s in range(N_SETS)],
}
PATTERNS = tuple(_CURVES)


def multipliers(pattern: str, rng: random.Random) -> list[float]:
    """Baseline reps as a fraction of the goal, set by set, for one session."""
    if pattern not in _CURVES:
        raise ValueError(f"unknown pattern {pattern!r}")
    return _CURVES[pattern](rng)


def baseline_reps(multiplier: float, noise: float) -> int:
    """What the patient can do this set: goal x multiplier plus noise, rounded, at least 0."""
    return max(0, round_half_up(GOAL * multiplier + noise))


def instructed_reps(action: int) -> int:
    """Reps the robot asks for with action index ``action`` (goal x (1 + a), at least 1)."""
    return max(1, round_half_up(GOAL * (1.0 + ACTIONS[action])))


def achieved_reps(instructed: int, baseline: int) -> int:
    """Eq. 1: one rep if the patient can do none, else the baseline capped by the ask."""
    if baseline < 1:
        return 1
    return baseline if instructed >= baseline else instructed


def pe_score(instructed: int, baseline: int, under_1rep: float, over_1rep: float) -> float:
    """Borg CR10 from the rep difference: 3.0 on target, linear to 0 / 10 at 5 reps off."""
    d = instructed - baseline
    if d == 0:
        return 3.0
    if d >= 5:
        return 10.0
    if d <= -5:
        return 0.0
    if d > 0:
        return over_1rep + (10.0 - over_1rep) * (d - 1) / 4
    return under_1rep - under_1rep * (-d - 1) / 4


def reward(achieved: int, baseline: int, pe: float) -> float:
    """Eq. 2, clipped to [-1, 1]."""
    ratio = achieved / max(baseline, 1)
    if pe < 2.0:
        alpha = 2.0
    elif pe <= 8.0:
        alpha = 3.0
    else:
        alpha = 2.0
    r = 0.8 * ratio * ratio + 0.2 * (1.0 - (pe - 3.0) ** 2 / alpha)
    return min(max(r, -1.0), 1.0)


def avg_bin(achieved: list[int]) -> int:
    """Bin of the achieved reps over the last two sets, as % of goal (100% before any)."""
    recent = achieved[-2:]
    pct = 100.0 * sum(recent) / (GOAL * len(recent)) if recent else 100.0
    return min(max(math.floor((pct - 30.0) / 10.0), 0), N_BINS - 1)


def observation(set_index: int, tolerance: int, achieved: list[int]) -> int:
    """The paper's state: set x tolerance x running-average bin (648 codes)."""
    return (set_index * len(TOLERANCES) + tolerance) * N_BINS + avg_bin(achieved)


class PlainPhysioEnv(gym.Env):  # type: ignore[type-arg]
    """One simulated physiotherapy session of 18 sets (the paper's model).

    ## Action Space
    ``Discrete(15)``: adjust the set's 10 goal reps by -70% ... +70% in 10% steps.

    ## Observation Space
    ``Discrete(648)``: (set index x tolerance x running-average bin), the paper's state.

    ## Reward
    Eq. 2 per set: ``0.8 (achieved / baseline)^2 + 0.2 (1 - (PE - 3)^2 / alpha)``.

    ## Episode End
    Terminates after the 18th set. ``info`` has the reps achieved and, after the last set
    of each block (every 3 sets), the PE the patient reports (``"pe"``).

    ``reset(options={"patient": "high", "pattern": "good_day"})`` fixes the patient and
    pattern of that session; otherwise each is drawn uniformly (or taken from the
    constructor's ``patient``/``pattern``).
    """

    metadata: dict[str, Any] = {"render_modes": []}

    def __init__(
        self, patient: str | None = None, pattern: str | None = None, noise_sd: float = NOISE_SD
    ) -> None:
        self.observation_space = spaces.Discrete(N_STATES)
        self.action_space = spaces.Discrete(len(ACTIONS))
        self.patient = patient
        self.pattern = pattern
        self.noise_sd = noise_sd
        self._rng: random.Random | None = None
        self._tolerance = 0
        self._under = self._over = 0.0
        self._mult: list[float] = []
        self._achieved: list[int] = []

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[int, dict[str, Any]]:
        super().reset(seed=seed)
        if seed is not None or self._rng is None:
            self._rng = random.Random(int(self.np_random.integers(2**63)))
        rng = self._rng
        options = options or {}
        patient = options.get("patient") or self.patient or rng.choice(TOLERANCES)
        pattern = options.get("pattern") or self.pattern or rng.choice(PATTERNS)
        self._tolerance = TOLERANCES.index(patient)
        self._under, self._over = PE_ANCHORS[patient]
        self._mult = multipliers(pattern, rng)
        self._achieved = []
        return observation(0, self._tolerance, self._achieved), {
            "patient": patient,
            "pattern": pattern,
        }

    def step(self, action: int) -> tuple[int, float, bool, bool, dict[str, Any]]:
        assert self._rng is not None, "call reset() first"
        s = len(self._achieved)
        base = baseline_reps(self._mult[s], self._rng.gauss(0.0, self.noise_sd))
        ins = instructed_reps(int(action))
        ach = achieved_reps(ins, base)
        pe = pe_score(ins, base, self._under, self._over)
        self._achieved.append(ach)
        info: dict[str, Any] = {"achieved_reps": ach}
        if (s + 1) % SETS_PER_BLOCK == 0:
            info["pe"] = pe  # heard only at the end of each block
        done = s + 1 == N_SETS
        obs = observation(min(s + 1, N_SETS - 1), self._tolerance, self._achieved)
        return obs, reward(ach, base, pe), done, False, info

"""The twin's patient model: the paper's equations, the reward, the state and perception.

Each function follows docs/model.md line by line on the pydantic models (never the compiled
arrays): instructed reps, Eq. 1 (achieved reps), the PE mapping, Eq. 2 generalised to the
declared reward terms, the daily baseline patterns with their noise, the mixed-radix state
code, the feedback schedule, and the robot's perception error.
"""

from __future__ import annotations

import math
from decimal import ROUND_HALF_UP, Decimal

from ..schema import TOLERANCES, ExercisePlan, PatientProfile, PerformancePattern
from ..schema.pattern import (
    ConstantCurve,
    DropCurve,
    LinearCurve,
    PerSetCurve,
    PiecewiseCurve,
    Range,
)
from ..schema.policy import (
    AvgRepsFeature,
    BeliefCapacityFeature,
    LastPEBandFeature,
    LastROMBandFeature,
    LastSessionPEFeature,
    StateFeature,
    StateSpec,
)
from ..schema.reward import ExpressionTerm, PEDeviationTerm, RepsRatioTerm, RewardSpec
from ..schema.sensing import PerceptionSpec
from .expression import eval_expression
from .rng import SplitMix

__all__ = [
    "true_rom",
    "instructed_reps",
    "achieved_reps",
    "pe_score",
    "reward_terms",
    "set_outcome",
    "baselines",
    "state_code",
    "feature_card",
    "n_states",
    "pe_asked",
    "perceive",
]


def instructed_reps(goal: int, action: float) -> int:
    """max(1, goal x (1 + action) rounded half up), in exact decimal arithmetic."""
    exact = Decimal(goal) * (1 + Decimal(str(action)))
    return max(1, int(exact.quantize(Decimal(1), rounding=ROUND_HALF_UP)))


def achieved_reps(instructed: int, baseline: int) -> int:
    """Paper Eq. 1."""
    if baseline < 1:
        return 1
    return baseline if instructed >= baseline else instructed


def pe_score(instructed: int, baseline: int, patient: PatientProfile) -> float:
    """PE from the rep difference (docs/model.md, "Perceived exertion (PE)")."""
    a = patient.pe
    d = instructed - baseline
    n = a.saturation_reps
    if d == 0:
        return a.optimal
    if d >= n:
        return a.maximum
    if d <= -n:
        return a.minimum
    if d > 0:
        return a.over_1rep + (a.maximum - a.over_1rep) * (d - 1) / (n - 1)
    return a.under_1rep - (a.under_1rep - a.minimum) * (-d - 1) / (n - 1)


def true_rom(pe: float, patient: PatientProfile) -> float:
    """The set's range of motion in degrees under the patient's declared decline
    (docs/model.md, "Range of motion"); NaN when the patient declares none."""
    rom = patient.rom
    if rom is None:
        return math.nan
    over = pe - rom.onset_pe if pe > rom.onset_pe else 0.0
    return rom.full_deg * (1.0 - rom.per_pe * over)


def reward_terms(
    reward: RewardSpec,
    achieved: int,
    baseline: int,
    instructed: int,
    goal: int,
    pe: float,
    action: float,
    set_number: int,
    n_sets: int,
    optimal_pe: float,
    rom: float = math.nan,
) -> tuple[float, list[float]]:
    """(clipped total, raw term values) per Eq. 2 generalised to the declared terms."""
    values: list[float] = []
    for term in reward.terms:
        if isinstance(term, RepsRatioTerm):
            values.append((achieved / max(baseline, 1)) ** term.power)
        elif isinstance(term, PEDeviationTerm):
            alpha = term.bands[-1].alpha
            for band in term.bands:
                if band.below is not None and pe < band.below:
                    alpha = band.alpha
                    break
                if band.at_most is not None and pe <= band.at_most:
                    alpha = band.alpha
                    break
                if band.below is None and band.at_most is None:
                    alpha = band.alpha
                    break
            values.append(1.0 - (pe - term.target) ** 2 / alpha)
        elif isinstance(term, ExpressionTerm):
            values.append(
                eval_expression(
                    term.expr,
                    {
                        "achieved": achieved,
                        "baseline": baseline,
                        "instructed": instructed,
                        "goal": goal,
                        "pe": pe,
                        "action": action,
                        "set": set_number,
                        "n_sets": n_sets,
                        "optimal_pe": optimal_pe,
                        "rom": rom,
                    },
                )
            )
    total = sum(t.weight * v for t, v in zip(reward.terms, values, strict=True))
    return min(max(total, reward.clip[0]), reward.clip[1]), values


def set_outcome(
    reward: RewardSpec,
    patient: PatientProfile,
    goal: int,
    baseline: int,
    action: float,
    set_number: int,
    n_sets: int,
    instructed: int | None = None,
) -> tuple[int, int, float, float, list[float]]:
    """One set under adjustment ``action``: (instructed reps, achieved reps, true PE,
    clipped reward, raw reward terms), in the order the kernels compute them.

    ``instructed`` given (the safety limits changed it): the set asks for that many reps
    and ``action`` is what they are as an adjustment of the goal.
    """
    if instructed is None:
        instructed = instructed_reps(goal, action)
    else:
        action = instructed / goal - 1.0
    achieved = achieved_reps(instructed, baseline)
    pe = pe_score(instructed, baseline, patient)
    r, terms = reward_terms(
        reward,
        achieved,
        baseline,
        instructed,
        goal,
        pe,
        action,
        set_number,
        n_sets,
        patient.pe.optimal,
        true_rom(pe, patient),
    )
    return instructed, achieved, pe, r, terms


def _draw(value: float | Range, rng: SplitMix) -> float:
    u = rng.uniform()
    if isinstance(value, Range):
        return value.low + (value.high - value.low) * u
    return float(value)


def _interpolate(knots: list[tuple[float, float]], s: int) -> float:
    if s <= knots[0][0]:
        return knots[0][1]
    if s >= knots[-1][0]:
        return knots[-1][1]
    for (x0, v0), (x1, v1) in zip(knots, knots[1:], strict=False):
        if x0 <= s < x1:
            return v0 + (v1 - v0) * (s - x0) / (x1 - x0)
    return knots[-1][1]


def baselines(
    pattern: PerformancePattern,
    goals: list[int],
    noise_sd: float,
    rng: SplitMix,
    capacity: float = 1.0,
) -> list[int]:
    """One session's baseline reps: round_half_up(goal x multiplier x capacity + noise), at
    least 0 (``capacity``: a course's scale of the day; 1.0 changes nothing)."""
    n = len(goals)
    curve = pattern.curve
    multipliers: list[float]
    if isinstance(curve, ConstantCurve):
        v = _draw(curve.value, rng)
        multipliers = [v] * n
    elif isinstance(curve, LinearCurve):
        start = _draw(curve.start, rng)
        if n == 1:
            multipliers = [start]
        else:
            end = _draw(curve.end, rng)
            multipliers = [start + (end - start) * s / (n - 1) for s in range(n)]
    elif isinstance(curve, PiecewiseCurve):
        knots = [(float(k.set), _draw(k.value, rng)) for k in curve.knots]
        multipliers = [_interpolate(knots, s + 1) for s in range(n)]
    elif isinstance(curve, PerSetCurve):
        multipliers = [_draw(v, rng) for v in curve.values]
    else:
        assert isinstance(curve, DropCurve)
        before = _draw(curve.before, rng)
        after = _draw(curve.after, rng)
        at = curve.at_set
        low, high = (at, at) if isinstance(at, int) else (at.low, at.high)
        drop = low + min(int(rng.uniform() * (high - low + 1)), high - low)
        multipliers = [before if s + 1 < drop else after for s in range(n)]
    noise: list[float] = []
    while len(noise) < n:
        noise.extend(rng.normal_pair())
    out = []
    for g, m, z in zip(goals, multipliers, noise[:n], strict=True):
        x = g * (m * capacity) + noise_sd * z
        out.append(max(0, math.floor(x + 0.5 + 1e-9)))
    return out


def state_code(
    spec: StateSpec,
    plan: ExercisePlan,
    s: int,
    tolerance: str,
    achieved: list[int],
    instructed: list[int],
    last_pe: float | None,
    carried_pe: float | None = None,
    last_rom: float | None = None,
) -> int:
    """Mixed-radix code of the declared features (first feature slowest); ``carried_pe`` is
    the mean PE reported in the patient's last session (None: none carried), ``last_rom`` the
    ROM measured in the latest set that had one (None: none yet)."""
    layout = plan.session_layout()
    goals = plan.goal_per_set()
    code = 0
    for f in spec.features:
        if f.kind == "set":
            value, card = s, plan.n_sets
        elif f.kind == "tolerance":
            value, card = TOLERANCES.index(tolerance), 3
        elif f.kind == "avg_reps":
            assert isinstance(f, AvgRepsFeature)
            recent = list(range(max(0, s - f.window), s))
            pct = (
                sum(100.0 * achieved[j] / goals[j] for j in recent) / len(recent)
                if recent
                else f.start_pct
            )
            value = min(max(math.floor((pct - f.low_pct) / f.bin_pct + 1e-9), 0), f.n_bins - 1)
            card = f.n_bins
        elif f.kind == "last_pe_band":
            assert isinstance(f, LastPEBandFeature)
            card = len(f.edges) + 2
            value = 0 if last_pe is None else 1 + sum(1 for e in f.edges if last_pe >= e)
        elif f.kind == "last_session_pe":
            assert isinstance(f, LastSessionPEFeature)
            card = len(f.edges) + 2
            value = 0 if carried_pe is None else 1 + sum(1 for e in f.edges if carried_pe >= e)
        elif f.kind == "last_rom_band":
            assert isinstance(f, LastROMBandFeature)
            card = len(f.edges) + 2
            value = 0 if last_rom is None else 1 + sum(1 for e in f.edges if last_rom >= e)
        elif f.kind == "last_capped":
            value, card = (0 if s == 0 else int(achieved[s - 1] >= instructed[s - 1])), 2
        elif f.kind == "phase":
            value, card = plan.phases.index(layout[s][0]), 2
        elif f.kind == "exercise":
            codes = plan.exercise_codes()
            value, card = codes.index(layout[s][1]), len(codes)
        elif f.kind == "block":
            value, card = layout[s][2], 2 * len(plan.blocks)
        elif f.kind == "set_in_block":
            value, card = layout[s][3], plan.sets_per_block
        else:
            # belief_capacity needs the cohort's posterior: its reference is the hand
            # computation in tests/learning/test_belief_feature.py, not this twin.
            raise ValueError(f"the twin does not model the {f.kind} feature")
        code = code * card + value
    return code


def perceive(
    spec: PerceptionSpec | None, rng: SplitMix, achieved: int, pe: float, asked: bool
) -> tuple[int, float | None]:
    """(reps observed, PE reported or None) through the declared perception error.

    Draws, in order: a uniform per achieved rep when reps can be missed, one for an extra
    count when one can happen; when asked, one for "not understood" when that can happen
    and a Box-Muller normal when the score has a spread. ``None`` spec: the truth, exactly.
    """
    if spec is None:
        return achieved, (pe if asked else None)
    observed = achieved
    if spec.reps.miss_rate > 0:
        observed -= sum(1 for _ in range(achieved) if rng.uniform() < spec.reps.miss_rate)
    if spec.reps.extra_rate > 0 and rng.uniform() < spec.reps.extra_rate:
        observed += 1
    if not asked:
        return observed, None
    err = spec.pe
    if err.unrecognised_rate > 0 and rng.uniform() < err.unrecognised_rate:
        return observed, None
    reported = pe + err.bias
    if err.sd > 0:
        reported += err.sd * rng.normal()
    if err.round:
        reported = float(math.floor(reported + 0.5 + 1e-9))
    return observed, min(max(reported, 0.0), 10.0)


def feature_card(feature: StateFeature, plan: ExercisePlan) -> int:
    """How many values one declared state feature takes on this plan."""
    if isinstance(feature, AvgRepsFeature):
        return feature.n_bins
    if isinstance(feature, (LastPEBandFeature, LastSessionPEFeature, LastROMBandFeature)):
        return len(feature.edges) + 2
    if isinstance(feature, BeliefCapacityFeature):
        return feature.n_bins
    return {
        "set": plan.n_sets,
        "tolerance": 3,
        "phase": 2,
        "exercise": 3,
        "block": 2 * len(plan.blocks),
        "set_in_block": plan.sets_per_block,
        "last_capped": 2,
    }[feature.kind]


def n_states(spec: StateSpec, plan: ExercisePlan) -> int:
    """The number of state codes: the product of the features' cardinalities."""
    n = 1
    for f in spec.features:
        n *= feature_card(f, plan)
    return n


def pe_asked(plan: ExercisePlan, s: int) -> bool:
    """Whether the robot asks for PE after set ``s`` (0-based), per the plan's feedback
    (the schema's one rule, :meth:`~physio_dsl.schema.plan.ExercisePlan.asks_exertion`)."""
    return plan.asks_exertion()[s]

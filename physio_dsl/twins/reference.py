"""A slow, obviously-correct pure-Python twin of the patient model, reward and session.

It reads the pydantic models directly (not the compiled arrays) and follows the paper's
equations line by line, with its own SplitMix64 in Python integers. Tests compare it with
the numba kernels on random inputs; ``physio bench`` times it, as a plain gymnasium
environment, against the kernels. Nothing here imports numba.
"""

from __future__ import annotations

import ast
import math
from decimal import ROUND_HALF_UP, Decimal
from typing import Any

import gymnasium as gym
from gymnasium import spaces

from ..schema import EXERCISES, TOLERANCES, ExercisePlan, PatientProfile, PerformancePattern
from ..schema.pattern import (
    ConstantCurve,
    DropCurve,
    LinearCurve,
    PerSetCurve,
    PiecewiseCurve,
    Range,
)
from ..schema.policy import ActionSpec, AvgRepsFeature, LastPEBandFeature, StateSpec
from ..schema.reward import ExpressionTerm, PEDeviationTerm, RepsRatioTerm, RewardSpec
from ..schema.sensing import PerceptionSpec

__all__ = [
    "SplitMix",
    "instructed_reps",
    "achieved_reps",
    "pe_score",
    "reward_terms",
    "eval_expression",
    "baselines",
    "state_code",
    "perceive",
    "run_session",
    "ReferenceSessionEnv",
]

MASK = (1 << 64) - 1
GOLDEN = 0x9E3779B97F4A7C15
STREAM_PATIENT, STREAM_POLICY, STREAM_PERCEPTION = 1, 2, 3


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


_FUNCS: dict[str, Any] = {
    "abs": abs,
    "min": min,
    "max": max,
    "sqrt": lambda x: math.sqrt(x) if x > 0 else 0.0,
    "exp": lambda x: math.exp(min(x, 700.0)),
    "log": lambda x: math.log(x) if x > 0 else math.log(1e-12),
    "clip": lambda x, lo, hi: min(max(x, lo), hi),
}


def eval_expression(expr: str, variables: dict[str, float]) -> float:
    """Evaluate a reward expression by walking its syntax tree (independent of the RPN)."""
    names = {**variables, "pi": math.pi, "e": math.e}

    def ev(node: ast.AST) -> float:
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if isinstance(node, ast.Constant):
            assert isinstance(node.value, int | float)
            return float(node.value)
        if isinstance(node, ast.Name):
            return float(names[node.id])
        if isinstance(node, ast.UnaryOp):
            x = ev(node.operand)
            if isinstance(node.op, ast.USub):
                return -x
            if isinstance(node.op, ast.Not):
                return 1.0 if x == 0.0 else 0.0
            return x
        if isinstance(node, ast.BinOp):
            a, b = ev(node.left), ev(node.right)
            if isinstance(node.op, ast.Add):
                return a + b
            if isinstance(node.op, ast.Sub):
                return a - b
            if isinstance(node.op, ast.Mult):
                return a * b
            if isinstance(node.op, ast.Div):
                return 0.0 if b == 0.0 else a / b
            if (a < 0 and b != math.floor(b)) or (a == 0 and b < 0):
                return 0.0
            try:
                value = float(a**b)
            except OverflowError:
                return 0.0
            return value if math.isfinite(value) else 0.0
        if isinstance(node, ast.Compare):
            a, b = ev(node.left), ev(node.comparators[0])
            op = node.ops[0]
            result = {
                ast.Lt: a < b,
                ast.LtE: a <= b,
                ast.Gt: a > b,
                ast.GtE: a >= b,
                ast.Eq: a == b,
                ast.NotEq: a != b,
            }[type(op)]
            return 1.0 if result else 0.0
        if isinstance(node, ast.BoolOp):
            values = [ev(v) != 0.0 for v in node.values]
            ok = all(values) if isinstance(node.op, ast.And) else any(values)
            return 1.0 if ok else 0.0
        if isinstance(node, ast.IfExp):
            return ev(node.body) if ev(node.test) != 0.0 else ev(node.orelse)
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
            return float(_FUNCS[node.func.id](*[ev(a) for a in node.args]))
        raise ValueError(f"unsupported expression node {type(node).__name__}")

    return ev(ast.parse(expr.strip(), mode="eval"))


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
                    },
                )
            )
    total = sum(t.weight * v for t, v in zip(reward.terms, values, strict=True))
    return min(max(total, reward.clip[0]), reward.clip[1]), values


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
    pattern: PerformancePattern, goals: list[int], noise_sd: float, rng: SplitMix
) -> list[int]:
    """One session's baseline reps: round_half_up(goal x multiplier + noise), at least 0."""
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
        x = g * m + noise_sd * z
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
) -> int:
    """Mixed-radix code of the declared features (first feature slowest)."""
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
        elif f.kind == "last_capped":
            value, card = (0 if s == 0 else int(achieved[s - 1] >= instructed[s - 1])), 2
        elif f.kind == "phase":
            value, card = plan.phases.index(layout[s][0]), 2
        elif f.kind == "exercise":
            value, card = EXERCISES.index(layout[s][1]), 3
        elif f.kind == "block":
            value, card = layout[s][2], 2 * len(plan.blocks)
        else:
            value, card = layout[s][3], plan.sets_per_block
        code = code * card + value
    return code


def perceive(
    spec: PerceptionSpec | None, rng: SplitMix, achieved: int, pe: float, asked: bool
) -> tuple[int, float | None]:
    """(reps counted, PE heard or None) through the declared perception error.

    Draws, in order: a uniform per achieved rep when reps can be missed, one for an extra
    count when one can happen; when asked, one for "not understood" when that can happen
    and a Box-Muller normal when the score has a spread. ``None`` spec: the truth, exactly.
    """
    if spec is None:
        return achieved, (pe if asked else None)
    counted = achieved
    if spec.reps.miss_rate > 0:
        counted -= sum(1 for _ in range(achieved) if rng.uniform() < spec.reps.miss_rate)
    if spec.reps.extra_rate > 0 and rng.uniform() < spec.reps.extra_rate:
        counted += 1
    if not asked:
        return counted, None
    err = spec.pe
    if err.unrecognised_rate > 0 and rng.uniform() < err.unrecognised_rate:
        return counted, None
    heard = pe + err.bias
    if err.sd > 0:
        heard += err.sd * rng.normal()
    if err.round:
        heard = float(math.floor(heard + 0.5 + 1e-9))
    return counted, min(max(heard, 0.0), 10.0)


def _nearest(actions: list[float], fraction: float) -> int:
    best = 0
    for i, a in enumerate(actions):
        if abs(a - fraction) < abs(actions[best] - fraction) - 1e-12:
            best = i
    return best


def run_session(
    plan: ExercisePlan,
    patient: PatientProfile,
    pattern: PerformancePattern,
    reward: RewardSpec,
    policy: str,
    seed: int,
    episode: int,
    *,
    state: StateSpec | None = None,
    actions: ActionSpec | None = None,
    noise_sd: float | None = None,
    q_table: Any = None,
    perception: PerceptionSpec | None = None,
) -> list[dict[str, Any]]:
    """Simulate one session in pure Python; one dict per set (the kernel's fields).

    The policy and the state see the reps counted and the PE heard through ``perception``;
    the reward uses the true ones.
    """
    state = state or StateSpec()
    grid = (actions or ActionSpec()).grid()
    goals = plan.goal_per_set()
    n = plan.n_sets
    sd = patient.noise_sd if noise_sd is None else noise_sd
    base = baselines(pattern, goals, sd, SplitMix(seed, episode, STREAM_PATIENT))
    policy_rng = SplitMix(seed, episode, STREAM_POLICY)
    sense_rng = SplitMix(seed, episode, STREAM_PERCEPTION)
    layout = plan.session_layout()
    counted: list[int] = [0] * n
    instructed: list[int] = [0] * n
    last_pe: float | None = None
    heuristic = _nearest(grid, 0.0)
    out = []
    for s in range(n):
        goal = goals[s]
        code = state_code(state, plan, s, patient.tolerance, counted, instructed, last_pe)

        def outcome(
            a: float, s: int = s, goal: int = goal
        ) -> tuple[int, int, float, float, list[float]]:
            ins = instructed_reps(goal, a)
            ach = achieved_reps(ins, base[s])
            pe = pe_score(ins, base[s], patient)
            r, terms = reward_terms(
                reward, ach, base[s], ins, goal, pe, a, s + 1, n, patient.pe.optimal
            )
            return ins, ach, pe, r, terms

        if policy == "fixed":
            a = _nearest(grid, 0.0)
        elif policy == "random":
            a = policy_rng.index(len(grid))
        elif policy == "heuristic":
            a = heuristic
        elif policy == "oracle":
            scores = [outcome(x)[3] for x in grid]
            a = scores.index(max(scores))
        elif policy == "table":
            row = list(q_table[code])
            a = row.index(max(row))
        else:
            raise ValueError(policy)
        ins, ach, pe, r, terms = outcome(grid[a])
        asked = plan.feedback == "after_set" or (
            plan.feedback == "after_block" and layout[s][3] == plan.sets_per_block - 1
        )
        seen, heard = perceive(perception, sense_rng, ach, pe, asked)
        instructed[s], counted[s] = ins, seen
        if heard is not None:
            last_pe = heard
        if seen < ins:
            heuristic = _nearest(grid, seen / goal - 1.0)
        elif heard is not None and heard >= 6.0:
            heuristic = max(heuristic - 1, 0)
        elif heard is not None and heard <= 2.0:
            heuristic = min(heuristic + 1, len(grid) - 1)
        out.append(
            {
                "set": s + 1,
                "goal_reps": goal,
                "action_index": a,
                "action": grid[a],
                "instructed_reps": ins,
                "baseline_reps": base[s],
                "achieved_reps": ach,
                "pe_score": pe,
                "pe_asked": asked,
                "observed_reps": seen,
                "reported_pe": heard,
                "reward": r,
                "terms": terms,
                "state": code,
            }
        )
    return out


class ReferenceSessionEnv(gym.Env):  # type: ignore[type-arg]
    """A plain pure-Python gymnasium environment of the same model (the speed baseline).

    ## Action Space
    ``Discrete(len(actions))``: index into the adjustment grid (-70% ... +70%).

    ## Observation Space
    ``Discrete(n_states)``: the declared state code.

    ## Reward
    The declared reward (default Eq. 2), per set.

    ## Episode End
    After the last set of the plan.
    """

    def __init__(
        self,
        plan: ExercisePlan,
        patients: list[PatientProfile],
        patterns: list[PerformancePattern],
        reward: RewardSpec,
        state: StateSpec | None = None,
        actions: ActionSpec | None = None,
    ) -> None:
        self.plan = plan
        self.patients = patients
        self.patterns = patterns
        self.reward_spec = reward
        self.spec_state = state or StateSpec()
        self.grid = (actions or ActionSpec()).grid()
        self.goals = plan.goal_per_set()
        n_states = 1
        for f in self.spec_state.features:
            n_states *= _card(f, plan)
        self.observation_space = spaces.Discrete(n_states)
        self.action_space = spaces.Discrete(len(self.grid))
        self._episode = 0
        self._seed = 0

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[int, dict[str, Any]]:
        super().reset(seed=seed)
        if seed is not None:
            self._seed = seed
            self._episode = 0
        pick = SplitMix(self._seed, self._episode, 4)
        self.patient = self.patients[pick.index(len(self.patients))]
        pattern = self.patterns[pick.index(len(self.patterns))]
        self.base = baselines(
            pattern,
            self.goals,
            self.patient.noise_sd,
            SplitMix(self._seed, self._episode, STREAM_PATIENT),
        )
        self._episode += 1
        self.t = 0
        self.achieved = [0] * self.plan.n_sets
        self.instructed = [0] * self.plan.n_sets
        self.last_pe: float | None = None
        return self._obs(), {}

    def _obs(self) -> int:
        t = min(self.t, self.plan.n_sets - 1)
        return state_code(
            self.spec_state,
            self.plan,
            t,
            self.patient.tolerance,
            self.achieved,
            self.instructed,
            self.last_pe,
        )

    def step(self, action: int) -> tuple[int, float, bool, bool, dict[str, Any]]:
        s = self.t
        goal = self.goals[s]
        ins = instructed_reps(goal, self.grid[int(action)])
        ach = achieved_reps(ins, self.base[s])
        pe = pe_score(ins, self.base[s], self.patient)
        r, _ = reward_terms(
            self.reward_spec,
            ach,
            self.base[s],
            ins,
            goal,
            pe,
            self.grid[int(action)],
            s + 1,
            self.plan.n_sets,
            self.patient.pe.optimal,
        )
        self.instructed[s], self.achieved[s] = ins, ach
        if self.plan.feedback == "after_set" or (
            self.plan.feedback == "after_block" and (s + 1) % self.plan.sets_per_block == 0
        ):
            self.last_pe = pe
        self.t += 1
        done = self.t >= self.plan.n_sets
        return self._obs(), r, done, False, {}


def _card(f: Any, plan: ExercisePlan) -> int:
    return {
        "set": plan.n_sets,
        "tolerance": 3,
        "phase": 2,
        "exercise": 3,
        "block": 2 * len(plan.blocks),
        "set_in_block": plan.sets_per_block,
        "last_capped": 2,
    }.get(f.kind) or (f.n_bins if f.kind == "avg_reps" else len(f.edges) + 2)

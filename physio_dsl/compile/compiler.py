"""Compile validated models into the arrays the kernels run on (the only such bridge)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from types import ModuleType
from typing import TypeVar

import numpy as np

from ..errors import PhysioError
from ..schema import MODES, TOLERANCES, ExercisePlan, PatientProfile, PerformancePattern
from ..schema.expression import VARIABLE_INDEX, Op, compile_expression
from ..schema.pattern import (
    ConstantCurve,
    DropCurve,
    LinearCurve,
    Multiplier,
    PerSetCurve,
    PiecewiseCurve,
    Range,
)
from ..schema.policy import (
    ActionSpec,
    AvgRepsFeature,
    BeliefCapacityFeature,
    LastCappedFeature,
    LastPEBandFeature,
    LastROMBandFeature,
    LastSessionPEFeature,
    StateSpec,
)
from ..schema.reward import ExpressionTerm, RewardSpec
from ..schema.safety import PAIN_LEVELS, SafetySpec, change_of
from ..schema.sensing import PerceptionSpec
from .arrays import (
    CURVE,
    DROP,
    NO_HYPOTHESES,
    NO_SAFETY,
    PAIN_ACTIONS,
    PAIN_NEVER,
    PERFECT_PERCEPTION,
    CohortArrays,
    PerceptionArrays,
    RewardArrays,
    SafetyArrays,
    SessionArrays,
    StateArrays,
)
from .codegen import KernelSwitches, RewardProgram, load_kernels, reward_program
from .hypotheses import enumerate_hypotheses
from .tables import POLICY_CODES

__all__ = [
    "compile_session",
    "compile_cohort",
    "compile_reward",
    "compile_state",
    "compile_actions",
    "compile_perception",
    "compile_safety",
    "CompiledModel",
    "compile_model",
]

_i64 = np.int64
_f64 = np.float64


def compile_session(plan: ExercisePlan) -> SessionArrays:
    """The plan's session as per-set arrays."""
    layout = plan.session_layout()
    codes = plan.exercise_codes()
    n_blocks = 2 * len(plan.blocks)
    return SessionArrays(
        n_sets=plan.n_sets,
        goal=np.array(plan.goal_per_set(), dtype=_i64),
        pct_of_goal=100.0 / np.array(plan.goal_per_set(), dtype=_f64),
        phase=np.array([plan.phases.index(m) for m, _, _, _ in layout], dtype=_i64),
        mode=np.array([MODES.index(m) for m, _, _, _ in layout], dtype=_i64),
        exercise=np.array([codes.index(e) for _, e, _, _ in layout], dtype=_i64),
        block=np.array([b for _, _, b, _ in layout], dtype=_i64),
        set_in_block=np.array([s for _, _, _, s in layout], dtype=_i64),
        ask_pe=np.array(plan.asks_exertion(), dtype=_i64),
        n_blocks=n_blocks,
        sets_per_block=plan.sets_per_block,
    )


def _bounds(value: Multiplier) -> tuple[float, float]:
    if isinstance(value, Range):
        return value.low, value.high
    return float(value), float(value)


def _pattern_knots(
    pattern: PerformancePattern, n_sets: int
) -> tuple[int, list[tuple[float, float, float]], int, int]:
    """(kind, [(set, low, high)], drop_low, drop_high) of one pattern."""
    curve = pattern.curve
    if isinstance(curve, ConstantCurve):
        return CURVE, [(1.0, *_bounds(curve.value))], 0, 0
    if isinstance(curve, LinearCurve):
        if n_sets == 1:
            return CURVE, [(1.0, *_bounds(curve.start))], 0, 0
        return CURVE, [(1.0, *_bounds(curve.start)), (float(n_sets), *_bounds(curve.end))], 0, 0
    if isinstance(curve, PiecewiseCurve):
        return CURVE, [(float(k.set), *_bounds(k.value)) for k in curve.knots], 0, 0
    if isinstance(curve, PerSetCurve):
        return CURVE, [(float(i + 1), v, v) for i, v in enumerate(curve.values)], 0, 0
    if isinstance(curve, DropCurve):
        at = curve.at_set
        low, high = (at, at) if isinstance(at, int) else (at.low, at.high)
        return DROP, [(0.0, *_bounds(curve.before)), (0.0, *_bounds(curve.after))], low, high
    raise TypeError(f"unknown curve {type(curve).__name__}")  # pragma: no cover


def compile_cohort(
    patients: Sequence[PatientProfile],
    patterns: Sequence[PerformancePattern],
    n_sets: int,
    noise_sd: float | None = None,
) -> CohortArrays:
    """Patients and patterns as arrays; ``noise_sd`` overrides every patient's noise."""
    if not patients or not patterns:
        raise ValueError("a cohort needs at least one patient and one pattern")
    compiled = [_pattern_knots(p, n_sets) for p in patterns]
    m = max(len(knots) for _, knots, _, _ in compiled)
    k = len(patterns)
    knot_set = np.zeros((k, m), dtype=_f64)
    knot_low = np.zeros((k, m), dtype=_f64)
    knot_high = np.zeros((k, m), dtype=_f64)
    for i, (_, knots, _, _) in enumerate(compiled):
        for j, (s, lo, hi) in enumerate(knots):
            knot_set[i, j], knot_low[i, j], knot_high[i, j] = s, lo, hi
    return CohortArrays(
        tolerance=np.array([TOLERANCES.index(p.tolerance) for p in patients], dtype=_i64),
        pe_under1=np.array([p.pe.under_1rep for p in patients], dtype=_f64),
        pe_over1=np.array([p.pe.over_1rep for p in patients], dtype=_f64),
        pe_saturation=np.array([p.pe.saturation_reps for p in patients], dtype=_f64),
        pe_optimal=np.array([p.pe.optimal for p in patients], dtype=_f64),
        pe_min=np.array([p.pe.minimum for p in patients], dtype=_f64),
        pe_max=np.array([p.pe.maximum for p in patients], dtype=_f64),
        noise_sd=np.array(
            [p.noise_sd if noise_sd is None else noise_sd for p in patients], dtype=_f64
        ),
        pattern_kind=np.array([c[0] for c in compiled], dtype=_i64),
        n_knots=np.array([len(c[1]) for c in compiled], dtype=_i64),
        knot_set=knot_set,
        knot_low=knot_low,
        knot_high=knot_high,
        drop_low=np.array([c[2] for c in compiled], dtype=_i64),
        drop_high=np.array([c[3] for c in compiled], dtype=_i64),
        pain_mentioned=np.array(
            [0.0 if p.pain is None else p.pain.mentioned_rate for p in patients], dtype=_f64
        ),
        pain_strong=np.array(
            [0.0 if p.pain is None else p.pain.strong_rate for p in patients], dtype=_f64
        ),
        rom_full=np.array([np.nan if p.rom is None else p.rom.full_deg for p in patients]),
        rom_onset=np.array([10.0 if p.rom is None else p.rom.onset_pe for p in patients]),
        rom_per_pe=np.array([0.0 if p.rom is None else p.rom.per_pe for p in patients]),
        rom_sd=np.array([0.0 if p.rom is None else p.rom.measure_sd_deg for p in patients]),
    )


def compile_reward(reward: RewardSpec, program: RewardProgram | None = None) -> RewardArrays:
    """A reward's numbers; its formula is the generated source of :func:`reward_program`."""
    program = program or reward_program(reward)
    return RewardArrays(
        params=np.array(program.params, dtype=_f64),
        clip_low=float(reward.clip[0]),
        clip_high=float(reward.clip[1]),
        n_terms=len(reward.terms),
    )


_F = TypeVar("_F")


def _declared(spec: StateSpec, feature: type[_F]) -> _F | None:
    """The spec's feature of that class, or None."""
    return next((f for f in spec.features if isinstance(f, feature)), None)


def compile_state(spec: StateSpec, session: SessionArrays, cohort: CohortArrays) -> StateArrays:
    """State features as codes with mixed-radix strides (the first feature varies slowest);
    ``belief_capacity`` reasons over ``cohort``'s patterns.

    Each feature's class says what it is (``code``, ``cardinality``, ``dynamic``; the
    registry in :mod:`physio_dsl.schema.policy`); the digits of the features that are not
    dynamic are summed here into ``static_code``, the others get their stride and settings.
    """
    cards = [f.cardinality(session) for f in spec.features]
    strides = [1] * len(cards)
    for i in range(len(cards) - 2, -1, -1):
        strides[i] = strides[i + 1] * cards[i + 1]
    n_states = 1
    for c in cards:
        n_states *= c
    static = np.zeros((len(TOLERANCES), session.n_sets), dtype=_i64)
    stride_of: dict[type, int] = {}
    for f, stride in zip(spec.features, strides, strict=True):
        stride_of[type(f)] = stride
        if not f.dynamic:
            for tol in range(len(TOLERANCES)):
                static[tol] += [stride * f.digit(session, tol, s) for s in range(session.n_sets)]
    avg = _declared(spec, AvgRepsFeature)
    pe = _declared(spec, LastPEBandFeature)
    belief = _declared(spec, BeliefCapacityFeature)
    carried = _declared(spec, LastSessionPEFeature)
    rom = _declared(spec, LastROMBandFeature)
    return StateArrays(
        kind=np.array([f.code for f in spec.features], dtype=_i64),
        card=np.array(cards, dtype=_i64),
        stride=np.array(strides, dtype=_i64),
        n_states=n_states,
        static_code=static,
        avg_stride=stride_of.get(AvgRepsFeature, 0),
        pe_stride=stride_of.get(LastPEBandFeature, 0),
        capped_stride=stride_of.get(LastCappedFeature, 0),
        avg_window=avg.window if avg is not None else 1,
        avg_low=avg.low_pct if avg is not None else 0.0,
        avg_bin=avg.bin_pct if avg is not None else 1.0,
        avg_n_bins=avg.n_bins if avg is not None else 1,
        avg_start=avg.start_pct if avg is not None else 0.0,
        pe_edges=np.array(pe.edges if pe is not None else [3.0], dtype=_f64),
        belief_stride=stride_of.get(BeliefCapacityFeature, 0),
        belief_low=belief.low_pct if belief is not None else 0.0,
        belief_bin=belief.bin_pct if belief is not None else 1.0,
        belief_n_bins=belief.n_bins if belief is not None else 1,
        hypotheses=(
            enumerate_hypotheses(cohort, belief.knot_grid) if belief is not None else NO_HYPOTHESES
        ),
        carried_stride=stride_of.get(LastSessionPEFeature, 0),
        carried_edges=np.array(carried.edges if carried is not None else [3.0], dtype=_f64),
        rom_stride=stride_of.get(LastROMBandFeature, 0),
        rom_edges=np.array(rom.edges if rom is not None else [90.0], dtype=_f64),
    )


def compile_actions(spec: ActionSpec) -> np.ndarray:
    """The action grid as fractions of goal, increasing."""
    return np.array(spec.grid(), dtype=_f64)


def compile_perception(spec: PerceptionSpec | None) -> PerceptionArrays:
    """The declared perception error as scalars; None is perfect and exact perception."""
    if spec is None:
        return PERFECT_PERCEPTION
    return PerceptionArrays(
        miss_rate=float(spec.reps.miss_rate),
        extra_rate=float(spec.reps.extra_rate),
        pe_bias=float(spec.pe.bias),
        pe_sd=float(spec.pe.sd),
        pe_round=1 if spec.pe.round else 0,
        unrecognised_rate=float(spec.pe.unrecognised_rate),
    )


def compile_safety(spec: SafetySpec | None) -> SafetyArrays:
    """The plan's safety limits as scalars; None: no limits (the shield is a no-op)."""
    if spec is None:
        return NO_SAFETY
    inc_reps, inc_frac = (
        change_of(spec.max_increase) if spec.max_increase is not None else (-1, -1.0)
    )
    dec_reps, dec_frac = (
        change_of(spec.max_decrease) if spec.max_decrease is not None else (-1, -1.0)
    )
    ease = spec.ease_off_after
    stop = spec.max_sets_at_high_pe
    return SafetyArrays(
        enabled=1,
        min_reps=int(spec.min_reps or 1),
        min_declared=0 if spec.min_reps is None else 1,
        max_reps=int(spec.max_reps or NO_SAFETY.max_reps),
        inc_reps=int(inc_reps),
        inc_frac=float(inc_frac),
        dec_reps=int(dec_reps),
        dec_frac=float(dec_frac),
        high_pe=np.inf if spec.stop_if_pe_at_least is None else float(spec.stop_if_pe_at_least),
        high_pe_ends_block=1 if spec.on_high_pe == "end_block" else 0,
        ease_frac=0.0 if ease is None else float(ease.below_percent) / 100.0,
        ease_sets=0 if ease is None else int(ease.sets),
        stop_pe=np.inf if stop is None else float(stop.pe_at_least),
        stop_sets=0 if stop is None else int(stop.sets),
        pain_at=PAIN_NEVER if spec.stop_if_pain is None else PAIN_LEVELS.index(spec.stop_if_pain),
        pain_action=PAIN_ACTIONS.index(spec.pain_action),
    )


@dataclass(frozen=True)
class CompiledModel:
    """Everything a kernel needs for one plan, cohort, reward, state and action set."""

    session: SessionArrays
    cohort: CohortArrays
    reward: RewardArrays
    state: StateArrays
    actions: np.ndarray
    patient_ids: tuple[str, ...]
    pattern_ids: tuple[str, ...]
    tolerances: tuple[str, ...]
    term_names: tuple[str, ...]
    feature_names: tuple[str, ...]
    exercise_names: tuple[str, ...]  # exercise id by code (session.exercise)
    perception: PerceptionArrays = PERFECT_PERCEPTION
    safety: SafetyArrays = NO_SAFETY
    reward_source: str = ""  # the generated reward_terms function (compile.codegen)
    # The plan's declared exploration (epsilon; 0: none): a constant of the generated kernels.
    explore: float = 0.0

    @property
    def hears_pain(self) -> bool:
        """True when the answers' pain matters: a patient reports pain, or the plan's
        ``stop_if_pain`` acts on it (the records then have a ``pain`` column)."""
        cohort = self.cohort
        reports = bool(np.any(cohort.pain_mentioned > 0) or np.any(cohort.pain_strong > 0))
        return reports or self.safety.pain_at != PAIN_NEVER

    @property
    def measures_rom(self) -> bool:
        """True when a set has a range of motion: a patient declares a ROM decline, or the
        state reads the last one (``last_rom_band``; the records then have a ``rom``
        column)."""
        declared = bool(np.any(~np.isnan(self.cohort.rom_full)))
        return declared or self.state.rom_stride != 0

    @property
    def perceives_with_error(self) -> bool:
        """True when the robot's perception can differ from the truth by more than the
        declared PE bias: a miss, an extra count, an unrecognised answer, a spread or a
        rounding (otherwise the kernels draw nothing for it)."""
        p = self.perception
        rates = (p.miss_rate, p.extra_rate, p.unrecognised_rate, p.pe_sd)
        return any(r != 0.0 for r in rates) or p.pe_round != 0

    def kernels(self, policy: int | None = None) -> ModuleType:
        """This model's compiled kernel module (generated, cached on disk; imports numba)
        for the batch drivers to run built-in ``policy`` (a POLICY_CODES code; the oracle
        and the belief policy plan with the model, each in a module of its own)."""
        switches = KernelSwitches(
            safety=self.safety.enabled == 1,
            belief=self.state.belief_stride != 0,
            carry=self.state.carried_stride != 0,
            oracle=policy == POLICY_CODES["oracle"],
            planner=policy == POLICY_CODES["belief"],
            pain=self.hears_pain,
            rom=self.measures_rom,
            explore=self.explore,
            perception=self.perceives_with_error,
        )
        return load_kernels(self.reward_source, switches)


def _check_rom_reward(reward: RewardSpec, patients: Sequence[PatientProfile]) -> None:
    """A reward that reads ``rom`` needs every patient to declare a ROM decline (without
    one the set has no ROM and the reward would be NaN)."""
    rom_slot = VARIABLE_INDEX["rom"]
    reads = [
        t.name
        for t in reward.terms
        if isinstance(t, ExpressionTerm)
        and any(op == Op.VAR and int(arg) == rom_slot for op, arg in compile_expression(t.expr))
    ]
    missing = [p.id for p in patients if p.rom is None]
    if reads and missing:
        raise PhysioError(
            f"reward {reward.id!r}: term {reads[0]!r} reads rom, but patient {missing[0]!r} "
            "declares no ROM decline (add 'rom: {}' to the profile for the default; "
            'docs/model.md, "Range of motion")'
        )


def compile_model(
    plan: ExercisePlan,
    patients: Sequence[PatientProfile],
    patterns: Sequence[PerformancePattern],
    reward: RewardSpec,
    state: StateSpec | None = None,
    actions: ActionSpec | None = None,
    noise_sd: float | None = None,
    perception: PerceptionSpec | None = None,
) -> CompiledModel:
    """Compile a plan with its cohort, reward, state, actions and the robot's perception."""
    state = state or StateSpec()
    actions = actions or ActionSpec()
    session = compile_session(plan)
    cohort = compile_cohort(patients, patterns, plan.n_sets, noise_sd)
    program = reward_program(reward)
    _check_rom_reward(reward, patients)
    return CompiledModel(
        session=session,
        cohort=cohort,
        reward=compile_reward(reward, program),
        state=compile_state(state, session, cohort),
        actions=compile_actions(actions),
        patient_ids=tuple(p.id for p in patients),
        pattern_ids=tuple(p.id for p in patterns),
        tolerances=tuple(p.tolerance for p in patients),
        term_names=tuple(t.name for t in reward.terms),
        feature_names=tuple(f.kind for f in state.features),
        exercise_names=plan.exercise_codes(),
        perception=compile_perception(perception),
        safety=compile_safety(plan.safety),
        reward_source=program.source,
        explore=0.0 if plan.explore is None else float(plan.explore.epsilon),
    )

"""Property: whatever a policy asks, no instructed set breaks the plan's safety limits.

Hypothesis draws plans, cohorts (patients who report pain at random rates) and limits;
random and adversarial policies (always the largest adjustment, always the smallest,
alternating) play them in the batch kernel, and every set is checked against the limits
as the plan schema states them, from the logged records alone. Over the examples at least
1,000,000 sets are checked, and ``stop_if_pain`` is seen acting with each ``on_pain``.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from physio_dsl.compile import compile_model
from physio_dsl.schema import ExercisePlan, StateSpec, paper_reward
from physio_dsl.schema.patient import PainReports
from physio_dsl.sim.simulate import cell_indices, simulate

from .randomized import random_case, random_pain

EPISODES = 2000  # per (policy, cell batch); with the examples below: > 1,000,000 sets
EXAMPLES = 30
STATE = StateSpec(features=[{"kind": "set"}])
CHECKED = {"sets": 0}
PAIN_ACTED = {"stop": 0, "end_block": 0, "rest": 0}  # sets after pain that the rule bound
LEVEL = {"mentioned": 1, "strong": 2}  # the logged pain codes (-1 none heard, 0 none)

changes = st.one_of(st.integers(0, 6), st.integers(0, 150).map(lambda p: f"{p}%"))


@st.composite
def limits(draw: st.DrawFn, asks: bool) -> dict[str, object]:
    out: dict[str, object] = {}
    low = draw(st.none() | st.integers(1, 8))
    if low is not None:
        out["min_reps"] = low
    high = draw(st.none() | st.integers(low or 1, 20))
    if high is not None:
        out["max_reps"] = high
    for key, most in (("max_increase", 150), ("max_decrease", 100)):
        value = draw(st.none() | st.integers(0, 6) | st.integers(0, most).map(lambda p: f"{p}%"))
        if value is not None:
            out[key] = value
    if asks and draw(st.booleans()):
        out["stop_if_pe_at_least"] = draw(st.floats(1.0, 10.0).map(lambda x: round(x, 1)))
        out["on_high_pe"] = draw(st.sampled_from(["rest", "end_block"]))
    if draw(st.booleans()):
        out["ease_off_after"] = {
            "below_percent": draw(st.integers(20, 100)),
            "sets": draw(st.integers(1, 3)),
        }
    if asks and draw(st.booleans()):
        out["max_sets_at_high_pe"] = {
            "pe_at_least": draw(st.floats(1.0, 10.0).map(lambda x: round(x, 1))),
            "sets": draw(st.integers(1, 4)),
        }
    if asks and draw(st.booleans()):
        out["stop_if_pain"] = draw(st.sampled_from(["mentioned", "strong"]))
        action = draw(st.sampled_from(["rest", "end_block", None, "stop"]))
        if action is not None:
            out["on_pain"] = action
    return out


def _case(seed: int, safety: dict[str, object]) -> tuple[dict[str, object], ExercisePlan]:
    case = random_case(seed)
    plan: ExercisePlan = case["plan"]  # type: ignore[assignment]
    data = plan.model_dump()
    data["safety"] = safety
    # Every patient reports pain now and then (one compiled kernel for every example).
    case["patients"] = [
        p.model_copy(update={"pain": PainReports(**random_pain(seed * 31 + i))})  # type: ignore[arg-type]
        for i, p in enumerate(case["patients"])  # type: ignore[arg-type]
    ]
    return case, ExercisePlan.model_validate(data)


@st.composite
def cases(draw: st.DrawFn) -> tuple[dict[str, object], ExercisePlan]:
    seed = draw(st.integers(0, 10_000))
    feedback = random_case(seed)["plan"].feedback  # type: ignore[attr-defined]
    return _case(seed, draw(limits(feedback != "never")))


# Each on_pain on plans that ask after every set (random_case 19, 30 and 33: 24, 18 and 24
# sets, three sets a block), beside the drawn examples, so that every action is exercised
# whatever hypothesis draws; with other limits on top in the last ones.
PINNED = [
    (19, {"stop_if_pain": "strong"}),
    (30, {"stop_if_pain": "mentioned", "on_pain": "end_block"}),
    (33, {"stop_if_pain": "mentioned", "on_pain": "rest", "max_increase": 2}),
    (30, {"stop_if_pain": "strong", "on_pain": "rest", "min_reps": 3, "max_reps": 9}),
    (19, {"stop_if_pain": "mentioned", "on_pain": "end_block", "stop_if_pe_at_least": 7}),
]


def _bound(base: int, change: int | str, sign: int) -> int:
    if isinstance(change, int):
        return base + sign * change
    value = base * (1.0 + sign * float(change.rstrip("%")) / 100.0)
    return math.floor(value + 1e-9) if sign > 0 else math.ceil(value - 1e-9)


def _carried(reps: int, goal_from: int, goal_to: int) -> int:
    return reps if goal_from == goal_to else math.floor(reps * goal_to / goal_from + 0.5)


def _check_session(plan: ExercisePlan, ins, obs, heard, pain) -> None:
    """Every set of one session against the limits (``heard``: NaN where nothing heard;
    ``pain``: the pain code heard, -1 none heard, 0 none, 1 mentioned, 2 strong)."""
    lim = plan.safety
    assert lim is not None
    goals = plan.goal_per_set()
    blocks = [b for _, _, b, _ in plan.session_layout()]
    low = lim.min_reps or 1
    high_pe_sets = 0
    block_ended = False
    hurt_at = LEVEL.get(lim.stop_if_pain or "", 3)  # no pain code reaches 3
    on_pain = lim.on_pain or "stop"  # the schema's default
    hurt_before = False  # pain at the level heard after an earlier set
    hurt_in_block = False
    for s in range(len(ins)):
        where = (s, list(ins), list(obs), list(heard), list(pain), lim)
        if s > 0 and blocks[s] != blocks[s - 1]:
            block_ended = False
            hurt_in_block = False
        if ins[s] == 0:
            assert pain[s] == -1, where  # a skipped set has no answer
        if on_pain == "stop" and hurt_before:
            assert ins[s] == 0, where  # the session stopped on pain
            PAIN_ACTED["stop"] += 1
            continue
        if on_pain == "end_block" and hurt_in_block:
            assert ins[s] == 0, where  # the block ended on pain
            PAIN_ACTED["end_block"] += 1
            continue
        stop = lim.max_sets_at_high_pe
        if stop is not None and high_pe_sets >= stop.sets:
            assert ins[s] == 0, where  # the session stopped
            continue
        if block_ended:
            assert ins[s] == 0, where  # the block ended on a high exertion
            continue
        assert ins[s] > 0, where
        assert low <= ins[s], where
        if lim.max_reps is not None:
            assert ins[s] <= lim.max_reps, where
        played = [t for t in range(s) if ins[t] > 0]
        ease = lim.ease_off_after
        eased = False  # an easing rule applies: it may go below max_decrease
        if ease is not None and s >= ease.sets:
            window = range(s - ease.sets, s)
            if all(ins[t] > 0 and obs[t] < ease.below_percent / 100 * ins[t] for t in window):
                eased = True
                cap = _carried(obs[s - 1], goals[s - 1], goals[s])
                assert ins[s] <= max(cap, low), where
        if played:
            base = _carried(ins[played[-1]], goals[played[-1]], goals[s])
            if lim.max_increase is not None:
                assert ins[s] <= max(_bound(base, lim.max_increase, +1), low), where
            rest = lim.stop_if_pe_at_least is not None and lim.on_high_pe != "end_block"
            if rest and heard[s - 1] >= lim.stop_if_pe_at_least:
                eased = True
                assert ins[s] <= max(base, low), where
            if on_pain == "rest" and pain[s - 1] >= hurt_at:
                eased = True
                assert ins[s] <= max(base, low), where  # a rest after pain: no increase
                PAIN_ACTED["rest"] += 1
            if lim.max_decrease is not None and not eased:
                down = _bound(base, lim.max_decrease, -1)
                assert ins[s] >= min(down, lim.max_reps or down), where
        if stop is not None and heard[s] >= stop.pe_at_least:
            high_pe_sets += 1
        threshold = lim.stop_if_pe_at_least
        if threshold is not None and lim.on_high_pe == "end_block" and heard[s] >= threshold:
            block_ended = True
        if pain[s] >= hurt_at:
            hurt_before = hurt_in_block = True


def _policies(model) -> dict[str, np.ndarray | None]:
    n_states, n_actions = model.state.n_states, model.actions.shape[0]
    top = np.zeros((n_states, n_actions))
    top[:, -1] = 1.0
    bottom = np.zeros((n_states, n_actions))
    bottom[:, 0] = 1.0
    alternate = np.zeros((n_states, n_actions))
    alternate[0::2, -1] = 1.0  # the state is the set: largest on odd sets, smallest on even
    alternate[1::2, 0] = 1.0
    return {"random": None, "max": top, "min": bottom, "alternate": alternate}


@settings(
    max_examples=EXAMPLES,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
@given(cases())
@example(_case(*PINNED[0]))
@example(_case(*PINNED[1]))
@example(_case(*PINNED[2]))
@example(_case(*PINNED[3]))
@example(_case(*PINNED[4]))
def test_no_instructed_set_breaks_the_limits(jit, drawn) -> None:
    case, plan = drawn
    model = compile_model(plan, case["patients"], case["patterns"], paper_reward(), state=STATE)
    pi, ki = cell_indices(
        model, EPISODES // max(1, len(model.patient_ids) * len(model.pattern_ids)) + 1
    )
    for name, table in _policies(model).items():
        result = simulate(
            model, "table" if table is not None else name, pi, ki, seed=1, q_table=table
        )
        for e in range(result.n_episodes):
            _check_session(
                plan, result.instructed[e], result.observed[e], result.reported[e], result.pain[e]
            )
        CHECKED["sets"] += int(result.instructed.size)


def test_the_property_covered_a_million_sets() -> None:
    # Runs after the property (file order): the examples above must add up.
    assert CHECKED["sets"] >= 1_000_000, CHECKED
    # stop_if_pain was exercised: sets after pain that each action had to hold.
    assert min(PAIN_ACTED.values()) >= 1_000, PAIN_ACTED
    print(f"\nsafety property: {CHECKED['sets']:,} sets checked, 0 outside the limits")
    print(f"stop_if_pain bound sets after pain, per on_pain: {PAIN_ACTED}")

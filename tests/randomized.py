"""Random but valid plans, cohorts, rewards, state specs and action sets for twin tests."""

from __future__ import annotations

import random

from physio_dsl.schema import (
    ExercisePlan,
    PatientProfile,
    PerceptionSpec,
    PerformancePattern,
    RewardSpec,
)
from physio_dsl.schema.policy import ActionSpec, StateSpec

EXPRESSIONS = [
    "-max(pe - 6, 0) / 4",
    "(achieved / max(baseline, 1)) ** 1.5 if pe <= 8 else -1",
    "clip(1 - abs(instructed - baseline) / 5, -1, 1)",
    "sqrt(achieved) - log(goal) + exp(-abs(action))",
    "(set / n_sets) * (pe > optimal_pe and achieved == instructed)",
    "min(achieved, goal) / goal - 0.1 * (not (pe < 2 or pe > 6))",
    "(-2) ** action + 0 / (baseline - baseline)",
]


def _mult(rng: random.Random) -> object:
    if rng.random() < 0.4:
        lo = rng.uniform(0.3, 1.3)
        return {"low": round(lo, 3), "high": round(lo + rng.uniform(0, 0.4), 3)}
    return round(rng.uniform(0.3, 1.5), 3)


def random_safety(seed: int, feedback: str) -> dict[str, object]:
    """Random safety limits (each rule declared about half the time), valid for ``feedback``."""
    rng = random.Random(seed)
    out: dict[str, object] = {}

    def maybe() -> bool:
        return rng.random() < 0.5

    if maybe():
        out["min_reps"] = rng.randint(1, 6)
    if maybe():
        out["max_reps"] = rng.randint(int(out.get("min_reps", 1)), 18)  # type: ignore[call-overload]
    for key, most in (("max_increase", 200), ("max_decrease", 100)):
        if maybe():
            out[key] = rng.randint(0, 4) if maybe() else f"{rng.randint(0, most)}%"
    asks = feedback != "never"
    if asks and maybe():
        out["stop_if_pe_at_least"] = round(rng.uniform(2.0, 10.0), 1)
        out["on_high_pe"] = rng.choice(["rest", "end_block"])
    if maybe():
        out["ease_off_after"] = {"below_percent": rng.randint(30, 100), "sets": rng.randint(1, 3)}
    if asks and maybe():
        out["max_sets_at_high_pe"] = {
            "pe_at_least": round(rng.uniform(2.0, 10.0), 1),
            "sets": rng.randint(1, 4),
        }
    # Drawn last, so the rules above are the same for a seed as before pain had a rule.
    if asks and maybe():
        out["stop_if_pain"] = rng.choice(["mentioned", "strong"])
        if maybe():
            out["on_pain"] = rng.choice(["stop", "end_block", "rest"])
    return out


def random_pain(seed: int) -> dict[str, object]:
    """Random pain rates for a simulated patient (some answers mention pain, fewer strong)."""
    rng = random.Random(seed)
    return {
        "mentioned_rate": round(rng.uniform(0.02, 0.3), 3),
        "strong_rate": round(rng.uniform(0.0, 0.15), 3),
    }


def random_case(seed: int, safety: bool = False) -> dict[str, object]:
    """A random plan, cohort, reward, state and actions; ``safety``: random safety limits,
    and patients who report pain (from their own generator: the rest of the case is the
    same as without)."""
    rng = random.Random(seed)
    blocks = rng.sample(["abduction", "flexion", "rotation"], rng.randint(1, 3))
    per_block = rng.randint(1, 4)
    n_sets = 2 * len(blocks) * per_block
    pair = rng.choice([("assistive", "active", 2), ("active", "resistive", 5)])
    goal_form = rng.choice(["int", "per_set", "per_block"])
    goal: object = (
        rng.randint(1, 15)
        if goal_form == "int"
        else [
            rng.randint(1, 15) for _ in range(n_sets if goal_form == "per_set" else 2 * len(blocks))
        ]
    )
    feedback = rng.choice(["after_block", "after_set", "never"])
    plan = ExercisePlan(
        kind="plan",
        name="random_plan",
        ability=pair[2],
        phases=pair[:2],
        blocks=blocks,
        sets_per_block=per_block,
        goal_reps=goal,
        feedback=feedback,
        safety=random_safety(seed + 7919, feedback) if safety else None,
        evaluate={"patients": ["x"], "patterns": ["y"]},
    )
    patients = []
    for i in range(rng.randint(1, 3)):
        under = round(rng.uniform(0.5, 2.9), 2)
        optimal = round(rng.uniform(under, 3.5), 2)
        patients.append(
            PatientProfile(
                kind="patient",
                id=f"p{i}",
                tolerance=rng.choice(["low", "average", "high"]),
                pe={
                    "under_1rep": under,
                    "over_1rep": round(rng.uniform(optimal, 8), 2),
                    "optimal": optimal,
                    "saturation_reps": rng.randint(2, 7),
                },
                noise_sd=rng.choice([0.0, 0.5, 1.0, 2.3]),
                pain=random_pain(seed * 31 + i) if safety else None,
            )
        )
    patterns = []
    for i in range(rng.randint(1, 4)):
        kind = rng.choice(["constant", "linear", "piecewise", "drop", "per_set"])
        if kind == "constant":
            curve: dict[str, object] = {"kind": kind, "value": _mult(rng)}
        elif kind == "linear":
            curve = {"kind": kind, "start": _mult(rng), "end": _mult(rng)}
        elif kind == "piecewise":
            sets = sorted(rng.sample(range(1, n_sets + 1), rng.randint(1, min(4, n_sets))))
            curve = {"kind": kind, "knots": [{"set": s, "value": _mult(rng)} for s in sets]}
        elif kind == "drop":
            lo = rng.randint(1, n_sets)
            at: object = rng.choice([lo, {"low": lo, "high": rng.randint(lo, n_sets)}])
            curve = {"kind": kind, "before": _mult(rng), "after": _mult(rng), "at_set": at}
        else:
            curve = {
                "kind": kind,
                "values": [round(rng.uniform(0.2, 1.6), 3) for _ in range(n_sets)],
            }
        patterns.append(PerformancePattern(kind="pattern", id=f"k{i}", curve=curve))
    terms: list[dict[str, object]] = [
        {
            "kind": "reps_ratio",
            "weight": round(rng.uniform(0.1, 1), 2),
            "power": rng.choice([1.0, 2.0, 3.5]),
        },
        {
            "kind": "pe_deviation",
            "weight": round(rng.uniform(0.1, 1), 2),
            "target": round(rng.uniform(2, 4), 1),
        },
    ]
    if rng.random() < 0.7:
        terms.append(
            {"kind": "expression", "name": "extra", "weight": 0.3, "expr": rng.choice(EXPRESSIONS)}
        )
    reward = RewardSpec(terms=terms, clip=(-rng.uniform(0.5, 3), rng.uniform(0.5, 3)))
    kinds = [
        "set",
        "tolerance",
        "avg_reps",
        "last_pe_band",
        "last_capped",
        "phase",
        "exercise",
        "block",
        "set_in_block",
    ]
    features: list[dict[str, object]] = []
    for kind in rng.sample(kinds, rng.randint(1, 5)):
        if kind == "avg_reps":
            features.append(
                {
                    "kind": kind,
                    "window": rng.randint(1, 3),
                    "low_pct": 20,
                    "high_pct": 160,
                    "bin_pct": 20,
                }
            )
        elif kind == "last_pe_band":
            features.append({"kind": kind, "edges": [2.0, 4.5, 7.0]})
        else:
            features.append({"kind": kind})
    state = StateSpec(features=features)
    actions = ActionSpec(min=-0.6, max=0.6, step=rng.choice([0.1, 0.2, 0.3]))
    return {
        "plan": plan,
        "patients": patients,
        "patterns": patterns,
        "reward": reward,
        "state": state,
        "actions": actions,
    }


def random_perception(seed: int) -> PerceptionSpec:
    """A random perception error; each part is off (exact) about a third of the time."""
    rng = random.Random(seed)

    def rate(high: float) -> float:
        return 0.0 if rng.random() < 0.33 else round(rng.uniform(0.0, high), 3)

    return PerceptionSpec(
        reps={"miss_rate": rate(0.4), "extra_rate": rate(0.6)},
        pe={
            "bias": 0.0 if rng.random() < 0.33 else round(rng.uniform(-1.5, 1.5), 2),
            "sd": rate(2.5),
            "round": rng.random() < 0.6,
            "unrecognised_rate": rate(0.5),
        },
    )

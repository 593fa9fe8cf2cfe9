"""The state features' one registry: each feature class owns its code, cardinality and kind.

A second place that knows the feature kinds by name (an if-chain over ``kind``, a table of
codes) would let the two drift apart; these tests fail when one appears.
"""

from __future__ import annotations

import re
import typing
from pathlib import Path

import pytest

from physio_dsl.compile import compile_session, compile_state
from physio_dsl.compile.compiler import compile_cohort
from physio_dsl.loader import load_plan
from physio_dsl.schema.policy import STATE_FEATURES, StateFeature, StateSpec

ROOT = Path(__file__).resolve().parents[1]
PLAN = ROOT / "plans" / "paper_uniform_10.yaml"
# The registry itself, and the twins: they re-derive every rule from the pydantic models on
# purpose (an independent reference may share nothing with what it checks).
_OWNERS = ("physio_dsl/schema/policy.py", "physio_dsl/twins/")
_KNOWN: set[str] = set()


def _kind(cls: type) -> str:
    return str(typing.get_args(cls.model_fields["kind"].annotation)[0])


def test_every_kind_of_the_schema_union_is_in_the_registry_once() -> None:
    union = typing.get_args(typing.get_args(StateFeature)[0])
    assert set(STATE_FEATURES) == set(union)
    codes = [cls.code for cls in STATE_FEATURES]
    assert len(set(codes)) == len(codes), "two feature kinds share a kernel code"
    kinds = [_kind(cls) for cls in STATE_FEATURES]
    assert len(set(kinds)) == len(kinds)


def test_each_feature_compiles_to_its_own_code_and_cardinality() -> None:
    """By hand for the paper's session: 18 sets, 2 phases x 3 blocks of 3 sets."""
    bundle = load_plan(PLAN)
    session = compile_session(bundle.plan)
    cohort = compile_cohort(bundle.patients, bundle.patterns, bundle.plan.n_sets)
    expected = {
        "set": 18,
        "tolerance": 3,
        "avg_reps": 12,  # 30..150% in 10% bins
        "last_pe_band": 5,  # edges 2, 4, 6: 4 bands and "no answer yet"
        "last_capped": 2,
        "belief_capacity": 16,  # 50..130% in 5% bins
        "last_session_pe": 5,
        "last_rom_band": 4,  # edges 100, 112 degrees: 3 bands and "none measured yet"
        "phase": 2,
        "exercise": 3,
        "block": 6,
        "set_in_block": 3,
    }
    assert set(expected) == {_kind(cls) for cls in STATE_FEATURES}
    for cls in STATE_FEATURES:
        kind = _kind(cls)
        spec = StateSpec.model_validate({"features": [{"kind": kind}]})
        state = compile_state(spec, session, cohort)
        assert list(state.kind) == [cls.code], kind
        assert list(state.card) == [expected[kind]], kind
        assert state.n_states == expected[kind], kind


def test_static_digits_are_summed_at_compile_time_and_dynamic_ones_left_to_the_kernels() -> None:
    bundle = load_plan(PLAN)
    session = compile_session(bundle.plan)
    cohort = compile_cohort(bundle.patients, bundle.patterns, bundle.plan.n_sets)
    spec = StateSpec.model_validate(
        {"features": [{"kind": "tolerance"}, {"kind": "last_capped"}, {"kind": "set"}]}
    )
    state = compile_state(spec, session, cohort)
    # Strides: tolerance 2 x 18 = 36, last_capped 18, set 1.
    assert list(state.stride) == [36, 18, 1] and state.capped_stride == 18
    for tol in range(3):
        assert list(state.static_code[tol]) == [36 * tol + s for s in range(18)]
    with pytest.raises(TypeError, match="history"):
        spec.features[1].digit(session, 0, 0)


def test_no_second_place_compares_feature_kinds_by_name() -> None:
    kinds = "|".join(re.escape(_kind(cls)) for cls in STATE_FEATURES)
    # ``kind == "avg_reps"``, ``"avg_reps" in kinds``, ``"avg_reps": stride`` on a kind.
    comparison = re.compile(
        rf"kind\s*(==|!=)\s*[\"']({kinds})[\"']"
        rf"|[\"']({kinds})[\"']\s+(not\s+)?in\s+\w*kind"
        rf"|[\"']({kinds})[\"']\s*(==|!=)\s*\w*\.kind"
    )
    found = []
    for path in sorted((ROOT / "physio_dsl").rglob("*.py")):
        rel = path.relative_to(ROOT).as_posix()
        if rel.startswith(_OWNERS) or rel in _KNOWN:
            continue
        for n, line in enumerate(path.read_text().splitlines(), 1):
            if comparison.search(line):
                found.append(f"{rel}:{n}: {line.strip()}")
    assert not found, "feature kinds compared by name outside the registry:\n" + "\n".join(found)


def test_the_compiler_keeps_no_table_of_feature_kinds() -> None:
    """No string literal naming a kind in the compiler or the kernels (a dict of strides,
    a table of codes, an if-chain on ``kind``)."""
    kinds = {_kind(cls) for cls in STATE_FEATURES}
    literal = re.compile(r"[\"']([a-z_]+)[\"']")
    for folder in ("compile", "kernels"):
        for path in sorted((ROOT / "physio_dsl" / folder).glob("*.py")):
            for n, line in enumerate(path.read_text().splitlines(), 1):
                code = line.split("#", 1)[0]
                named = kinds & set(literal.findall(code))
                named -= {"set"} if path.name == "codegen.py" else set()  # the reward's name
                assert not named, f"{path.name}:{n} names {named}: {line.strip()}"

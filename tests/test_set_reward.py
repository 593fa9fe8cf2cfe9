"""The product's Python reward evaluator (schema.set_reward) against the twin's reward_terms.

The twin (``twins.model.reward_terms``) walks each expression's syntax tree with Python's
own parser and picks the PE band in its own loop; the evaluator runs the compiled postfix
program: the two agree on every shipped reward, every randomised one and the band edges.
"""

from __future__ import annotations

import random
from pathlib import Path

import pytest

from physio_dsl.loader.documents import load_document
from physio_dsl.schema.reward import RewardSpec, paper_reward
from physio_dsl.schema.set_reward import SetReward, term_variables
from physio_dsl.twins.model import reward_terms

from .randomized import EXPRESSIONS, random_case

ROOT = Path(__file__).resolve().parent.parent
SHIPPED = [
    ROOT / "policies" / "rewards" / "paper_eq2.yaml",
    ROOT / "policies" / "rewards" / "gentle.yaml",
    ROOT / "tests" / "data" / "ope" / "counted.yaml",
]


def _set(rng: random.Random) -> dict[str, float]:
    """One set's quantities as a session has them (whole reps and set numbers)."""
    n_sets = rng.randint(1, 20)
    return {
        "achieved": float(rng.randint(0, 20)),
        "baseline": float(rng.choice([0, 1, rng.randint(0, 20)])),
        "instructed": float(rng.randint(0, 20)),
        "goal": float(rng.randint(1, 15)),
        # the band edges of the paper's alpha (2 strict, 8 inclusive) and between
        "pe": rng.choice([2.0, 8.0, 0.0, 10.0, round(rng.uniform(0, 10), 1)]),
        "action": rng.choice([-0.3, 0.0, 0.1, round(rng.uniform(-0.6, 0.6), 2)]),
        "set": float(rng.randint(1, n_sets)),
        "n_sets": float(n_sets),
        "optimal_pe": rng.choice([3.0, 2.5, 4.0]),
        "rom": round(rng.uniform(40, 120), 1),
    }


def _twin(reward: RewardSpec, v: dict[str, float]) -> tuple[float, list[float]]:
    return reward_terms(
        reward,
        achieved=int(v["achieved"]),
        baseline=int(v["baseline"]),
        instructed=int(v["instructed"]),
        goal=int(v["goal"]),
        pe=v["pe"],
        action=v["action"],
        set_number=int(v["set"]),
        n_sets=int(v["n_sets"]),
        optimal_pe=v["optimal_pe"],
        rom=v["rom"],
    )


def _rewards() -> list[RewardSpec]:
    shipped = [load_document(path, "reward").model for path in SHIPPED]
    randomised = [random_case(seed)["reward"] for seed in range(12)]
    expressions = [
        RewardSpec(terms=[{"kind": "expression", "name": "x", "weight": 1.5, "expr": text}])
        for text in EXPRESSIONS
    ]
    return [paper_reward(), *shipped, *randomised, *expressions]


@pytest.mark.parametrize("reward", _rewards(), ids=lambda r: r.id)
def test_the_evaluator_computes_the_twins_reward(reward):
    evaluate = SetReward(reward)
    rng = random.Random(reward.model_dump_json())
    for _ in range(200):
        values = _set(rng)
        total, terms = _twin(reward, values)
        assert evaluate.terms(values) == pytest.approx(terms, rel=1e-12, abs=1e-12)
        assert evaluate(values) == pytest.approx(total, rel=1e-12, abs=1e-12)


def test_the_paper_reward_by_hand():
    # 0.8 * (6/8)^2 + 0.2 * (1 - (5 - 3)^2 / 3) = 0.45 + 0.2 * (-1/3)
    evaluate = SetReward(paper_reward())
    assert evaluate({"achieved": 6, "baseline": 8, "pe": 5.0}) == pytest.approx(0.45 - 0.2 / 3)
    # PE 1.5 is in the first band (below 2, alpha 2); PE 8 still in the second (at most 8)
    assert evaluate.terms({"achieved": 0, "baseline": 0, "pe": 1.5})[1] == pytest.approx(
        1 - 1.5**2 / 2
    )
    assert evaluate.terms({"achieved": 0, "baseline": 0, "pe": 8.0})[1] == pytest.approx(1 - 25 / 3)
    # the clip: a ratio of 3 gives 0.8 * 9 = 7.2 + 0.2 -> 1
    assert evaluate({"achieved": 9, "baseline": 3, "pe": 3.0}) == 1.0


def test_an_expression_names_the_variables_it_reads():
    term = RewardSpec(
        terms=[{"kind": "expression", "name": "x", "weight": 1.0, "expr": "rom / goal + pe"}]
    ).terms[0]
    assert term_variables(term) == ["goal", "pe", "rom"]
    with pytest.raises(KeyError):
        SetReward(RewardSpec(terms=[term]))({"goal": 5, "pe": 3.0})

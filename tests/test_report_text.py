"""``report.md``'s reading of the paper comparison follows the run's own numbers.

Two contrived summaries with opposite outcomes (an agent that errs below the hidden baseline
and treats low performers hardest, and one that errs above it by more than the paper's agent
and pushes high performers hardest) must be worded oppositely; nothing here simulates.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import pytest

from physio_dsl.report.markdown import report_markdown
from physio_dsl.report.paper import PAPER_FIGURES, compare_with_paper, reps_lean

ROOT = Path(__file__).resolve().parent.parent
PLAN_FILE = "plans/paper_uniform_10.yaml"
TOLERANCES = ("low", "average", "high")
PATTERNS = ("struggling_day", "linear_increase", "good_day")


def _policy(
    name: str, diff: dict[str, float], reward: float = 13.0, kind: str = "learned"
) -> dict[str, Any]:
    """A policy entry whose instructed - baseline is ``diff[tolerance]`` in every cell."""
    cells = [
        {
            "patient": f"{tol}_performer",
            "tolerance": tol,
            "pattern": pattern,
            "episodes": 10,
            "mean_episode_reward": reward,
            "mean_instructed_minus_baseline": diff[tol],
            "mean_pe": 3.0 + diff[tol],
        }
        for tol in TOLERANCES
        for pattern in PATTERNS
    ]
    groups = [
        {
            "tolerance": tol,
            "episodes": 10 * len(PATTERNS),
            "mean_episode_reward": reward,
            "mean_instructed_minus_baseline": diff[tol],
            "mean_pe": 3.0 + diff[tol],
        }
        for tol in TOLERANCES
    ]
    entry: dict[str, Any] = {
        "name": name,
        "kind": kind,
        "mean_episode_reward": reward,
        "mean_instructed_minus_baseline": sum(diff.values()) / len(diff),
        "mean_pe": 3.0,
        "tolerances": groups,
        "cells": cells,
    }
    if kind == "learned":
        entry.update(
            algorithm="ppo",
            trained_on=PLAN_FILE,
            final_training_reward=reward,
            config="policies/paper_ppo.yaml",
        )
    return entry


def _summary(agent: dict[str, float], reward: float, noise: float) -> dict[str, Any]:
    policies = [
        _policy("oracle", dict.fromkeys(TOLERANCES, 0.0), 18.0, kind="builtin"),
        _policy("paper_ppo", agent, reward),
    ]
    return {
        "plan": {
            "name": "paper_uniform_10",
            "title": "Paper evaluation plan",
            "file": PLAN_FILE,
            "ability": 2,
            "phases": ["assistive", "active"],
            "blocks": ["abduction", "flexion", "rotation"],
            "n_sets": 18,
            "goal_reps": [10] * 18,
            "feedback": "after_block",
        },
        "seed": 0,
        "episodes_per_cell": 10,
        "noise_sd": {f"{t}_performer": noise for t in TOLERANCES},
        "reward": "paper_eq2",
        "patients": [f"{t}_performer" for t in TOLERANCES],
        "patterns": list(PATTERNS),
        "policies": policies,
        "figures": [],
        "paper_comparison": compare_with_paper("paper_uniform_10", policies),
    }


# Errs below the baseline, and asks least of high performers (the opposite of the paper).
BELOW = _summary({"low": -0.2, "average": -0.6, "high": -1.0}, reward=12.0, noise=0.5)
# Errs above the baseline by more than the paper's agent, and pushes high performers hardest.
ABOVE = _summary({"low": 1.0, "average": 1.5, "high": 2.0}, reward=13.9, noise=1.0)


def _why(summary: dict[str, Any]) -> str:
    text = report_markdown(summary)
    return text[text.index("Why our numbers can differ") : text.index("## By patient group")]


def test_the_paper_figures_lean_above_the_baseline():
    """The premise of the contrast: the paper's agent averages above the baseline."""
    lean = reps_lean(BELOW["paper_comparison"], "paper_ppo")
    assert lean is not None and lean.n == 7
    paper = [
        f.value
        for f in PAPER_FIGURES
        if f.plan == "paper_uniform_10" and f.measure == "mean_instructed_minus_baseline"
    ]
    assert lean.paper == pytest.approx(sum(paper) / len(paper))
    assert lean.paper > 0.25
    assert lean.ours == pytest.approx(-0.54285714, abs=1e-6)


def test_an_agent_below_the_baseline_is_said_to_err_below_it():
    why = _why(BELOW)
    assert "`paper_ppo` -0.54 (below the baseline): they err differently" in why
    assert "(above the baseline)" in why  # the paper's agent
    assert "`paper_ppo` is nearer the baseline on average" not in why
    assert "the paper's agent is nearer the baseline on average" in why
    assert "Unlike the paper's agent" in why
    assert "instructed − baseline -1.00 reps for high performers, -0.20 for low" in why
    assert "lean below" not in why and "As the paper's agent did" not in why


def test_an_agent_above_the_baseline_is_said_to_err_above_it():
    why = _why(ABOVE)
    assert "`paper_ppo` +1.43 (above the baseline): both err the same way" in why
    assert "the paper's agent is nearer the baseline on average" in why
    assert "As the paper's agent did, `paper_ppo` asks more of high performers" in why
    assert "below the baseline" not in why and "Unlike the paper's agent" not in why


def test_an_agent_nearer_the_baseline_than_the_papers_is_said_to_be_nearer():
    near = _summary({"low": 0.0, "average": 0.1, "high": 0.2}, reward=13.8, noise=0.5)
    why = _why(near)
    assert "(about on the baseline): they err differently" in why
    assert "`paper_ppo` is nearer the baseline on average" in why
    assert "treats the two about alike" in why


def test_training_reward_is_compared_with_the_papers_in_the_direction_measured():
    assert "was 12.00, below the paper's" in report_markdown(BELOW)
    assert "was 13.90, close to the paper's" in report_markdown(ABOVE)


def test_noise_wording_follows_the_run_and_claims_no_unmeasured_effect():
    below, above = _why(BELOW), _why(ABOVE)
    assert "baseline noise of 0.5 reps (standard deviation) (the profiles' default)" in below
    assert "baseline noise of 1.0 reps (standard deviation). Noise" in above
    for why in (below, above):
        assert "this run used one noise level only, so it does not" in why
        assert "markedly lower" not in why
        assert 'docs/model.md, "Perceived exertion (PE)"' in why


def test_every_document_the_report_cites_ships_with_the_product():
    for summary in (BELOW, ABOVE):
        cited = set(re.findall(r"[\w./-]+\.md\b", report_markdown(summary)))
        report_files = {"data_dictionary.md"}  # written beside report.md
        assert "docs/model.md" in cited
        assert all((ROOT / name).is_file() for name in cited - report_files), cited


def test_the_oracle_and_the_plain_words_use_the_runs_numbers():
    below, above = report_markdown(BELOW), report_markdown(ABOVE)
    assert (
        "The oracle, which sees the baseline, averaged +0.00 over this plan's patients and "
        "daily patterns." in below
    )
    assert "- On 0 of 7 instructed − baseline numbers ours is nearer" in above
    assert "our run of that set-up is `paper_ppo`" in below


def test_without_paper_ppo_the_verdict_says_whose_numbers_it_compares():
    summary = _summary({"low": 0.0, "average": 0.0, "high": 0.0}, reward=13.0, noise=0.5)
    summary["policies"][1]["name"] = "tiny_q"
    summary["paper_comparison"] = compare_with_paper("paper_uniform_10", summary["policies"])
    text = report_markdown(summary)
    assert "this plan has no `paper_ppo`, so the verdict column compares `tiny_q`" in text
    assert "our run of that set-up" not in text


def test_a_policy_trained_elsewhere_is_named_and_only_then():
    assert "**Training plan.**" not in _why(BELOW)
    summary = _summary({"low": 0.0, "average": 0.0, "high": 0.0}, reward=13.0, noise=0.5)
    summary["policies"][1]["trained_on"] = "plans/paper_complex.yaml"
    assert "**Training plan.** `paper_ppo` was trained on another plan" in _why(summary)


def test_the_reading_guide_describes_only_the_reward_and_policies_of_the_run():
    text = report_markdown(BELOW)
    assert "best possible reward is 18 (1 per set)" in text
    assert "perceived exertion near a moderate 3" in text
    assert "`oracle` knows each patient's hidden capacity" in text
    other = _summary({"low": 0.0, "average": 0.0, "high": 0.0}, reward=13.0, noise=0.5)
    other["reward"] = "gentle"
    other["policies"] = other["policies"][1:]
    other["paper_comparison"] = compare_with_paper("paper_uniform_10", other["policies"])
    text = report_markdown(other)
    assert "best possible reward is 18" not in text and "moderate 3" not in text
    assert "Mean episode reward: the sum over the session of `gentle`." in text
    assert "`oracle` knows" not in text and "The oracle, which sees" not in text


def test_paper_figures_file_holds_each_number_once_and_in_its_quote():
    """The figures file is data typed by hand from the paper: each row's number is the one
    its quote states, and no setting is given two numbers."""
    from physio_dsl.report.paper import PAPER_FIGURES

    keys = [(f.plan, f.pattern, f.tolerance, f.measure) for f in PAPER_FIGURES]
    assert len(keys) == len(set(keys)) == 20
    for fig in PAPER_FIGURES:
        written = {f"{fig.value:.2f}", f"{fig.value:g}", f"{fig.value:.1f}"}
        assert any(w in fig.quote for w in written), (fig.value, fig.quote)

"""The paper's reported results, and our numbers set beside them.

Source: Bettosi et al., "Policy Learning for Social Robot-Led Physiotherapy", section
Results. "Diff" is the average of (instructed - baseline) reps over all sets of the
evaluated sessions; PE is the average simulated perceived exertion.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from importlib import resources
from typing import Any

__all__ = ["PaperFigure", "PAPER_FIGURES", "RepsLean", "compare_with_paper", "reps_lean"]


@dataclass(frozen=True)
class PaperFigure:
    """One number from the paper's Results section."""

    plan: str  # the shipped plan that reproduces its setting
    pattern: str | None
    tolerance: str | None
    measure: str  # mean_episode_reward, mean_instructed_minus_baseline or mean_pe
    value: float
    quote: str


def _read_figures() -> tuple[PaperFigure, ...]:
    # The figures are data (report/data/paper_figures.csv), one row per number the paper
    # reports; an empty pattern or tolerance means "over all".
    text = resources.files(__package__).joinpath("data/paper_figures.csv").read_text("utf-8")
    return tuple(
        PaperFigure(
            row["plan"],
            row["pattern"] or None,
            row["tolerance"] or None,
            row["measure"],
            float(row["value"]),
            row["quote"],
        )
        for row in csv.DictReader(io.StringIO(text))
    )


PAPER_FIGURES: tuple[PaperFigure, ...] = _read_figures()

MEASURE_LABELS = {
    "mean_episode_reward": "mean episode reward (of 18)",
    "mean_instructed_minus_baseline": "instructed - baseline (reps)",
    "mean_pe": "mean PE (Borg CR10)",
}


def _ours(policy: dict[str, Any], fig: PaperFigure) -> float | None:
    if fig.pattern is None and fig.tolerance is None:
        return float(policy[fig.measure])
    rows = [
        c
        for c in policy["cells"]
        if c["pattern"] == fig.pattern
        and (fig.tolerance is None or c["tolerance"] == fig.tolerance)
    ]
    if not rows:
        return None
    total = sum(c["episodes"] for c in rows)
    return sum(c[fig.measure] * c["episodes"] for c in rows) / total


def compare_with_paper(plan_name: str, policies: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per paper figure of this plan, with each policy's value and difference."""
    rows = []
    for fig in PAPER_FIGURES:
        if fig.plan != plan_name:
            continue
        row: dict[str, Any] = {
            "pattern": fig.pattern,
            "tolerance": fig.tolerance,
            "measure": fig.measure,
            "label": MEASURE_LABELS[fig.measure],
            "paper": fig.value,
            "quote": fig.quote,
            "ours": {},
        }
        for policy in policies:
            value = _ours(policy, fig)
            if value is not None:
                row["ours"][policy["name"]] = {"value": value, "difference": value - fig.value}
        rows.append(row)
    return rows


@dataclass(frozen=True)
class RepsLean:
    """Which side of the hidden baseline a policy errs on, beside the paper's agent.

    Means over the paper's (instructed - baseline) figures of one plan that the policy has a
    value for: positive is more reps than the patient could do (over-instruction).
    """

    ours: float
    paper: float
    n: int


def reps_lean(rows: list[dict[str, Any]], policy: str) -> RepsLean | None:
    """``policy``'s mean instructed - baseline over the comparison's reps figures, and the
    paper's over the same figures; None when the policy has none of them."""
    pairs = [
        (row["ours"][policy]["value"], row["paper"])
        for row in rows
        if row["measure"] == "mean_instructed_minus_baseline" and policy in row["ours"]
    ]
    if not pairs:
        return None
    n = len(pairs)
    return RepsLean(ours=sum(o for o, _ in pairs) / n, paper=sum(p for _, p in pairs) / n, n=n)

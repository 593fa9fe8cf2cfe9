"""``report.md``'s first words: what the safety limits did to the simulated patients.

Before any reward, a clinician wants to know whether sessions ended early and exercises
were stopped: per policy, per day (daily pattern) and patient group (tolerance), how many
sessions ended before their last set and how many blocks a high exertion stopped, counted
from the run's own per-set logs (``stopped`` in each policy's summary entry, see
:func:`physio_dsl.report.run_summary.stopped_sessions`).
"""

from __future__ import annotations

from typing import Any

from .meaning import day_words

__all__ = ["happened_paragraphs"]


def _times(n: int, word: str) -> str:
    return f"{n} {word}" if n == 1 else f"{n} {word}s"


def _grouped(policy: dict[str, Any]) -> dict[str, dict[str, dict[str, int]]]:
    """The policy's stop counts summed per day, then per tolerance group (in run order)."""
    out: dict[str, dict[str, dict[str, int]]] = {}
    for cell in policy.get("stopped", []):
        group = out.setdefault(cell["pattern"], {}).setdefault(
            cell["tolerance"],
            {"sessions": 0, "ended_early": 0, "blocks_stopped": 0, "with_block": 0},
        )
        group["sessions"] += cell["sessions"]
        group["ended_early"] += cell["ended_early"]
        group["blocks_stopped"] += cell["blocks_stopped"]
        group["with_block"] += cell["sessions_with_a_block_stopped"]
    return out


def _group_clause(tolerance: str, counts: dict[str, int]) -> str | None:
    """'for low-tolerance patients 16 of 20 sessions ended early and 27 blocks were stopped
    (in 12 sessions)'; None when nothing happened."""
    n = counts["sessions"]
    parts = []
    if counts["ended_early"]:
        parts.append(f"{counts['ended_early']} of {n} sessions ended early")
    if counts["blocks_stopped"]:
        blocks = counts["blocks_stopped"]
        were = "was" if blocks == 1 else "were"
        k = counts["with_block"]
        sessions = _times(k, "session") if parts else f"{k} of {n} sessions"
        parts.append(f"{_times(blocks, 'block')} {were} stopped (in {sessions})")
    if not parts:
        return None
    return f"for {tolerance}-tolerance patients {' and '.join(parts)}"


def _policy_lines(summary: dict[str, Any], policy: dict[str, Any]) -> list[str]:
    """One line per day on which the limits ended a session or stopped a block."""
    lines = []
    for pattern, groups in _grouped(policy).items():
        clauses = [c for tol, counts in groups.items() if (c := _group_clause(tol, counts))]
        if clauses:
            lines.append(
                f"- `{policy['name']}`, on {day_words(summary, pattern)}: {'; '.join(clauses)}."
            )
    return lines or [f"- `{policy['name']}`: no session ended early and no block was stopped."]


def _stopping_rules(safety: dict[str, Any] | None) -> list[str]:
    """The declared limits that can end a session or a block, in words."""
    if not safety:
        return []
    rules = []
    high = safety.get("max_sets_at_high_pe")
    if high:
        rules.append(
            f"{_times(int(high['sets']), 'answer')} of exertion {high['pe_at_least']:g} or more "
            "end the session"
        )
    if safety.get("on_high_pe") == "end_block" and safety.get("stop_if_pe_at_least") is not None:
        rules.append(
            f"an answer of {safety['stop_if_pe_at_least']:g} or more ends that exercise's block"
        )
    return rules


def happened_paragraphs(summary: dict[str, Any]) -> list[str]:
    """What happened to the patients, as Markdown lines (each paragraph then a blank line);
    nothing for a summary without stop counts (one written before they were kept)."""
    policies = summary["policies"]
    if not any("stopped" in p for p in policies):
        return []
    n_sets = summary["plan"]["n_sets"]
    rules = _stopping_rules(summary["plan"].get("safety"))
    head = "**What happened to the patients.**"
    stopped = any(
        c["ended_early"] or c["blocks_stopped"] for p in policies for c in p.get("stopped", [])
    )
    if not rules and not stopped:
        return [
            f"{head} Every simulated session ran all {n_sets} sets: this plan has no limit "
            "that ends a session or an exercise early.",
            "",
        ]
    why = f" (the plan's limits: {'; '.join(rules)})" if rules else ""
    if not stopped:
        return [
            f"{head} No session ended early and no block was stopped, under any policy{why}.",
            "",
        ]
    return [
        f"{head} Sessions that ended before their last set, and blocks whose remaining sets "
        f"were skipped after a high exertion{why}, per policy, day and patient group:",
        "",
        *(line for p in policies for line in _policy_lines(summary, p)),
        "",
    ]

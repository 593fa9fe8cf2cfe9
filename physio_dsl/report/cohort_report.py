"""The report of ``physio run --sessions N``: one summary per plan instead of per-set figures.

A streamed cohort keeps per-cell sums, not sets, so its report is the summary alone:
``summary.json`` (the numbers, as ``physio eval --sessions N --json`` gives them, per policy)
and ``summary.md`` (the same as tables). Both are written atomically after every policy, so
a killed run leaves the policies finished so far (``"complete": false``) or the whole.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from ..atomic import write_text_atomic
from .markdown import cell_tables, decimals, policy_table, rules_text

__all__ = ["cohort_markdown", "write_cohort_summary"]


def _finite(value: Any) -> Any:
    """``value`` with every NaN or infinity as None (strict JSON has neither)."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_finite(v) for v in value]
    return value


def _num(x: float | None, digits: int = 2) -> str:
    return "-" if x is None else decimals(x, digits)


def _mib(policy: dict[str, Any]) -> str:
    mem = policy["peak_rss_mb"]
    return f"{mem['driver']:.0f} / {mem['worker']:.0f}"


def cohort_markdown(summary: dict[str, Any]) -> str:
    """``summary.md``: the policies' means, costs, and each one's per-tolerance and
    per-cell table."""
    plan = summary["plan"]
    n = plan["n_sets"]
    limits = plan.get("safety") is not None
    done = summary["policies"]
    lines = [
        f"# {plan['title'] or plan['name']}: {summary['sessions']:,} sessions per policy",
        "",
        f"Plan `{plan['file']}`, seed {summary['seed']}, backend {summary['backend']}; "
        f"session e in cell e mod {len(summary['patients']) * len(summary['patterns'])} "
        "(patients × daily patterns), simulated in chunks and summed; per-set records "
        + (
            "streamed to the Parquet logs named below."
            if summary["logs"]
            else "not kept (`--logs parquet` streams them)."
        ),
        "",
    ]
    if not summary["complete"]:
        pending = len(summary["policy_names"]) - len(done)
        lines += [f"**Incomplete**: {pending} policy(ies) not evaluated yet (or the run died).", ""]
    if not done:
        return "\n".join(lines) + "\n"
    lines += ["## Policies", "", *policy_table(summary), ""]
    lines += [
        f"| policy | mean episode reward (of {n}) | sd | instructed − baseline reps | mean PE "
        "| safety shield (sets changed) | sessions | chunks | seconds "
        "| peak memory, driver / largest worker (MiB) | logs |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for p in done:
        lines.append(
            f"| {p['name']} | {_num(p['mean_episode_reward'], 3)} | "
            f"{_num(p['sd_episode_reward'])} | {_num(p['mean_instructed_minus_baseline'])} | "
            f"{_num(p['mean_pe'])} | {p['shield_activations']} ({rules_text(p['shield_rules'])}) | "
            f"{p['sessions']:,} | {p['chunks']} | {p['seconds']:.2f} | {_mib(p)} | "
            f"{p['logs'] or '-'} |"
        )
    lines += ["", "## Per tolerance", ""]
    lines += [
        "| policy | tolerance | sessions | mean episode reward | instructed − baseline reps "
        "| mean PE |" + (" safety shield (sets changed) |" if limits else ""),
        "|---|---|---|---|---|---|" + ("---|" if limits else ""),
    ]
    for p in done:
        for g in p["tolerances"]:
            shield = (
                f" {g['shield_activations']} ({rules_text(g['shield_rules'])}) |" if limits else ""
            )
            lines.append(
                f"| {p['name']} | {g['tolerance']} | {g['episodes']:,} | "
                f"{_num(g['mean_episode_reward'])} | "
                f"{_num(g['mean_instructed_minus_baseline'])} | {_num(g['mean_pe'])} |" + shield
            )
    lines += ["", "## Per patient and daily pattern", ""]
    for p in done:
        lines += cell_tables(p, limits, summary.get("pattern_titles"))
    return "\n".join(lines).rstrip("\n") + "\n"


def write_cohort_summary(folder: Path, summary: dict[str, Any]) -> None:
    """Write ``folder/summary.json`` and ``folder/summary.md``, each atomically."""
    clean = _finite(summary)
    write_text_atomic(folder / "summary.json", json.dumps(clean, indent=2, allow_nan=False) + "\n")
    write_text_atomic(folder / "summary.md", cohort_markdown(summary))

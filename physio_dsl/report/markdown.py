"""``report.md``: the plan's results written for a clinician to read."""

from __future__ import annotations

from typing import Any

__all__ = ["report_markdown"]

_WHY_DIFFERENT = """\
Why our numbers can differ from the paper's:

- **Pattern shapes and noise are ours.** The paper names the six daily patterns but gives no
  curves or noise level; we use the defaults in `patients/patterns/` and a baseline noise of
  {noise} reps (standard deviation). Noise is the setting that moves results most: at 1.0 the
  same agents score markedly lower.
- **The PE mapping's details.** The paper describes the exertion mapping in words; we follow
  DESIGN.md's formula (Table I anchors at one rep, linear to 0 or 10 at five reps).
- **One agent, one seed.** The paper reports a single trained PPO agent; ours is trained with
  the configured seed, and PPO results vary between seeds.
- **Our policy sees the same state as the paper's** (set, tolerance, running-average reps),
  so it cannot tell "stopped at the instructed reps" from "at capacity"; where the paper's
  agent is closer to the baseline, its training may simply have found a different optimum.
"""


def _f(x: float, digits: int = 2) -> str:
    return f"{x:.{digits}f}"


def _policy_table(summary: dict[str, Any]) -> list[str]:
    tolerances = [g["tolerance"] for g in summary["policies"][0]["tolerances"]]
    n = summary["plan"]["n_sets"]
    head = (
        f"| policy | kind | mean episode reward (of {n}) | "
        + " | ".join(f"{t} tolerance" for t in tolerances)
        + " |"
    )
    lines = [head, "|" + "---|" * (3 + len(tolerances))]
    for p in summary["policies"]:
        per_tol = " | ".join(_f(g["mean_episode_reward"]) for g in p["tolerances"])
        kind = p["kind"] if p["kind"] == "builtin" else f"learned ({p['algorithm']})"
        lines.append(f"| {p['name']} | {kind} | {_f(p['mean_episode_reward'])} | {per_tol} |")
    return lines


def _cell_tables(policy: dict[str, Any]) -> list[str]:
    lines = [
        f"#### {policy['name']}",
        "",
        "| tolerance | pattern | mean episode reward | instructed − baseline (reps) | mean PE |",
        "|---|---|---|---|---|",
    ]
    for c in policy["cells"]:
        lines.append(
            f"| {c['tolerance']} | {c['pattern']} | {_f(c['mean_episode_reward'])} | "
            f"{_f(c['mean_instructed_minus_baseline'])} | {_f(c['mean_pe'])} |"
        )
    return [*lines, ""]


def _comparison(summary: dict[str, Any]) -> list[str]:
    rows = summary["paper_comparison"]
    names = [p["name"] for p in summary["policies"] if p["name"] != "random"]
    lines = [
        "## Beside the paper",
        "",
        "Every number of the paper's Results section that this plan reproduces, with ours",
        "(value and difference, ours − paper). The paper's agent is PPO trained 100,000 steps;",
        "`paper_ppo` is our run of the same set-up.",
        "",
        "| measure | pattern | tolerance | paper | " + " | ".join(names) + " |",
        "|---|---|---|---|" + "---|" * len(names),
    ]
    for row in rows:
        cells = []
        for name in names:
            ours = row["ours"].get(name)
            cells.append(
                "—" if ours is None else f"{_f(ours['value'])} ({ours['difference']:+.2f})"
            )
        lines.append(
            f"| {row['label']} | {row['pattern'] or 'all'} | {row['tolerance'] or 'all'} | "
            f"{_f(row['paper'])} | " + " | ".join(cells) + " |"
        )
    noise = sorted(set(summary["noise_sd"].values()))
    return [*lines, "", _WHY_DIFFERENT.format(noise=", ".join(_f(x, 1) for x in noise)), ""]


def report_markdown(summary: dict[str, Any]) -> str:
    """The whole report as Markdown (figures linked relative to the report folder)."""
    plan = summary["plan"]
    noise = sorted(set(summary["noise_sd"].values()))
    lines = [
        f"# {plan['title'] or plan['name']}",
        "",
        f"Plan `{plan['name']}` ({plan['file']}): ability {plan['ability']}, phases "
        f"{' then '.join(plan['phases'])}, blocks {', '.join(plan['blocks'])}, "
        f"{plan['n_sets']} sets; goal reps per set {plan['goal_reps']}. The robot asks about "
        f"exertion {plan['feedback'].replace('_', ' ')}.",
        "",
        "## Settings that move results",
        "",
        f"- **Baseline noise** (standard deviation of each set's capacity, reps): "
        f"{', '.join(_f(x, 1) for x in noise)}. This is the setting that moves results most.",
        f"- **Sessions simulated** per (tolerance × pattern) cell: {summary['episodes_per_cell']};"
        f" seed {summary['seed']} (the same seed gives the same numbers).",
        f"- **Reward**: `{summary['reward']}`; an episode's best possible reward is "
        f"{plan['n_sets']} (1 per set).",
        f"- **Patients**: {', '.join(summary['patients'])}. **Patterns**: "
        f"{', '.join(summary['patterns'])}.",
        "",
        "## How each policy did",
        "",
        "Mean episode reward: how close the instructions came to what each patient could do",
        "(reps achieved relative to capacity, and perceived exertion near a moderate 3).",
        "`oracle` knows each patient's hidden capacity and marks the ceiling.",
        "",
        *_policy_table(summary),
        "",
        "![reward per policy and cell](figures/reward_by_cell.png)",
        "",
    ]
    if "paper_comparison" in summary:
        lines += _comparison(summary)
    lines += ["## By patient group and daily pattern", ""]
    lines += [
        "Instructed − baseline: positive means the robot asked for more reps than the patient",
        "could do that day (over-exertion); negative means it held back.",
        "",
    ]
    for p in summary["policies"]:
        lines += _cell_tables(p)
    lines += ["## Figures", ""]
    lines += [
        "For each policy and pattern: instructed (solid) and baseline (dashed) reps per set,",
        "and perceived exertion per set, averaged per tolerance group.",
        "",
    ]
    for fig in summary["figures"]:
        lines.append(f"![{fig['policy']} · {fig['pattern']}]({fig['file']})")
    lines += [
        "",
        "## Files",
        "",
        "- `summary.json`: every number above, machine-readable.",
        "- `sets.jsonl.gz`, `sets.csv`, `sets.parquet`: one row per simulated set; see "
        "`data_dictionary.md`.",
        "- `figures/`: the PNG figures.",
        "",
    ]
    return "\n".join(lines)

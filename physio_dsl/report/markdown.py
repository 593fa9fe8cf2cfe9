"""``report.md``: the plan's results written for a clinician to read."""

from __future__ import annotations

from pathlib import Path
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
- **Which way to err.** The paper's state cannot tell "stopped at the instruction" from
  "at capacity", so an agent on it must guess whether to err above or below the hidden
  baseline (the oracle's difference is 0). Eq. 2 penalises a rep too many (PE rises by
  1.4-3.0 per rep above the baseline) more than a rep too few, so our agents lean below;
  the paper's agent leaned above, over-instructing struggling patients by about a rep.
- **Training plan.** Learned policies are trained on the plan their config names; on a
  plan with other goals (the complex plan's 7 and 9 reps) a 10% state bin is a different
  number of reps than in training.
"""


_FEEDBACK = {
    "after_block": "after each block",
    "after_set": "after every set",
    "never": "never",
}


def _elsewhere_note(summary: dict[str, Any]) -> list[str]:
    """A caution for learned policies trained on another plan than this one."""
    here = Path(summary["plan"]["file"]).resolve()
    elsewhere = [
        p["name"]
        for p in summary["policies"]
        if p["kind"] == "learned" and Path(p["trained_on"]).resolve() != here
    ]
    if not elsewhere:
        return []
    return [
        f"Learned on another plan: {', '.join(f'`{n}`' for n in elsewhere)}. Such a policy",
        "meets this plan's goals for the first time here: its state is in % of goal, so it",
        "runs, but a 10% bin is a different number of reps when the goals differ, and it may",
        "do worse than on the plan it was trained on.",
        "",
    ]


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
        kind = (
            p["kind"]
            if p["kind"] == "builtin"
            else f"learned ({p['algorithm']}, trained on {Path(p['trained_on']).stem})"
        )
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


_CLOSE = {"mean_episode_reward": 0.5, "mean_instructed_minus_baseline": 0.25, "mean_pe": 0.3}


def _verdict(measure: str, diff: float) -> str:
    if abs(diff) <= _CLOSE[measure]:
        return "close"
    if measure == "mean_instructed_minus_baseline":
        return "ours instructs fewer" if diff < 0 else "ours instructs more"
    return "ours lower" if diff < 0 else "ours higher"


def _comparison(summary: dict[str, Any]) -> list[str]:
    rows = summary["paper_comparison"]
    learned = [p["name"] for p in summary["policies"] if p["kind"] == "learned"]
    context = [
        n for n in ("belief", "heuristic") if any(p["name"] == n for p in summary["policies"])
    ]
    names = learned + context
    primary = "paper_ppo" if "paper_ppo" in learned else (names[0] if names else None)
    lines = [
        "## Beside the paper",
        "",
        "Every number of the paper's Results section that this plan reproduces, with ours",
        "(value, and in brackets ours − paper). The paper's agent is PPO trained for 100,000",
        f"steps on the paper's state; our run of that set-up is `{primary}`, and the verdict",
        "column compares it (close: within 0.5 reward, 0.25 reps or 0.3 PE).",
        "",
        "| measure | pattern | tolerance | paper | " + " | ".join(names) + " | verdict |",
        "|---|---|---|---|" + "---|" * (len(names) + 1),
    ]
    verdicts = []
    for row in rows:
        cells = []
        for name in names:
            ours = row["ours"].get(name)
            cells.append(
                "—" if ours is None else f"{_f(ours['value'])} ({ours['difference']:+.2f})"
            )
        main = row["ours"].get(primary) if primary else None
        verdict = _verdict(row["measure"], main["difference"]) if main else "—"
        if main:
            verdicts.append((row, main, verdict))
        lines.append(
            f"| {row['label']} | {row['pattern'] or 'all'} | {row['tolerance'] or 'all'} | "
            f"{_f(row['paper'])} | " + " | ".join(cells) + f" | {verdict} |"
        )
    training = next(
        (p.get("final_training_reward") for p in summary["policies"] if p["name"] == primary),
        None,
    )
    lines.append("")
    if training is not None:
        lines.append(
            f"The paper's 13.8 is the average episode reward of its agent; `{primary}`'s own "
            f"average over its last training episodes was {_f(training)}, and its evaluation "
            "above is over the fixed evaluation cohort and seed."
        )
        lines.append("")
    if verdicts:
        close = sum(1 for _, _, v in verdicts if v == "close")
        worst = sorted(verdicts, key=lambda t: -abs(t[1]["difference"]) / _CLOSE[t[0]["measure"]])
        lines += [
            "In plain words:",
            "",
            f"- `{primary}` is close to the paper on {close} of {len(verdicts)} numbers.",
        ]
        reps = [(r, m) for r, m, _ in verdicts if r["measure"] == "mean_instructed_minus_baseline"]
        if reps:
            nearer = sum(1 for r, m in reps if abs(m["value"]) < abs(r["paper"]))
            lines.append(
                f"- On {nearer} of {len(reps)} instructed − baseline numbers ours is nearer "
                "the patient's hidden baseline than the paper's agent was."
            )
        for row, main, verdict in worst[:4]:
            if verdict == "close":
                break
            lines.append(
                f"- {row['label']}, {row['pattern'] or 'all patterns'}, "
                f"{row['tolerance'] or 'all'} tolerance: paper {_f(row['paper'])}, ours "
                f"{_f(main['value'])} ({verdict})."
            )
        lines.append("")
    noise = sorted(set(summary["noise_sd"].values()))
    return [*lines, _WHY_DIFFERENT.format(noise=", ".join(_f(x, 1) for x in noise)), ""]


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
        f"exertion {_FEEDBACK[plan['feedback']]}.",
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
        *_elsewhere_note(summary),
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

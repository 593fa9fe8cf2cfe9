"""``report.md``: the plan's results written for a clinician to read."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..schema.borg import borg_words
from .happened import happened_paragraphs
from .meaning import day_title, meaning_paragraphs
from .paper import reps_lean

__all__ = ["cell_tables", "decimals", "policy_table", "report_markdown", "rules_text"]

_FEEDBACK = {
    "after_block": "after each block",
    "after_set": "after every set",
    "never": "never",
}


def _trained_elsewhere(summary: dict[str, Any]) -> list[str]:
    """Names of the learned policies trained on another plan than this one."""
    here = Path(summary["plan"]["file"]).resolve()
    return [
        p["name"]
        for p in summary["policies"]
        if p["kind"] == "learned" and Path(p["trained_on"]).resolve() != here
    ]


def _elsewhere_note(summary: dict[str, Any]) -> list[str]:
    """A caution for learned policies trained on another plan than this one."""
    elsewhere = _trained_elsewhere(summary)
    if not elsewhere:
        return []
    return [
        f"Learned on another plan: {', '.join(f'`{n}`' for n in elsewhere)}. Such a policy",
        "meets this plan's goals for the first time here: its state is in % of goal, so it",
        "runs, but a 10% bin is a different number of reps when the goals differ, and it may",
        "do worse than on the plan it was trained on.",
        "",
    ]


def decimals(x: float, digits: int = 2) -> str:
    """``x`` with ``digits`` decimals."""
    return f"{x:.{digits}f}"


def policy_table(summary: dict[str, Any]) -> list[str]:
    """The policies' mean episode reward, overall and per tolerance, as a Markdown table."""
    tolerances = [g["tolerance"] for g in summary["policies"][0]["tolerances"]]
    n = summary["plan"]["n_sets"]
    head = (
        f"| policy | kind | mean episode reward (of {n}) | "
        + " | ".join(f"{t} tolerance" for t in tolerances)
        + " |"
    )
    lines = [head, "|" + "---|" * (3 + len(tolerances))]
    for p in summary["policies"]:
        per_tol = " | ".join(decimals(g["mean_episode_reward"]) for g in p["tolerances"])
        kind = (
            p["kind"]
            if p["kind"] == "builtin"
            else f"learned ({p['algorithm']}, trained on {Path(p['trained_on']).stem})"
        )
        lines.append(f"| {p['name']} | {kind} | {decimals(p['mean_episode_reward'])} | {per_tol} |")
    return lines


def rules_text(rules: dict[str, int]) -> str:
    """Safety-shield activations per rule in words (``-`` for none)."""
    return ", ".join(f"{name} {count}" for name, count in rules.items()) or "-"


def cell_tables(
    policy: dict[str, Any], limits: bool, titles: dict[str, str] | None = None
) -> list[str]:
    """One policy's measures per patient and daily pattern (with shield counts when the
    plan has ``limits``), as a Markdown section; days by their ``titles`` when given."""
    days = titles or {}
    shield_head = " safety shield (sets changed) |" if limits else ""
    lines = [
        f"#### {policy['name']}",
        "",
        "| tolerance | daily pattern | mean episode reward | instructed − baseline reps "
        "| mean PE |" + shield_head,
        "|---|---|---|---|---|" + ("---|" if limits else ""),
    ]
    for c in policy["cells"]:
        shield = f" {c['shield_activations']} ({rules_text(c['shield_rules'])}) |" if limits else ""
        lines.append(
            f"| {c['tolerance']} | {days.get(c['pattern'], c['pattern'])} | "
            f"{decimals(c['mean_episode_reward'])} | "
            f"{decimals(c['mean_instructed_minus_baseline'])} | {decimals(c['mean_pe'])} |" + shield
        )
    return [*lines, ""]


# The safety rules in a clinician's words, as the tables count them (SHIELD_RULES' names).
RULE_WORDS = {
    "max_reps": "held at max_reps",
    "min_reps": "raised to min_reps",
    "max_increase": "increase limited",
    "max_decrease": "decrease limited",
    "ease_off_after": "eased off after short sets",
    "stop_if_pe_at_least": "rested or block stopped after a high exertion",
    "max_sets_at_high_pe": "skipped: session ended after high exertion",
    "confirmed_override": "an override confirmed outside the limits",
}


def _rules_in_words(rules: dict[str, int]) -> str:
    """Sets changed per rule, each rule in words with its name: ``-`` for none."""
    return (
        "; ".join(f"{RULE_WORDS.get(name, name)} (`{name}`): {n}" for name, n in rules.items())
        or "-"
    )


def _limit_sentences(summary: dict[str, Any]) -> list[str]:
    """The plan's limits as ``physio show`` words them (only the rules the plan declares)."""
    words = summary["plan"].get("safety_words")
    if words is None:  # a summary written before the words were kept
        from ..loader.preview import safety_in_words
        from ..schema.safety import SafetySpec

        words = safety_in_words(SafetySpec.model_validate(summary["plan"]["safety"]))
    return [str(w) for w in words]


def _safety_section(summary: dict[str, Any]) -> list[str]:
    """The plan's limits in words and how often each policy met them."""
    limits = summary["plan"].get("safety")
    if limits is None:
        return [
            "## Safety limits",
            "",
            "This plan declares no safety limits (`safety:`): every instruction is the "
            "policy's own.",
            "",
        ]
    sets = summary["episodes_per_cell"] * summary["plan"]["n_sets"]
    lines = [
        "## Safety limits",
        "",
        "The plan's limits, as `physio show` words them:",
        "",
        *(f"- {w}" for w in _limit_sentences(summary)),
        "",
        "How many sets they changed (each changed set is logged with the reps the policy "
        "asked for, `requested_reps`, and the rule, `shield`):",
        "",
        "| policy | sets changed | of sets | by rule |",
        "|---|---|---|---|",
    ]
    for p in summary["policies"]:
        total = sets * len(p["cells"])
        share = p["shield_activations"] / total if total else 0.0
        lines.append(
            f"| {p['name']} | {p['shield_activations']} | {share:.1%} | "
            f"{_rules_in_words(p['shield_rules'])} |"
        )
    return [*lines, ""]


def _glossary(summary: dict[str, Any]) -> list[str]:
    """The few research words the report keeps, each in one line."""
    n = summary["plan"]["n_sets"]
    if summary["reward"] == "paper_eq2":
        reward = (
            f"- **Reward, of a possible {n}**: per set, 1 when the instruction matched what "
            "the simulated patient could do that day and exertion was a moderate 3, less "
            f"the further off it was (the paper's Eq. 2); a session's reward adds its {n} sets."
        )
    else:
        reward = f"- **Reward**: the sum over a session's sets of `{summary['reward']}`."
    titles = summary.get("pattern_titles") or {k: k for k in summary["patterns"]}
    days = ", ".join(titles.get(k, k) for k in summary["patterns"])
    return [
        "## Words used here",
        "",
        reward,
        "- **Baseline**: the reps a simulated patient could do in a set that day, which the "
        "robot does not know.",
        "- **Instructed − baseline**: the reps asked for minus the baseline: above 0 the robot "
        "asked for more than the patient could do, below 0 it held back.",
        "- **Exertion (PE)**: the patient's answer on the Borg CR10 scale, 0 (nothing at all) "
        "to 10 (maximal); 3 is moderate.",
        "- **Tolerance**: the paper's three patient groups (low, average, high): how quickly "
        "a patient tires when asked for more than they can do.",
        f"- **Day (daily pattern)**: how a simulated patient's capacity runs through a "
        f"session: {days}.",
        "",
    ]


_CLOSE = {"mean_episode_reward": 0.5, "mean_instructed_minus_baseline": 0.25, "mean_pe": 0.3}


def _verdict(measure: str, diff: float) -> str:
    if abs(diff) <= _CLOSE[measure]:
        return "close"
    if measure == "mean_instructed_minus_baseline":
        return "ours instructs fewer" if diff < 0 else "ours instructs more"
    return "ours lower" if diff < 0 else "ours higher"


def _lean(reps: float) -> str:
    """Which side of the hidden baseline a mean instructed - baseline falls on, in words."""
    if abs(reps) <= _CLOSE["mean_instructed_minus_baseline"]:
        return "about on the baseline"
    return "above the baseline" if reps > 0 else "below the baseline"


def _policy(summary: dict[str, Any], name: str | None) -> dict[str, Any] | None:
    return next((p for p in summary["policies"] if p["name"] == name), None)


def _versus(ours: float, paper: float, measure: str) -> str:
    """'close to', 'above' or 'below': ours against the paper's number, in words."""
    if abs(ours - paper) <= _CLOSE[measure]:
        return "close to"
    return "above" if ours > paper else "below"


def _tolerance_sentence(primary: str, policy: dict[str, Any]) -> str | None:
    """Whether ``primary`` asks more of high performers than of low ones, as the paper's did."""
    by_tol = {g["tolerance"]: g["mean_instructed_minus_baseline"] for g in policy["tolerances"]}
    if "low" not in by_tol or "high" not in by_tol:
        return None
    low, high = by_tol["low"], by_tol["high"]
    numbers = f"instructed − baseline {high:+.2f} reps for high performers, {low:+.2f} for low"
    gap = high - low
    if abs(gap) <= _CLOSE["mean_instructed_minus_baseline"]:
        return (
            "The paper's agent asked more of high performers than of low ones; "
            f"`{primary}` treats the two about alike over this plan's patients and daily "
            f"patterns ({numbers})."
        )
    if gap > 0:
        return (
            f"As the paper's agent did, `{primary}` asks more of high performers, relative to "
            f"their baseline, than of low ones over this plan's patients and daily patterns "
            f"({numbers})."
        )
    return (
        "Unlike the paper's agent, which asked more of high performers than of low ones, "
        f"`{primary}` asks more of low performers, relative to their baseline, over this "
        f"plan's patients and daily patterns ({numbers})."
    )


def _why_different(
    summary: dict[str, Any], primary: str | None, rows: list[dict[str, Any]]
) -> list[str]:
    """Why ours can differ from the paper's numbers: each reading worded from this run's own."""
    noise = sorted(set(summary["noise_sd"].values()))
    levels = ", ".join(decimals(x, 1) for x in noise)
    default = " (the profiles' default)" if noise == [0.5] else ""
    one = "one noise level" if len(noise) == 1 else "these noise levels"
    lines = [
        "Why our numbers can differ from the paper's, and what this run shows:",
        "",
        "- **Pattern shapes and noise are ours.** The paper names the six daily patterns but "
        "gives no curves or noise level; this run used the pattern files listed above (shapes "
        'and reasons in docs/model.md, "Daily patterns") and a baseline noise of '
        f"{levels} reps (standard deviation){default}. Noise is the setting that moves results "
        f'most (docs/model.md, "Baseline reps"); this run used {one} only, so it does not '
        "measure how far another level would move these numbers (`evaluate.noise_sd` sets it).",
        "- **The PE mapping's details.** The paper describes the exertion mapping in words; we "
        'follow the formula in docs/model.md, "Perceived exertion (PE)" (Table I anchors at '
        "one rep, linear to 0 or 10 at five reps).",
    ]
    learned = [p["name"] for p in summary["policies"] if p["kind"] == "learned"]
    if learned:
        lines.append(
            "- **One training run each.** The paper reports one trained PPO agent; each learned "
            f"policy here ({', '.join(f'`{n}`' for n in learned)}) is one training run with its "
            "configured seed, so neither this report nor the paper measures how much the "
            "numbers vary between training seeds."
        )
    lean = reps_lean(rows, primary) if primary else None
    policy = _policy(summary, primary)
    if lean is not None and policy is not None:
        text = (
            'An agent on the paper\'s state cannot tell "stopped at the instruction" from "at '
            'capacity", so it must guess which side of the hidden baseline to err on, and '
            'how dear each mistake is depends on the tolerance (docs/model.md, "Reward '
            f"(Eq. 2)\"). Over the {lean.n} instructed − baseline numbers above, the paper's "
            f"agent averaged {lean.paper:+.2f} reps ({_lean(lean.paper)}) and `{primary}` "
            f"{lean.ours:+.2f} ({_lean(lean.ours)})"
        )
        if _lean(lean.ours) == _lean(lean.paper) == "about on the baseline":
            text += ": neither errs by much"
        elif _lean(lean.ours) == _lean(lean.paper):
            text += ": both err the same way"
        else:
            text += ": they err differently"
        if abs(abs(lean.ours) - abs(lean.paper)) <= 0.005:
            text += ", equally far from the baseline."
        elif abs(lean.ours) < abs(lean.paper):
            text += f", and `{primary}` is nearer the baseline on average."
        else:
            text += ", and the paper's agent is nearer the baseline on average."
        oracle = _policy(summary, "oracle")
        if oracle is not None:
            text += (
                " The oracle, which sees the baseline, averaged "
                f"{oracle['mean_instructed_minus_baseline']:+.2f} over this plan's patients "
                "and daily patterns."
            )
        tolerance = _tolerance_sentence(primary, policy) if primary else None
        if tolerance:
            text += " " + tolerance
        lines.append(f"- **Which way to err.** {text}")
    elsewhere = _trained_elsewhere(summary)
    if elsewhere:
        lines.append(
            "- **Training plan.** "
            + ", ".join(f"`{n}`" for n in elsewhere)
            + (" was" if len(elsewhere) == 1 else " were")
            + " trained on another plan (see the note under the policy table), so the numbers "
            "here measure how a policy carries over to this plan's goals; the paper does not "
            "say which plan its agent was trained on for these figures."
        )
    return [*lines, ""]


def _comparison(summary: dict[str, Any]) -> list[str]:
    rows = summary["paper_comparison"]
    learned = [p["name"] for p in summary["policies"] if p["kind"] == "learned"]
    context = [
        n for n in ("belief", "heuristic") if any(p["name"] == n for p in summary["policies"])
    ]
    names = learned + context
    primary = "paper_ppo" if "paper_ppo" in learned else (names[0] if names else None)
    if primary == "paper_ppo":
        whose = "our run of that set-up is `paper_ppo`, and the verdict column compares it"
    elif primary is not None:
        whose = (
            f"this plan has no `paper_ppo`, so the verdict column compares `{primary}`, "
            "which is not the paper's set-up"
        )
    else:
        whose = "this plan has no learned or model-based policy to compare"
    lines = [
        "## Beside the paper",
        "",
        "Every number of the paper's Results section that this plan reproduces, with ours",
        "(value, and in brackets ours − paper). The paper's agent is PPO trained for 100,000",
        f"steps on the paper's state; {whose} (close: within 0.5 reward, 0.25 reps or 0.3 PE).",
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
                "—" if ours is None else f"{decimals(ours['value'])} ({ours['difference']:+.2f})"
            )
        main = row["ours"].get(primary) if primary else None
        verdict = _verdict(row["measure"], main["difference"]) if main else "—"
        if main:
            verdicts.append((row, main, verdict))
        day = day_title(summary, row["pattern"]) if row["pattern"] else "all"
        lines.append(
            f"| {row['label']} | {day} | {row['tolerance'] or 'all'} | "
            f"{decimals(row['paper'])} | " + " | ".join(cells) + f" | {verdict} |"
        )
    primary_policy = _policy(summary, primary)
    training = primary_policy.get("final_training_reward") if primary_policy else None
    headline = next(
        (r for r in rows if r["measure"] == "mean_episode_reward" and r["pattern"] is None),
        None,
    )
    lines.append("")
    if training is not None and headline is not None:
        lines.append(
            f"The paper's {decimals(headline['paper'], 1)} is the average episode reward of its "
            f"agent; `{primary}`'s own average over its last training episodes was "
            f"{decimals(training)}, {_versus(training, headline['paper'], 'mean_episode_reward')} "
            "the paper's, and its evaluation above is over the fixed evaluation cohort and seed."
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
            day = day_title(summary, row["pattern"]) if row["pattern"] else "all days"
            lines.append(
                f"- {row['label']}, {day}, "
                f"{row['tolerance'] or 'all'} tolerance: paper {decimals(row['paper'])}, ours "
                f"{decimals(main['value'])} ({verdict})."
            )
        lines.append("")
    return [*lines, *_why_different(summary, primary, rows)]


def _reward_range(summary: dict[str, Any]) -> str:
    """The best possible episode reward, where the report knows it."""
    if summary["reward"] == "paper_eq2":
        return f"an episode's best possible reward is {summary['plan']['n_sets']} (1 per set)."
    return "its best possible value per set is the top of the reward file's `clip`."


def _reading_guide(summary: dict[str, Any]) -> list[str]:
    """What the mean episode reward measures, and what the oracle marks, when they apply."""
    if summary["reward"] == "paper_eq2":
        lines = [
            "Mean episode reward: how close the instructions came to what each patient could do",
            "(reps achieved relative to capacity, and perceived exertion near a "
            f"{borg_words(3.0)} 3).",
        ]
    else:
        lines = [f"Mean episode reward: the sum over the session of `{summary['reward']}`."]
    if _policy(summary, "oracle") is not None:
        lines.append("`oracle` knows each patient's hidden capacity and marks the ceiling.")
    return lines


def _logs_line(summary: dict[str, Any]) -> str:
    files = {"parquet": "`sets.parquet`", "csv": "`sets.csv`", "jsonl": "`sets.jsonl.gz`"}
    return ", ".join(files[f] for f in summary.get("logs", ["parquet"]))


def report_markdown(
    summary: dict[str, Any], exercise_titles: Mapping[str, str] | None = None
) -> str:
    """The whole report as Markdown (figures linked relative to the report folder); the
    blocks' exercises by their catalogue titles in ``exercise_titles`` where given (the
    summary keeps the ids)."""
    plan = summary["plan"]
    named = exercise_titles or {}
    blocks = ", ".join(named.get(b, b) for b in plan["blocks"])
    noise = sorted(set(summary["noise_sd"].values()))
    titles = summary.get("pattern_titles") or {}
    lines = [
        f"# {plan['title'] or plan['name']}",
        "",
        *happened_paragraphs(summary),
        *meaning_paragraphs(summary),
        f"Plan `{plan['name']}` ({plan['file']}): ability {plan['ability']}, phases "
        f"{' then '.join(plan['phases'])}, blocks {blocks}, "
        f"{plan['n_sets']} sets; goal reps per set {plan['goal_reps']}. The robot asks about "
        f"exertion {_FEEDBACK[plan['feedback']]}.",
        "",
        *(_glossary(summary) if "pattern_titles" in summary else []),
        "## Settings that move results",
        "",
        f"- **Baseline noise** (standard deviation of each set's capacity, reps): "
        f"{', '.join(decimals(x, 1) for x in noise)}. This is the setting that moves results most "
        '(docs/model.md, "Baseline reps").',
        f"- **Sessions simulated** per patient and daily pattern: {summary['episodes_per_cell']};"
        f" seed {summary['seed']} (the same seed gives the same numbers).",
        f"- **Reward**: `{summary['reward']}`; " + _reward_range(summary),
        f"- **Patients**: {', '.join(summary['patients'])}. **Days**: "
        f"{', '.join(titles.get(k, k) for k in summary['patterns'])}.",
        "",
        "## How each policy did",
        "",
        *_reading_guide(summary),
        "",
        *policy_table(summary),
        "",
        *_elsewhere_note(summary),
        "![reward per policy, patient and daily pattern](figures/reward_by_cell.png)",
        "",
        *(_comparison(summary) if "paper_comparison" in summary else []),
        "## By patient group and daily pattern",
        "",
        "Instructed − baseline: positive means the robot asked for more reps than the patient",
        "could do that day (over-exertion); negative means it held back.",
        "",
        *(
            line
            for p in summary["policies"]
            for line in cell_tables(p, summary["plan"].get("safety") is not None, titles)
        ),
        *_safety_section(summary),
        "## Figures",
        "",
        "For each policy, one panel per day: instructed (solid) and baseline (dashed) reps per",
        "set, and exertion per set, averaged per tolerance group over the sessions that played",
        "the set. A set a safety limit skipped (its block or the session stopped) is left out of",
        "the averages, not counted as 0 reps at exertion 0; an open circle on the goal line marks",
        "a set some sessions skipped (`played` in `summary.json` gives the share per set).",
        "",
        *(f"![{fig['policy']}]({fig['file']})" for fig in summary["figures"]),
        "",
        "## Files",
        "",
        "- `summary.json`: every number above, machine-readable.",
        f"- {_logs_line(summary)}: one row per simulated set; see `data_dictionary.md`.",
        "- `figures/`: the PNG figures.",
        "",
    ]
    return "\n".join(lines)

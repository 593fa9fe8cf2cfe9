"""``report.md`` and its figures in clinical words (issue 25, items 6-9).

A small stroke plan (short sets, exertion asked after every set, a stop after two very
hard answers and the block ended after one) is run once; what the report says about
sessions that ended early and blocks that were stopped, and the per-set curves of the
figures, are checked against the per-set log the run wrote (read back with csv, counted
here by hand), not against the code that words or averages them.
"""

from __future__ import annotations

import gzip
import json
from collections import defaultdict
from pathlib import Path
from typing import Any

import pytest

from physio_dsl.cli import main
from physio_dsl.report.happened import happened_paragraphs
from physio_dsl.report.markdown import report_markdown
from tests.test_report_text import BELOW

PLAN = """\
kind: plan
name: stroke_run
title: After a left-sided stroke, ability 2
ability: 2
side: left
phases: [assistive, active]
goal_reps:
  assistive: {abduction: 5, flexion: 4, rotation: 3}
  active: {abduction: 4, flexion: 3, rotation: 3}
feedback: after_set
safety:
  min_reps: 3
  max_reps: 8
  max_increase: 1
  stop_if_pe_at_least: 7
  on_high_pe: end_block
  max_sets_at_high_pe: {pe_at_least: 7, sets: 2}
evaluate:
  patients: [low_performer, average_performer]
  patterns: [struggling_day, linear]
  policies: [fixed, heuristic]
  episodes: 20
  seed: 2
"""


@pytest.fixture(scope="module")
def run(tmp_path_factory, jit) -> tuple[dict[str, Any], str, list[dict[str, str]]]:
    folder = tmp_path_factory.mktemp("clinical")
    (folder / "stroke.yaml").write_text(PLAN, encoding="utf-8")
    out = folder / "reports"
    code = main(["run", str(folder / "stroke.yaml"), "--out", str(out), "--logs", "jsonl"])
    assert code == 0
    report = out / "stroke_run"
    summary = json.loads((report / "summary.json").read_text())
    with gzip.open(report / "sets.jsonl.gz", "rt") as f:
        rows = [json.loads(line) for line in f]
    return summary, (report / "report.md").read_text(), rows


def _sessions(rows: list[dict[str, Any]]) -> dict[tuple[str, int], list[dict[str, Any]]]:
    """Each policy's sessions, their sets in order (from the log)."""
    out: dict[tuple[str, int], list[dict[str, Any]]] = defaultdict(list)
    for r in rows:
        out[(r["policy"], r["episode"])].append(r)
    return {k: sorted(v, key=lambda r: r["set"]) for k, v in out.items()}


def test_the_report_opens_with_what_happened_to_the_patients(run):
    """Item 6: sessions ended early and blocks stopped, per policy, day and patient group,
    before any reward; the counts are the log's."""
    summary, text, rows = run
    assert text.startswith(
        "# After a left-sided stroke, ability 2\n\n**What happened to the patients.** "
        "Sessions that ended before their last set, and blocks whose remaining sets were "
        "skipped after a high exertion (the plan's limits: 2 answers of exertion 7 or more end "
        "the session; an answer of 7 or more ends that exercise's block), per policy, day and "
        "patient group:\n\n- `fixed`, on a struggling day: for low-tolerance patients "
    )
    assert text.index("**What happened") < text.index("averaged a reward")
    ended: dict[tuple[str, str, str], int] = defaultdict(int)
    blocks: dict[tuple[str, str, str], int] = defaultdict(int)
    for (policy, _), sets in _sessions(rows).items():
        key = (policy, sets[0]["pattern"], sets[0]["tolerance"])
        ended[key] += sets[-1]["instructed_reps"] == 0
        stopped = {
            r["block"]
            for r in sets
            if r["instructed_reps"] == 0 and r["shield"] == "stop_if_pe_at_least"
        }
        blocks[key] += len(stopped)
    sessions = _sessions(rows)
    assert len(sessions) == 2 * 2 * 2 * 20 and all(len(v) == 18 for v in sessions.values())
    low = ("fixed", "struggling_day", "low")
    assert ended[low] > 10  # the premise: most of these sessions ended early
    lines = text.split("\n\n", 2)[2].split("\n\n", 1)[0].splitlines()
    said = 0
    for (policy, pattern, tol), n in ended.items():
        day = {"struggling_day": "a struggling day", "linear": "a linear day"}[pattern]
        line = next((ln for ln in lines if ln.startswith(f"- `{policy}`, on {day}:")), "")
        if n:
            assert f"for {tol}-tolerance patients {n} of 20 sessions ended early" in line
            said += 1
        if n and blocks[(policy, pattern, tol)]:
            assert f"ended early and {blocks[(policy, pattern, tol)]} block" in line
        if not n and not blocks[(policy, pattern, tol)]:
            assert f"for {tol}-tolerance patients" not in line
    assert said >= 2


def test_skipped_sets_are_left_out_of_the_figures_curves(run):
    """Item 7: a stopped session's skipped sets are not averaged in as 0 reps at PE 0."""
    summary, text, rows = run
    played: dict[tuple[str, str, str, int], list[dict[str, Any]]] = defaultdict(list)
    every: dict[tuple[str, str, str, int], int] = defaultdict(int)
    for r in rows:
        key = (r["policy"], r["pattern"], r["tolerance"], r["set"] - 1)
        every[key] += 1
        if r["instructed_reps"] > 0:
            played[key].append(r)
    checked = 0
    for policy in summary["policies"]:
        for pattern, by_tol in policy["per_set"].items():
            for tol, curves in by_tol.items():
                for s in range(18):
                    key = (policy["name"], pattern, tol, s)
                    sets = played[key]
                    assert curves["played"][s] == pytest.approx(len(sets) / every[key])
                    if not sets:
                        assert curves["instructed"][s] is None and curves["pe"][s] is None
                        continue
                    mean = sum(r["instructed_reps"] for r in sets) / len(sets)
                    pe = sum(r["pe_score"] for r in sets) / len(sets)
                    assert curves["instructed"][s] == pytest.approx(mean, abs=1e-6)
                    assert curves["pe"][s] == pytest.approx(pe, abs=1e-6)
                    checked += len(sets) < every[key]
    assert checked > 0  # some set was skipped in some session and left out
    assert "left out of\nthe averages, not counted as 0 reps at exertion 0" in text


def test_the_safety_section_speaks_as_show_does_and_only_of_rules_that_apply(run, capsys):
    """Item 8: no raw settings, no rest_seconds for a plan that ends the block."""
    summary, text, _ = run
    section = text[text.index("## Safety limits") : text.index("## Figures")]
    assert (
        "- When the patient answers with an exertion of 7 (very hard) or more, the rest of "
        "that block is skipped." in section
    )
    assert "- Every set asks for 3 to 8 reps." in section
    assert "rest_seconds" not in section and "{'" not in section and "`min_reps: 3`" not in section
    assert "skipped: session ended after high exertion (`max_sets_at_high_pe`): " in section
    plan = Path(summary["plan"]["file"])
    assert main(["show", str(plan), "--json"]) == 0
    shown = json.loads(capsys.readouterr().out)["safety_words"]
    for sentence in shown:
        assert f"- {sentence}\n" in section


def test_days_by_their_titles_and_a_glossary(run):
    """Item 9: one wording for days (titles), a short glossary, natural exertion words, and
    each paragraph says why it picks its two days."""
    _, text, _ = run
    assert "| low | Struggling day |" in text and "| low | struggling_day |" not in text
    assert "`linear`" not in text and "`struggling_day`" not in text
    glossary = text[text.index("## Words used here") : text.index("## Settings")]
    for term in ("Reward, of a possible 18", "Baseline", "Instructed − baseline", "Exertion"):
        assert f"- **{term}" in glossary
    assert "near very hard (PE" not in text and "exertion was near" not in text
    assert "the day it asked the most of the patients" in text
    assert "the day it asked the least" in text
    assert "**Days**: Struggling day, Linear." in text


def _stopped(ended: int, blocks: int, with_block: int, sessions: int = 20) -> dict[str, Any]:
    return {
        "sessions": sessions,
        "ended_early": ended,
        "blocks_stopped": blocks,
        "sessions_with_a_block_stopped": with_block,
        "sets_skipped": 0,
    }


def test_what_happened_in_words_by_hand():
    """The opening's sentences for hand-made counts: summed per tolerance group, a policy
    with nothing to report said to, and no opening for a summary without counts."""
    summary = json.loads(json.dumps(BELOW))
    summary["plan"]["safety"] = {"max_sets_at_high_pe": {"pe_at_least": 8.0, "sets": 2}}
    oracle, agent = summary["policies"]
    oracle["stopped"] = [
        {"patient": "low_performer", "tolerance": "low", "pattern": "good_day", **_stopped(0, 0, 0)}
    ]
    agent["stopped"] = [
        {"patient": "a", "tolerance": "low", "pattern": "struggling_day", **_stopped(9, 0, 0)},
        {"patient": "b", "tolerance": "low", "pattern": "struggling_day", **_stopped(7, 2, 1)},
        {"patient": "c", "tolerance": "high", "pattern": "struggling_day", **_stopped(0, 1, 1)},
    ]
    assert happened_paragraphs(summary) == [
        "**What happened to the patients.** Sessions that ended before their last set, and "
        "blocks whose remaining sets were skipped after a high exertion (the plan's limits: 2 "
        "answers of exertion 8 or more end the session), per policy, day and patient group:",
        "",
        "- `oracle`: no session ended early and no block was stopped.",
        "- `paper_ppo`, on a struggling day: for low-tolerance patients 16 of 40 sessions ended "
        "early and 2 blocks were stopped (in 1 session); for high-tolerance patients 1 block "
        "was stopped (in 1 of 20 sessions).",
        "",
    ]
    for policy in summary["policies"]:
        for cell in policy["stopped"]:
            cell.update(ended_early=0, blocks_stopped=0, sessions_with_a_block_stopped=0)
    assert happened_paragraphs(summary)[0] == (
        "**What happened to the patients.** No session ended early and no block was stopped, "
        "under any policy (the plan's limits: 2 answers of exertion 8 or more end the session)."
    )
    summary["plan"]["safety"] = None
    assert happened_paragraphs(summary)[0].endswith(
        "Every simulated session ran all 18 sets: this plan has no limit that ends a session "
        "or an exercise early."
    )
    assert happened_paragraphs(BELOW) == []
    assert report_markdown(BELOW).startswith("# Paper evaluation plan\n\n**`oracle`**")

"""stop_if_pain end to end: simulated patients who report pain at their declared rates,
the rule acting on it in ``physio sim``, ``physio eval``'s count of it, ``physio show``'s
words, and what the simulated patient says read back at the level it drew."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import pytest
import yaml

from physio_dsl.cli import main
from physio_dsl.perception import interpret_exertion
from physio_dsl.session import SessionEngine

ROOT = Path(__file__).resolve().parent.parent
PAIN = {"mentioned_rate": 0.1, "strong_rate": 0.05, "body_part": "knee"}


def _library(folder: Path, pain: dict[str, Any] | None, safety: dict[str, Any]) -> Path:
    """The paper plan asking after every set with ``safety``, and a copy of the shipped
    average performer (``sore``) who reports pain at the rates ``pain`` declares."""
    patients = folder / "patients"
    patients.mkdir(parents=True)
    (patients / "patterns").symlink_to(ROOT / "patients" / "patterns", target_is_directory=True)
    profile = yaml.safe_load((ROOT / "patients" / "average_performer.yaml").read_text())
    profile["id"] = "sore"
    if pain is not None:
        profile["pain"] = pain
    (patients / "sore.yaml").write_text(yaml.safe_dump(profile, sort_keys=False))
    plan = yaml.safe_load((ROOT / "plans" / "paper_uniform_10.yaml").read_text())
    plan.update(feedback="after_set", safety=safety)
    plan["evaluate"].update(
        patients=["sore"], patterns=["linear", "good_day"], policies=["fixed", "heuristic"]
    )
    path = folder / "plan.yaml"
    path.write_text(yaml.safe_dump(plan, sort_keys=False))
    return path


def _sim(plan: Path, out: Path, *args: str) -> list[dict[str, Any]]:
    assert (
        main(["sim", str(plan), "--episodes", "300", "--seed", "4", *args, "--out", str(out)]) == 0
    )
    return [json.loads(line) for line in out.read_text().splitlines()]


def _sessions(records: list[dict[str, Any]]) -> list[list[dict[str, Any]]]:
    by: dict[tuple[str, int], list[dict[str, Any]]] = {}
    for r in records:
        by.setdefault((r["pattern"], r["episode"]), []).append(r)
    return list(by.values())


def test_simulated_pain_comes_at_the_declared_rates_and_stops_the_session(jit, tmp_path, capsys):
    plan = _library(tmp_path, PAIN, {"stop_if_pain": "strong"})
    records = _sim(plan, tmp_path / "sim.jsonl")
    assert (
        "pain" in records[0]
        and list(records[0]).index("pain") == list(records[0]).index("reported_pe") + 1
    )
    answered = [r for r in records if r["pe_asked"]]
    said = [r["pain"] for r in answered]
    assert all(r["pain"] is None for r in records if not r["pe_asked"])
    # Every answer reports pain independently: binomial counts within 4 standard deviations.
    for level, rate in (("strong", 0.05), ("mentioned", 0.1)):
        n = len(said)
        assert abs(said.count(level) - n * rate) < 4 * math.sqrt(n * rate * (1 - rate)), level
    stopped = 0
    for session in _sessions(records):
        hurt = False
        for r in session:
            if hurt:  # after a strong pain every set is skipped, by the pain rule
                assert (r["instructed_reps"], r["shield"], r["pain"]) == (0, "stop_if_pain", None)
                stopped += 1
            else:
                assert r["instructed_reps"] > 0 and r["shield"] != "stop_if_pain"
            hurt = hurt or r["pain"] == "strong"
    assert stopped > 1000
    # physio eval counts the rule with the others, on the same sessions.
    capsys.readouterr()
    args = ["eval", str(plan), "--policy", "heuristic", "--episodes", "300", "--seed", "4"]
    assert main([*args, "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["shield_rules"] == {"stop_if_pain": stopped}
    assert summary["shield_activations"] == stopped


def test_pain_moves_no_other_draw(jit, tmp_path):
    # The same sessions with and without pain reports, and no pain rule: identical apart
    # from the pain column (its own random stream).
    with_pain = _sim(_library(tmp_path / "a", PAIN, {"max_reps": 12}), tmp_path / "a.jsonl")
    without = _sim(_library(tmp_path / "b", None, {"max_reps": 12}), tmp_path / "b.jsonl")
    assert "pain" not in without[0]
    assert [{k: v for k, v in r.items() if k != "pain"} for r in with_pain] == without


def test_the_simulated_patient_says_the_pain_it_reports(jit, tmp_path):
    plan = _library(tmp_path, {"mentioned_rate": 0.3, "strong_rate": 0.2}, {"max_reps": 15})
    heard = {"none": 0, "mentioned": 0, "strong": 0}
    for seed in range(4):
        engine = SessionEngine.from_plan(plan, "sore", "linear", policy="heuristic", seed=seed)
        while not engine.done:
            record = engine.play_model()
            said, drawn = record.reply.answer, record.outcome.pain
            if said is None:
                continue
            heard[drawn] += 1
            if drawn == "none":  # the answer bank's own words ("Still painful ...") stand
                continue
            reading = interpret_exertion(said, "rules")
            # The interpreter reads back the level drawn, and the profile's default part.
            assert (reading.pain, reading.body_part) == (drawn, "shoulder"), said
    assert min(heard.values()) >= 5, heard


@pytest.mark.parametrize(
    "safety, sentence",
    [
        (
            {"stop_if_pain": "strong"},
            "When the patient reports a strong pain in an answer (sharp, severe), the session "
            "ends: the remaining sets are skipped.",
        ),
        (
            {"stop_if_pain": "mentioned", "on_pain": "rest", "rest_seconds": 90},
            "When the patient reports any pain in an answer, the robot announces a rest of 90 "
            "seconds and the next set asks for no more than the one before.",
        ),
        (
            {"stop_if_pain": "mentioned", "on_pain": "end_block"},
            "When the patient reports any pain in an answer, the rest of that block is skipped.",
        ),
    ],
)
def test_show_says_the_pain_rule_in_words(tmp_path, capsys, safety, sentence):
    plan = _library(tmp_path, None, safety)
    capsys.readouterr()
    assert main(["show", str(plan)]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert sentence in out

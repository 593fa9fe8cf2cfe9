"""SessionRunner without Textual: what a walkthrough shows, controls and the exported log."""

from __future__ import annotations

import json

import numpy as np
import pytest

from physio_dsl.errors import PhysioError
from physio_dsl.sim.simulate import simulate
from physio_dsl.walkthrough import roleplay
from physio_dsl.walkthrough.roleplay import pain_from_answer
from physio_dsl.walkthrough.runner import (
    SessionRunner,
    animation_frames,
    borg_label,
    exertion_from_answer,
)


def make(plan, policy="heuristic", seed=1, pattern="struggling_day"):
    return SessionRunner.from_plan(plan, "low_performer", pattern, policy, seed)


def test_first_instruction_is_the_first_set(plan):
    r = make(plan)
    ins = r.instruction
    assert ins is not None and ins.set_number == 1 and ins.n_sets == 18
    assert (ins.phase, ins.mode, ins.exercise, ins.set_in_block) == (1, "assistive", "abduction", 1)
    # heuristic starts at the plan's goal
    assert ins.instructed_reps == 10
    assert ins.spoken == "Do 10 reps of assistive abduction with your right arm."
    assert ins.action_string == "instruct-assistive-abduction-set-1-reps-10"
    assert "10 ×" in ins.caption and ins.prop == "with a stick"
    assert len(ins.frames) == 4 and all(len(f) == 6 for f in ins.frames)


def test_full_session_matches_the_batch_simulation(plan):
    """Stepping with a built-in policy gives the same records as ``physio sim``."""
    r = make(plan, policy="random", seed=3)
    while not r.done:
        r.step()
    m = r.model
    sim = simulate(
        m,
        "random",
        np.array([m.patient_ids.index("low_performer")]),
        np.array([m.pattern_ids.index("struggling_day")]),
        seed=3,
    )
    expected = list(sim.records())
    got = list(r.records())
    assert len(got) == 18
    for e, g in zip(expected, got, strict=True):
        assert list(g)[: len(e)] == list(e)  # same keys, same order, extras after
        assert {k: g[k] for k in e} == e


def test_questions_and_answers_only_after_each_block(plan):
    r = make(plan)
    while not r.done:
        r.step()
    asked = [rec.outcome.set_number for rec in r.sets if rec.reply.asked]
    assert asked == [3, 6, 9, 12, 15, 18]
    bank = {a for band in r.patient.answers for a in band.answers}
    for rec in r.sets:
        if rec.reply.asked:
            assert rec.reply.question and rec.reply.question.endswith("?")
            assert rec.reply.answer in bank
            band = next(b for b in r.patient.answers if b.label == rec.reply.pe_label)
            assert rec.reply.answer in band.answers
        else:
            assert rec.reply.question is None and rec.reply.answer is None
    assert r.total_reward == pytest.approx(sum(rec.outcome.reward for rec in r.sets))
    assert r.sets[-1].total_reward == pytest.approx(r.total_reward)


def test_every_question_the_walkthrough_asks_is_one_show_lists(plan, capsys):
    """Issue 25, item 10: show promised one question while the TUI asked another; the
    questions asked over many sessions are exactly the wordings show lists."""
    import json

    from physio_dsl.cli import main

    assert main(["show", str(plan), "--json"]) == 0
    listed = json.loads(capsys.readouterr().out)["questions"]
    asked = set()
    for seed in range(12):
        r = make(plan, seed=seed)
        while not r.done:
            r.step()
        asked |= {rec.reply.question for rec in r.sets if rec.reply.asked}
    assert asked == set(listed)


@pytest.mark.parametrize(
    ("feedback", "asked", "note"),
    [
        ("after_set", list(range(1, 19)), None),
        ("never", [], "This plan never asks about exertion."),
    ],
)
def test_the_robot_asks_as_the_plan_says(plan, tmp_path, feedback, asked, note):
    from tui.render import patient_text

    text = plan.read_text(encoding="utf-8").replace("../", f"{plan.parent.parent}/")
    copy = tmp_path / "plan.yaml"
    copy.write_text(text.replace("feedback: after_block", f"feedback: {feedback}"))
    r = make(copy)
    assert [slot.asks_pe for slot in r.layout()] == r.bundle.plan.asks_exertion()
    r.step()
    if note is not None:
        assert note in patient_text(r, 80, 20).plain
    while not r.done:
        r.step()
    assert [rec.outcome.set_number for rec in r.sets if rec.reply.asked] == asked
    assert [row["pe_asked"] for row in r.records()] == r.bundle.plan.asks_exertion()


def test_same_seed_same_session_new_seed_differs(plan):
    a, b = make(plan, "random", 5), make(plan, "random", 5)
    for _ in range(18):
        a.step(), b.step()
    assert list(a.records()) == list(b.records())
    b.restart()
    assert b.seed == 6 and b.set_number == 1 and not b.sets
    for _ in range(18):
        b.step()
    assert [x["instructed_reps"] for x in a.records()] != [
        x["instructed_reps"] for x in b.records()
    ]


def test_wizard_override_instructs_typed_reps(plan):
    r = make(plan)
    suggested = r.instruction.instructed_reps
    rec = r.step_wizard(4)
    assert rec.instruction.source == "wizard" and rec.instruction.action_index == -1
    assert rec.outcome.instructed_reps == 4 and rec.agent.chosen >= 0
    assert rec.instruction.action_string.endswith("reps-4")
    assert rec.outcome.achieved_reps == min(4, rec.outcome.baseline_reps)
    assert suggested == 10
    with pytest.raises(PhysioError, match="between 1 and 100"):
        r.step_wizard(0)


def test_roleplay_uses_typed_reps_and_answer(plan):
    r = make(plan)
    r.step(), r.step()
    rec = r.step_roleplay(5, "7")  # set 3 ends the block: the robot asks
    assert rec.outcome.achieved_reps == 5 and rec.outcome.pe_score == 7.0
    assert rec.reply.source == "role-play" and rec.reply.answer == "7"
    assert rec.reply.pe_label == "very hard"
    row = list(r.records())[-1]
    assert row["source"] == "role-play" and row["answer"] == "7" and row["pe_score"] == 7.0
    with pytest.raises(PhysioError, match="between 0 and 10"):
        r.step_roleplay(5, "11")


def test_a_typed_answer_is_a_number_or_words_the_recogniser_reads():
    assert exertion_from_answer(" 4.5 ") == 4.5
    assert exertion_from_answer("that was really hard") >= 5.0  # "hard" is 5 on CR10
    assert pain_from_answer("a sharp pain in my shoulder") == "strong"
    assert pain_from_answer("7") == "none"
    with pytest.raises(PhysioError, match="between 0 and 10"):
        exertion_from_answer("12")
    with pytest.raises(PhysioError, match="could not read an exertion score"):
        exertion_from_answer("what time is the bus")


def test_agent_view_and_values(plan):
    r = make(plan, policy="oracle")
    agent = r.agent
    assert [f.name for f in agent.features] == ["set", "tolerance", "avg_reps"]
    assert agent.features[0].label == "set 1" and agent.features[1].label == "low"
    assert agent.values is not None and len(agent.values) == len(agent.actions) == 15
    assert agent.values_kind == "value"
    assert agent.chosen == int(np.argmax(agent.values))
    assert make(plan, policy="heuristic").agent.values is None
    assert make(plan, policy="random").agent.values_kind == "probability"


def test_policy_acts_once_per_set(plan):
    """Looking at the next set twice must not consume the random policy's draws."""
    a, b = make(plan, "random", 9), make(plan, "random", 9)
    for _ in range(18):
        _ = a.instruction, a.agent, a.instruction
        a.step()
        b.step()
    assert list(a.records()) == list(b.records())


def test_baseline_hidden_until_revealed(plan):
    r = make(plan)
    assert r.current_baseline() is None
    assert r.toggle_baseline() is True
    assert r.current_baseline() == int(r.core.baseline[0])
    r.toggle_baseline()
    assert r.current_baseline() is None


def test_history_series(plan):
    r = make(plan)
    for _ in range(5):
        r.step()
    h = r.history()
    assert len(h.goal) == 18 and len(h.instructed) == 5 and len(h.pe) == 5
    assert h.cumulative_reward[-1] == pytest.approx(r.total_reward)
    assert list(h.baseline) == [o.baseline_reps for o in r.core.outcomes]


def test_export_is_atomic_jsonl(plan, tmp_path):
    r = make(plan)
    for _ in range(18):
        r.step()
    out = r.export_jsonl(tmp_path / "log.jsonl")
    rows = [json.loads(line) for line in out.read_text().splitlines()]
    assert [row["set"] for row in rows] == list(range(1, 19))
    assert rows[0]["robot_action"] == "instruct-assistive-abduction-set-1-reps-10"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["log.jsonl"]  # no temp file left
    with pytest.raises(PhysioError, match="does not exist"):
        r.export_jsonl(tmp_path / "missing" / "log.jsonl")


def test_over_session_is_an_error(plan):
    r = make(plan)
    for _ in range(18):
        r.step()
    assert r.done and r.instruction is None and r.agent is None
    with pytest.raises(PhysioError, match="session is over"):
        r.step()


def test_unknown_patient_or_policy_is_a_user_error(plan):
    with pytest.raises(PhysioError, match="no patient 'nobody'"):
        SessionRunner.from_plan(plan, "nobody", "linear")
    with pytest.raises(PhysioError, match="neither a built-in policy"):
        SessionRunner.from_plan(plan, "low", "linear", policy="no_such_policy")


def test_patient_file_outside_the_cohort(plan):
    path = plan.parent.parent / "patients" / "high_performer.yaml"
    r = SessionRunner.from_plan(plan, str(path), "linear", "fixed", 0)
    assert r.patient.id == "high_performer" and r.tolerance == "high"
    assert r.step().outcome.instructed_reps == 10


@pytest.mark.parametrize("exercise", ["abduction", "flexion", "rotation"])
def test_animation_differs_per_mode(exercise):
    frames = {m: animation_frames(exercise, m) for m in ("assistive", "active", "resistive")}
    assert frames["assistive"] != frames["active"] != frames["resistive"]
    assert any("=" in line for f in frames["assistive"] for line in f)
    assert any("~" in line for f in frames["resistive"] for line in f)
    assert not any(c in line for f in frames["active"] for line in f for c in "=~")
    # the arm moves: start, middle and end frames differ
    assert len({frames["active"][i] for i in range(3)}) == 3


def test_borg_labels():
    assert borg_label(0.0) == "nothing at all"
    assert borg_label(3.0) == "moderate"
    assert borg_label(2.4) == "light"
    assert borg_label(6.0) == "hard"
    assert borg_label(10.0) == "maximal"


def test_a_tables_never_visited_state_says_so(plan):
    """A learned table with no value for the state shows why, and plays the heuristic."""
    from physio_dsl.agents.tabular import TablePolicy
    from physio_dsl.walkthrough.runner import UNVISITED_NOTE
    from tui.render import agent_text

    r = make(plan)
    rule = make(plan)
    n_states, n_actions = r.model.state.n_states, r.model.actions.shape[0]
    r.policy = TablePolicy("blank", np.zeros((n_states, n_actions)), np.zeros(n_states, bool))
    for _ in range(4):
        agent = r.agent
        assert agent is not None and agent.values is None and agent.note == UNVISITED_NOTE
        assert agent.chosen == rule.agent.chosen
        assert "never visited" in agent_text(r, 60, 30).plain
        r.step()
        rule.step()
    assert make(plan).agent.note is None  # the heuristic's own choice needs no note


def test_short_names_cover_any_catalogued_exercise() -> None:
    """The narrow strip abbreviates every exercise, not only the paper's three."""
    from tui.render import short_name

    assert [short_name(x) for x in ("abduction", "flexion", "rotation")] == ["abd", "flex", "rot"]
    assert short_name("bent_over_row") == "bor"
    assert short_name("lower_trapezius_row") == "ltr"
    assert short_name("pendulum") == "pend"
    assert short_name("scaption") == "scap"


def test_a_typed_answer_is_read_once_for_its_score_and_its_pain(plan, monkeypatch):
    import physio_dsl.perception as perception

    read = []
    real = perception.interpret_exertion

    def counted(text, *args, **kwargs):
        read.append(text)
        return real(text, *args, **kwargs)

    monkeypatch.setattr(perception, "interpret_exertion", counted)
    roleplay._reading.cache_clear()  # an answer an earlier test read would not be read here
    r = make(plan)
    rec = r.step_roleplay(8, "that was quite hard, a twinge in my shoulder")
    assert rec.outcome.pe_score == 5.0 and read == ["that was quite hard, a twinge in my shoulder"]

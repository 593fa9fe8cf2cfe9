"""The config hash names what is trained on, and nothing else."""

from __future__ import annotations

from pathlib import Path

from physio_dsl.agents.choice import choose_algorithm
from physio_dsl.agents.fingerprint import config_hash
from physio_dsl.agents.training import resolve_config
from physio_dsl.compile.training import build_problem

ROOT = Path(__file__).resolve().parents[2]


def _hash(config: Path, plan: Path) -> str:
    problem = build_problem(config, plan)
    choice = choose_algorithm(problem.config.algorithm, int(problem.model.state.n_states))
    resolved = resolve_config(problem, choice, int(choice.settings.steps), 0, Path.cwd())
    return config_hash(resolved, problem)


def _plan_variant(tmp_path: Path, old: str, new: str) -> Path:
    text = (ROOT / "plans" / "paper_uniform_10.yaml").read_text(encoding="utf-8")
    assert old in text
    text = text.replace(old, new).replace("../patients", str(ROOT / "patients"))
    text = text.replace("../policies/", str(ROOT / "policies") + "/")
    path = tmp_path / f"variant_{abs(hash(new))}.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def test_editing_what_a_plan_evaluates_keeps_the_hash(tmp_path):
    config = ROOT / "policies" / "paper_q.yaml"
    base = _hash(config, ROOT / "plans" / "paper_uniform_10.yaml")
    for old, new in [
        ("episodes: 500", "episodes: 20"),
        ("  seed: 0\n", "  seed: 9\n  perception: {pe: {bias: 0.5}}\n"),
        ("title: Paper evaluation plan, 10 reps x 18 sets", "title: Another title"),
        ("    - belief\n", ""),
    ]:
        assert _hash(config, _plan_variant(tmp_path, old, new)) == base, new


def test_changing_the_session_changes_the_hash(tmp_path):
    config = ROOT / "policies" / "paper_q.yaml"
    base = _hash(config, ROOT / "plans" / "paper_uniform_10.yaml")
    for old, new in [
        ("goal_reps: 10", "goal_reps: 9"),
        ("feedback: after_block", "feedback: after_set"),
    ]:
        assert _hash(config, _plan_variant(tmp_path, old, new)) != base, new


def test_pain_rates_are_hashed_when_declared():
    # A profile without pain hashes as it did before pain existed (the key is left out
    # while unset); declaring rates names another patient, so another policy.
    import dataclasses

    from physio_dsl.schema.patient import PainReports

    problem = build_problem(
        ROOT / "policies" / "paper_q.yaml", ROOT / "plans" / "paper_uniform_10.yaml"
    )
    choice = choose_algorithm(problem.config.algorithm, int(problem.model.state.n_states))
    resolved = resolve_config(problem, choice, int(choice.settings.steps), 0, Path.cwd())
    sore = [
        p.model_copy(update={"pain": PainReports(mentioned_rate=0.1)}) for p in problem.patients
    ]
    changed = dataclasses.replace(problem, patients=sore)
    assert config_hash(resolved, changed) != config_hash(resolved, problem)

"""physio ope --method model: the candidate simulated on patients fitted to the logs."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from physio_dsl.cli import main
from physio_dsl.compile.evaluation import plan_model
from physio_dsl.loader import load_plan
from physio_dsl.ope.logs import sessions_from_simulation
from physio_dsl.ope.model import fit_model, model_estimate
from physio_dsl.sim.simulate import simulate
from physio_dsl.twins.session import run_session

from .conftest import PLANS

PLAN = PLANS / "paper_uniform_10.yaml"


def _twin_value(bundle, patient, policy: str, episodes: int) -> float:
    """The policy's mean return on ``patient`` over every declared pattern alike, by the
    pure-Python twin (which imports nothing of compile, sim or kernels)."""
    totals = [
        sum(r["reward"] for r in run_session(bundle.plan, patient, k, bundle.reward, policy, 9, e))
        for k in bundle.patterns
        for e in range(episodes)
    ]
    return float(np.mean(totals))


def test_the_model_recovers_a_known_patients_value_from_deterministic_logs():
    # 600 sessions of a patient unlike the declared average performer (other anchors, more
    # noise) under the heuristic without exploration: no propensity is logged, so no
    # weighting method applies; the model fitted to them values other policies within the
    # fit's and the simulations' error of the twin's truth on the logged patient, not on
    # the declared one.
    bundle = load_plan(PLAN)
    declared = next(p for p in bundle.patients if p.id == "average_performer")
    logged = declared.model_copy(
        update={
            "pe": declared.pe.model_copy(update={"under_1rep": 1.2, "over_1rep": 6.5}),
            "noise_sd": 0.9,
        }
    )
    model = plan_model(bundle, patients=[logged])
    rng = np.random.default_rng(4)
    pi = np.zeros(600, dtype=np.int64)
    ki = rng.integers(0, len(model.pattern_ids), size=600).astype(np.int64)
    logs = sessions_from_simulation(simulate(model, "heuristic", pi, ki, 4))
    assert not logs.has_propensity
    fitted = fit_model(bundle, logs, resamples=20, seed=1)
    (patient,) = fitted.fitted
    assert patient.id == "average_performer" and patient.sessions == 600
    assert patient.params.under_1rep == pytest.approx(1.2, abs=0.1)
    assert patient.params.over_1rep == pytest.approx(6.5, abs=0.1)
    assert patient.params.noise_sd == pytest.approx(0.9, abs=0.08)
    for policy in ("fixed", "heuristic"):
        truth = _twin_value(bundle, logged, policy, 150)
        unlike = _twin_value(bundle, declared, policy, 150)
        found = model_estimate(fitted, policy)
        assert found.method == "model" and found.sessions == 600
        assert abs(truth - unlike) > 0.5, policy  # the fit is what the estimate rests on
        assert found.estimate == pytest.approx(truth, abs=0.25), policy
        assert found.ci_low < found.estimate < found.ci_high


@pytest.fixture(scope="module")
def logs(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("ope_model") / "logs.jsonl"
    assert main(["sim", str(PLAN), "--episodes", "3", "--seed", "2", "--out", str(out)]) == 0
    return out


def test_the_cli_says_what_it_assumes_and_how_many_refits(logs, capsys):
    capsys.readouterr()
    args = ["ope", str(logs), "--policy", "fixed", "--method", "model", "--resamples", "20"]
    assert main([*args, "--json"]) == 0
    captured = capsys.readouterr()
    (row,) = [json.loads(line) for line in captured.out.splitlines()]
    assert row["method"] == "model" and row["resamples"] == 20 and row["sessions"] == 54
    assert row["ci_low"] <= row["ci_high"]
    assert "assumes the plan's model" in captured.err and "error is the fit's" in captured.err
    assert main(args) == 0
    assert "(90% bootstrap over 20 refits)" in capsys.readouterr().out


def test_a_log_whose_fit_fails_is_refused(logs, tmp_path, capsys):
    # No PE heard in any set of one patient's sessions: its anchors cannot be fitted.
    rows = [json.loads(line) for line in logs.read_text().splitlines()]
    for r in rows:
        if r["patient"] == "low_performer":
            r["reported_pe"] = None
    deaf = tmp_path / "deaf.jsonl"
    deaf.write_text("".join(json.dumps(r) + "\n" for r in rows))
    capsys.readouterr()
    assert main(["ope", str(deaf), "--policy", "fixed", "--method", "model"]) == 1
    err = capsys.readouterr().err
    assert "model: no heard PE for patient low_performer" in err
    assert "fixed model: refused: patient 'low_performer' has no heard PE" in err
    assert "Traceback" not in err


def test_an_unknown_method_names_the_model(logs, capsys):
    capsys.readouterr()
    assert main(["ope", str(logs), "--policy", "fixed", "--method", "modle"]) == 1
    assert "unknown --method modle (one of wis, dr, fqe, model)" in capsys.readouterr().err

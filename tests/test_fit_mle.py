"""``physio fit --method mle``: the set likelihood by hand, recovery on simulated and live
logs, and bad input.

The hand computations import nothing of the fit: the baseline's probabilities are written
with ``math.erf`` and the PE mapping from docs/model.md.
"""

from __future__ import annotations

import json
import math
import random
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from physio_dsl.cli import main

pytest.importorskip("scipy")

ROOT = Path(__file__).resolve().parent.parent
PLAN = ROOT / "plans" / "paper_uniform_10.yaml"
SHIPPED = {"high": (1.3, 4.4), "average": (1.8, 5.5), "low": (2.4, 6.0)}


def phi(x: float) -> float:
    return 0.5 * (1.0 + math.erf(x / math.sqrt(2.0)))


def p_baseline(b: int, mu: float, sd: float) -> float:
    """P(max(0, round_half_up(mu + sd z)) = b)."""
    if b == 0:
        return phi((0.5 - mu) / sd)
    return phi((b + 0.5 - mu) / sd) - phi((b - 0.5 - mu) / sd)


def pe_of(d: int, u: float, o: float) -> float:
    """docs/model.md, "Perceived exertion", with the shipped scale (3, 5, 0, 10)."""
    if d == 0:
        return 3.0
    if d >= 5:
        return 10.0
    if d <= -5:
        return 0.0
    if d > 0:
        return o + (10.0 - o) * (d - 1) / 4
    return u - u * (-d - 1) / 4


def normal(x: float, mean: float, sd: float) -> float:
    return math.exp(-0.5 * ((x - mean) / sd) ** 2) / (sd * math.sqrt(2.0 * math.pi))


def test_set_likelihood_against_a_hand_computation() -> None:
    from physio_dsl.fit.likelihood import build_columns, set_loglik
    from physio_dsl.fit.reading import Session, SetRow
    from physio_dsl.schema.patient import PEAnchors

    u, o, tau, sd = 1.4, 5.0, 0.3, 0.6
    mu = [11.3, 8.6, 0.8, 10.2]
    session = Session(
        "s",
        "hand.csv",
        [
            SetRow(1, 10, 10, 10, 1.0),  # all done, PE heard: b = 10, 11, ...
            SetRow(2, 10, 12, 9, 7.0),  # 9 of 12: b = 9, over by 3
            SetRow(3, 10, 6, 1, 10.0),  # one rep: b = 0 or 1, over by 6 or 5
            SetRow(4, 10, 10, 10, None),  # all done, no PE: b >= 10
        ],
    )
    cols = build_columns([session], [np.array(mu)], PEAnchors(under_1rep=1.0, over_1rep=5.0))
    got = set_loglik(cols, u, o, tau, sd)

    # Set 1: b = 10..14 each, and b >= 15 (PE 0) together.
    first = sum(
        p_baseline(b, mu[0], sd) * normal(1.0, pe_of(10 - b, u, o), tau) for b in range(10, 15)
    )
    first += (1.0 - phi((14.5 - mu[0]) / sd)) * normal(1.0, 0.0, tau)
    # Set 2: the baseline is seen; PE at 3 over is o + (10 - o) * 2/4 = 7.5.
    second = p_baseline(9, mu[1], sd) * normal(7.0, 7.5, tau)
    # Set 3: b = 0 (6 over) or 1 (5 over): both PE 10.
    third = (p_baseline(0, mu[2], sd) + p_baseline(1, mu[2], sd)) * normal(10.0, 10.0, tau)
    # Set 4: censored at the instruction, nothing heard.
    fourth = 1.0 - phi((9.5 - mu[3]) / sd)
    expected = [math.log(v) for v in (first, second, third, fourth)]
    assert got == pytest.approx(expected, rel=1e-9, abs=1e-9)


def test_the_fit_maximises_the_likelihood_of_a_tiny_case() -> None:
    """One patient, a few sets whose anchors are seen exactly: the maximum is at them."""
    from physio_dsl.fit.likelihood import build_columns
    from physio_dsl.fit.mle import GroupParams, fit_group
    from physio_dsl.fit.reading import Session, SetRow
    from physio_dsl.schema.patient import PEAnchors

    anchors = PEAnchors(under_1rep=1.0, over_1rep=5.0)
    rows = [
        SetRow(1, 10, 11, 10, pe_of(1, 2.0, 6.2)),  # b = 10, 1 over: 6.2
        SetRow(2, 10, 12, 10, pe_of(2, 2.0, 6.2)),  # 2 over
        SetRow(3, 10, 9, 9, pe_of(-1, 2.0, 6.2)),  # b = 10 most likely: 1 under, 2.0
        SetRow(4, 10, 8, 8, pe_of(-2, 2.0, 6.2)),  # 2 under: 1.5
        SetRow(5, 10, 10, 10, 3.0),
    ]
    cols = build_columns([Session("s", "x", rows)], [np.full(5, 10.0)], anchors)
    p = fit_group(cols, np.ones(1), anchors, GroupParams(1.5, 6.5, 1.0, 0.5), cycles=8)
    assert p.over_1rep == pytest.approx(6.2, abs=1e-3)
    assert p.under_1rep == pytest.approx(2.0, abs=1e-2)


def _check(doc: dict[str, Any], tolerance: float) -> None:
    for g in doc["groups"]:
        u, o = SHIPPED[g["tolerance"]]
        assert abs(g["pe"]["under_1rep"] - u) <= tolerance, g
        assert abs(g["pe"]["over_1rep"] - o) <= tolerance, g
        assert abs(g["noise_sd"] - 0.5) <= 0.1, g


@pytest.mark.parametrize(
    "episodes, within",
    [(4, 0.3), pytest.param(15, 0.1, marks=pytest.mark.slow)],
)
def test_random_policy_all_patterns_recovers_the_shipped_anchors(
    tmp_path: Path, jit, episodes: int, within: float
) -> None:
    """Varying instructions, smaller: the random policy over all six patterns (docs/fitting.md
    has the full size, 400 sessions per patient and pattern)."""
    logs = tmp_path / "random.jsonl"
    args = ["sim", str(PLAN), "--policy", "random", "--episodes", str(episodes), "--seed", "11"]
    assert main([*args, "--out", str(logs)]) == 0
    out = tmp_path / "fitted"
    assert main(["fit", str(logs), "--out", str(out)]) == 0
    doc = json.loads((out / "fit.json").read_text())
    assert doc["settings"]["method"] == "mle" and doc["sessions_total"] == 18 * episodes
    assert [g["tolerance"] for g in doc["groups"]] == ["high", "average", "low"]
    _check(doc, within)
    # The clusters hold their patients, and the profiles written validate.
    for group, by_ex in doc["recorded"]["clusters"].items():
        counts: dict[str, int] = {}
        for c in by_ex.values():
            for patient, n in c.items():
                counts[patient] = counts.get(patient, 0) + n
        assert max(counts, key=counts.__getitem__) == f"{group}_performer"
        assert counts[f"{group}_performer"] >= 0.9 * sum(counts.values())
    assert main(["validate", str(out)]) == 0
    text = (out / "fit.md").read_text()
    assert "| high_performer | " in text and "`over_1rep` | 4.40 |" in text


# A patient of our own, not a shipped profile: the live robot below plays them.
PATIENTS = {"P101": (0.9, 4.0), "P102": (2.6, 7.0)}


def _live_sessions(folder: Path, patient: str, anchors: tuple[float, float], n: int) -> list[Path]:
    """``n`` live sessions (physio serve's in-process session, the random policy), the
    robot counting ``min(instructed, baseline)`` of a patient whose baseline is
    ``round(10 + 0.5 z)`` and answering the model's PE for the anchors."""
    from physio_dsl.runtime.session import open_live_session

    rng = random.Random(f"{patient}")
    logs = []
    for k in range(n):
        log = folder / f"{patient}-{k}"
        session = open_live_session(PLAN, patient, "average_performer", "random", log, seed=k)
        baselines = {s: max(0, math.floor(10 + 0.5 * rng.gauss(0, 1) + 0.5)) for s in range(1, 19)}
        instructed: dict[int, int] = {}
        list(session.opening())
        pending: list[dict[str, Any]] = [{"type": "start"}]
        while pending:
            for message in session.receive(json.dumps(pending.pop(0))):
                kind = message["type"]
                if kind == "instruction":
                    s, i = message["set"], message["instructed_reps"]
                    instructed[s] = i
                    b = baselines[s]
                    pending.append({"type": "observation", "reps": 1 if b < 1 else min(i, b)})
                elif kind == "question":
                    s = message["set"]
                    pe = pe_of(instructed[s] - baselines[s], *anchors)
                    pending.append({"type": "answer", "pe": round(pe, 3)})
        logs.append(log)
    return logs


@pytest.mark.slow
def test_live_logs_per_patient(tmp_path: Path) -> None:
    """Live physio serve logs (only what was instructed, counted and heard) fitted per
    patient id recover each patient's own anchors."""
    logs: list[Path] = []
    for patient, anchors in PATIENTS.items():
        logs += _live_sessions(tmp_path, patient, anchors, 12)
    row = json.loads((logs[0] / "session.jsonl").read_text().splitlines()[0])
    assert not {"baseline_reps", "achieved_reps", "pe_score", "pattern", "episode"} & set(row)
    out = tmp_path / "fitted"
    assert main(["fit", *map(str, logs), "--out", str(out), "--by", "patient"]) == 0
    doc = json.loads((out / "fit.json").read_text())
    got = {g["label"]: g for g in doc["groups"]}
    assert sorted(got) == sorted(PATIENTS)
    for patient, (u, o) in PATIENTS.items():
        g = got[patient]
        assert g["sessions"] == 12
        assert g["pe"]["under_1rep"] == pytest.approx(u, abs=0.1), g
        assert g["pe"]["over_1rep"] == pytest.approx(o, abs=0.1), g
    assert got["P101"]["tolerance"] == "high" and got["P102"]["tolerance"] == "low"
    assert (out / "p101.yaml").is_file() and main(["validate", str(out)]) == 0


def test_one_live_session_is_read(tmp_path: Path) -> None:
    """A single live log is fitted per patient (one session cannot make three clusters)."""
    (log,) = _live_sessions(tmp_path, "P101", PATIENTS["P101"], 1)
    out = tmp_path / "fitted"
    assert main(["fit", str(log), "--out", str(out), "--by", "patient"]) == 0
    doc = json.loads((out / "fit.json").read_text())
    (g,) = doc["groups"]
    assert g["label"] == "P101" and g["sessions"] == 1


@pytest.mark.parametrize(
    "args, text, expected",
    [
        (
            ["--by", "patient"],
            "session,set,exercise,instructed_reps,achieved_reps,pe\ns1,1,abduction,6,6,1\n",
            "nopatient.csv:2: --by patient needs a patient id on every session",
        ),
        (
            [],
            "session,set,exercise,instructed_reps,achieved_reps,pe\ns1,1,abduction,6,6,1\n",
            "nopatient.csv: too few sessions for 3 clusters: 1; fit per patient instead",
        ),
        (
            [],
            "session,set,exercise,instructed_reps,achieved_reps,pe\n"
            + "".join(f"s{k},1,abduction,6,6,\n" for k in range(4)),
            "nopatient.csv: no heard PE in any set",
        ),
        (["--method", "kmeans"], "x\n", "--method is mle or table-i, got 'kmeans'"),
        (["--by", "ward"], "x\n", "--by is cluster or patient, got 'ward'"),
    ],
)
def test_bad_input(tmp_path, monkeypatch, capsys, args, text, expected) -> None:
    monkeypatch.chdir(tmp_path)
    Path("nopatient.csv").write_text(text)
    assert main(["fit", "nopatient.csv", "--out", "out", *args]) == 1
    err = capsys.readouterr().err
    assert expected in err, err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err


def test_a_session_no_pattern_covers_is_a_positioned_error(tmp_path, capsys) -> None:
    folder = tmp_path / "patterns"
    folder.mkdir()
    (folder / "short.yaml").write_text(
        "kind: pattern\nid: short\ncurve:\n  kind: per_set\n  values: [1.0, 1.0]\n"
    )
    logs = tmp_path / "three.csv"
    logs.write_text(
        "session,set,exercise,instructed_reps,achieved_reps,pe\n"
        + "".join(f"s1,{k},abduction,6,6,1\n" for k in (1, 2, 3))
    )
    args = ["fit", str(logs), "--out", str(tmp_path / "o"), "--patterns", str(folder)]
    assert main(args) == 1
    err = capsys.readouterr().err
    assert "three.csv:2: no candidate pattern covers the 3 sets of session" in err, err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err

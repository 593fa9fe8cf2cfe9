"""``physio fit``'s rules on hand-worked cases: exertion classes, anchors, pattern likelihood."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("sklearn")

from physio_dsl.fit.exertion import (  # noqa: E402
    Cluster,
    classify_set,
    over_anchor,
    summarise,
    under_anchor,
)
from physio_dsl.fit.patterns import baseline_intervals, fit_pattern  # noqa: E402
from physio_dsl.fit.pipeline import DEFAULT_ANCHORS, load_patterns  # noqa: E402
from physio_dsl.fit.reading import Session, SetRow, read_logs  # noqa: E402


@pytest.mark.parametrize(
    "achieved, instructed, pe, expected",
    [
        (5, 7, 6.0, "over"),  # fewer reps than asked
        (7, 7, 4.0, "over"),  # all done, but PE above 3 + 0.5
        (7, 7, 3.4, "optimal"),  # within the tolerance of 3
        (7, 7, 2.0, "under"),  # all done at a light PE
        (8, 7, None, "under"),  # more reps than asked
        (7, 7, None, None),  # all done, nothing heard: not counted
        (5, 7, None, "over"),
    ],
)
def test_set_exertion(achieved, instructed, pe, expected):
    assert classify_set(achieved, instructed, pe, 3.0, 0.5) == expected


def _session(rows: list[tuple[int, int, float | None]], goal: int = 7, key: str = "s") -> Session:
    return Session(
        key=key,
        file="f",
        sets=[SetRow(i + 1, goal, ins, ach, pe) for i, (ins, ach, pe) in enumerate(rows)],
    )


def test_session_exertion_is_the_plurality_and_a_tie_is_optimal():
    s = _session([(7, 5, 6.0), (7, 5, 6.0), (7, 7, 3.0)])
    summ = summarise(s, 3.0, 0.5)
    assert summ.exertion == "over" and summ.counts == {"under": 0, "optimal": 1, "over": 2}
    assert summ.avg_reps_pct == pytest.approx(100 * (5 / 7 + 5 / 7 + 1) / 3)
    assert summ.avg_pe == pytest.approx(5.0)
    assert summarise(_session([(7, 5, 6.0), (7, 7, 1.0)]), 3.0, 0.5).exertion == "optimal"
    assert summarise(_session([(7, 7, None)]), 3.0, 0.5).exertion == "optimal"


def _pe_over(o: float, d: int) -> float:
    return 10.0 if d >= 5 else o + (10 - o) * (d - 1) / 4


def _pe_under(u: float, k: int) -> float:
    return 0.0 if k >= 5 else u - u * (k - 1) / 4


def test_over_anchor_inverts_the_mapping():
    rows = [(8, 8 - d, _pe_over(5.2, d)) for d in (1, 2, 3, 4, 1, 2)]
    rows += [(8, 1, 10.0), (8, 2, 10.0)]  # one rep achieved: ambiguous; 6 over: saturated
    cl = Cluster("over", "average", [summarise(_session(rows), 3.0, 0.5)])
    o, used = over_anchor(cl, DEFAULT_ANCHORS)
    assert o == pytest.approx(5.2) and used == 6


def test_under_anchor_from_the_fitted_pattern():
    # Baselines 9 with instruction 7 (two under): PE = 0.75 u; one set one under: PE = u.
    u = 1.6
    rows = [(7, 7, _pe_under(u, 2))] * 10 + [(6, 6, _pe_under(u, 3))] * 5 + [(8, 8, u)] * 5
    s = _session(rows)
    cl = Cluster("under", "average", [summarise(s, 3.0, 0.5)])
    means = {s.key: np.full(s.n_sets, 9.0)}
    fitted, used = under_anchor(cl, DEFAULT_ANCHORS, means, 0.5, 0.5)
    assert used == 20 and fitted == pytest.approx(u, abs=0.01)


def test_what_each_set_says_about_its_baseline():
    s = _session([(7, 5, 6.0), (7, 1, 9.0), (7, 7, 3.0), (7, 7, 1.0), (7, 7, None), (7, 9, 1.0)])
    _, _, lo, hi = baseline_intervals(s, 3.0, 0.5)
    assert lo.tolist() == [5, 0, 7, 8, 7, 9]
    assert hi.tolist() == [5, 1, 7, np.inf, np.inf, np.inf]


def test_the_drop_set_is_fitted():
    patterns = {p.id: p for p in load_patterns(None)}
    # 10 reps at goal until set 9, then 6 (60%): the fixed policy on a drastic decline.
    rows = [(10, 10, 3.0)] * 8 + [(10, 6, 8.875)] * 10
    s = _session(rows, goal=10)
    fits = {pid: fit_pattern(p, s, 0.5, 3.0, 0.5) for pid, p in patterns.items()}
    best = min(fits.values(), key=lambda f: f.bic)
    assert best.pattern == "drastic_decline" and best.params == {"at_set": 9}


def test_sessions_are_told_apart_by_policy_and_episode(tmp_path: Path):
    rows = []
    for policy in ("fixed", "heuristic"):
        for episode in (0, 1):
            for s in (1, 2):
                rows.append(
                    {
                        "episode": episode,
                        "set": s,
                        "policy": policy,
                        "goal_reps": 10,
                        "instructed_reps": 10,
                        "observed_reps": 9,
                        "reported_pe": None if s == 1 else 5.5,
                        "pattern": "linear",
                    }
                )
    log = tmp_path / "sets.jsonl"
    log.write_text("".join(json.dumps(r) + "\n" for r in rows))
    sessions = read_logs([log])
    assert sorted(s.key.split("#")[1] for s in sessions) == [
        "fixed:0",
        "fixed:1",
        "heuristic:0",
        "heuristic:1",
    ]
    assert [r.pe for r in sessions[0].sets] == [None, 5.5]
    assert sessions[0].recorded_pattern == "linear"

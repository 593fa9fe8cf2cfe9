"""What a live session hears (issue 26): the recogniser's n-best is read and voted on, and
the pain the words reported goes to the set's log line and to the operator's feedback."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from physio_dsl.runtime.session import open_live_session

from .test_runtime_script import PLAN

FLOOR = {
    "type": "answer",
    "text": "i would say a floor",
    "confidence": 0.6,
    "alternatives": [
        {"text": "i would say a four", "confidence": 0.55},
        {"text": "i'd say a four", "confidence": 0.5},
    ],
}
KNEE = {"type": "answer", "text": "my knee is killing me", "confidence": 0.9}
# Five or nine: the recogniser cannot tell, so the robot asks again; the pain is kept.
UNSURE = {
    "type": "answer",
    "text": "about a five my shoulder really hurts",
    "confidence": 0.5,
    "alternatives": [{"text": "about a nine my shoulder really hurts", "confidence": 0.5}],
}
FIVE = {"type": "answer", "text": "a five", "confidence": 0.9}


def _play(log: Path, answers: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Play sets until every answer is used; every message the server sent."""
    session = open_live_session(
        PLAN, "P001", "average_performer", "heuristic", log, 3, interpreter="rules"
    )
    seen = list(session.opening())
    pending: list[dict[str, Any]] = [{"type": "start"}]
    queue = list(answers)
    while pending:
        out = session.receive(json.dumps(pending.pop(0)))
        seen += out
        for message in out:
            if message["type"] == "instruction":
                pending.append({"type": "observation", "reps": message["instructed_reps"]})
            elif message["type"] == "question" and queue:
                pending.append(queue.pop(0))
        if not queue and not pending:
            break
    return seen


def test_the_n_best_and_the_pain_reach_the_log_and_the_feedback(tmp_path: Path) -> None:
    seen = _play(tmp_path / "log", [FLOOR, KNEE, UNSURE, FIVE])
    rows = [
        json.loads(line) for line in (tmp_path / "log" / "session.jsonl").read_text().splitlines()
    ]
    asked = [r for r in rows if r["pe_asked"]]
    floor, knee, five = asked[:3]
    # Two of the three hypotheses (1.05 of 1.65 of the confidence) read "a four".
    assert floor["reported_pe"] == 4 and floor["answer"] == "i would say a floor"
    assert floor["reading"] == "rules" and floor["pain"] == "none" and floor["body_part"] is None
    assert len(floor["alternatives"]) == 2 and floor["confidence"] == 0.6
    assert (knee["reported_pe"], knee["pain"], knee["body_part"]) == (7, "strong", "knee")
    # Asked again after the unsure answer; the shoulder's strong pain is kept for the set.
    assert five["attempts"] == 2 and five["reported_pe"] == 5
    assert (five["pain"], five["body_part"]) == ("strong", "shoulder")
    feedback = [m for m in seen if m["type"] == "feedback" and m["reported_pe"] is not None]
    assert [(m["pain"], m["body_part"]) for m in feedback[:3]] == [
        ("none", None),
        ("strong", "knee"),
        ("strong", "shoulder"),
    ]
    # Sets without a question hear nothing: no pain read.
    assert all(r["pain"] is None for r in rows if not r["pe_asked"])


def test_a_client_that_joins_later_and_a_resumed_session_see_the_pain(tmp_path: Path) -> None:
    _play(tmp_path / "log", [FLOOR, KNEE])
    resumed = open_live_session(
        PLAN, "P001", "average_performer", "heuristic", tmp_path / "log", 3, interpreter="rules"
    )
    (hello,) = resumed.opening()[:1]
    assert hello["resumed"]
    heard = {h["set"]: (h["pain"], h["body_part"]) for h in hello["history"] if h["pain"]}
    asked = [h["set"] for h in hello["history"] if h["reported_pe"] is not None]
    # The two answered sets: "a four" with no pain, then the knee's strong pain.
    assert [heard[s] for s in asked] == [("none", None), ("strong", "knee")]
    assert set(heard) == set(asked)  # sets without a question heard no pain

"""A live session told about the patient's previous one (``physio serve --last-pe / --after``).

The mean heard PE of a session log is computed by hand from hand-written logs; a live
session given it (or the previous log) puts the band in a ``last_session_pe`` policy's
state and the policy acts on it (a hand-made Q-table picks a different action per band);
the value is recorded in the log's header, so a resume with another value is refused; bad
input is one message and exit 1 (or a usage error, exit 2).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

from physio_dsl.cli import main
from physio_dsl.errors import PhysioError
from physio_dsl.runtime.journal import previous_session_pe
from physio_dsl.runtime.session import open_live_session

from .test_runtime_script import PLAN, drive

PATIENT = "average_performer"  # the profile the policy assumes
PATIENT_ID = "P001"
N_SETS = 18
EDGES = [2.0, 3.0, 4.0]
PROBE = """\
kind: policy
name: carry_probe
state:
  features:
    - kind: set
    - kind: last_session_pe
      edges: [2, 3, 4]
algorithm:
  kind: q_learning
  steps: 2000
train:
  seed: 1
"""


def _band(mean: float | None) -> int:
    """The last_session_pe code by hand: 0 none, then one band per edge passed."""
    if mean is None:
        return 0
    return 1 + sum(mean >= e for e in EDGES)


def _write_log(
    folder: Path, patient_id: str, reported: list[object], torn: str = "", profile: str = PATIENT
) -> Path:
    folder.mkdir(parents=True)
    header: dict[str, object] = {"format": "physio-session/2", "plan": "p.yaml"}
    header |= {"plan_sha256": "0" * 64, "patient_id": patient_id, "profile": profile}
    header |= {"policy": "heuristic", "seed": 0, "simulate": False}
    (folder / "session.json").write_text(json.dumps(header))
    lines = [json.dumps({"set": i + 1, "reported_pe": pe}) + "\n" for i, pe in enumerate(reported)]
    (folder / "session.jsonl").write_text("".join(lines) + torn)
    return folder


def _old_log(folder: Path) -> Path:
    """A log of physio-session/1 (before live logs kept only what happened)."""
    _write_log(folder, PATIENT_ID, [3.0])
    (folder / "session.json").write_text('{"format": "physio-session/1"}')
    return folder


def test_the_mean_heard_pe_of_a_log_by_hand(tmp_path: Path) -> None:
    # Sets not asked (null) do not count; a torn last line (a kill mid-write) is left out.
    log = _write_log(tmp_path / "a", PATIENT_ID, [None, 4.0, 6.5, None, 2.0], '{"set": 6, "rep')
    assert previous_session_pe(log, PATIENT_ID) == pytest.approx((4.0 + 6.5 + 2.0) / 3)
    none = _write_log(tmp_path / "b", PATIENT_ID, [None, None])
    assert previous_session_pe(none, PATIENT_ID) is None


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda d: d, "holds no session log (session.json not found)"),
        (lambda d: _write_log(d, "someone_else", [3.0]), "is a session of patient 'someone_else'"),
        (lambda d: _write_log(d, PATIENT_ID, [3.0, 11.0]), "session.jsonl:2: reported_pe must"),
        (lambda d: _write_log(d, PATIENT_ID, ["hard"]), "reported_pe must be a Borg CR10 score"),
        (_old_log, "written by an older physio"),
    ],
)
def test_a_bad_previous_log_is_one_clear_error(tmp_path: Path, make, message: str) -> None:
    folder = make(tmp_path / "prev")
    with pytest.raises(PhysioError) as info:
        previous_session_pe(folder, PATIENT_ID)
    assert message in str(info.value)


def test_a_corrupt_previous_header_names_the_file(tmp_path: Path) -> None:
    folder = tmp_path / "prev"
    folder.mkdir()
    (folder / "session.json").write_text("{not json")
    with pytest.raises(PhysioError, match="session.json is corrupt") as info:
        previous_session_pe(folder, PATIENT_ID)
    assert "read as the previous session" in str(info.value)


@pytest.fixture(scope="module")
def probe_policy(tmp_path_factory: pytest.TempPathFactory) -> str:
    """A trained ``[set, last_session_pe]`` policy whose Q-table is replaced by hand: in
    every set, band b's best action is index 2 + 3 b (so the action shows the band)."""
    folder = tmp_path_factory.mktemp("probe")
    config = folder / "carry_probe.yaml"
    config.write_text(PROBE)
    assert main(["train", str(config), str(PLAN)]) == 0
    (trained,) = Path(os.environ["PHYSIO_POLICY_DIR"]).glob("carry_probe-*")
    with np.load(trained / "q_table.npz") as data:
        shape = data["q_table"].shape
    assert shape == (N_SETS * 5, 15)
    q = np.zeros(shape)
    for s in range(N_SETS):
        for band in range(5):
            q[s * 5 + band, 2 + 3 * band] = 1.0  # set is the slower digit: state = 5 s + band
    np.savez(trained / "q_table.npz", q_table=q)
    return str(trained)


def _logged(log: Path) -> list[dict]:
    return [json.loads(line) for line in (log / "session.jsonl").read_text().splitlines()]


def test_a_live_session_after_a_previous_one_carries_its_mean_pe(
    tmp_path: Path, probe_policy: str
) -> None:
    # Session 1: live (the scripted robot answers), the heuristic, logged.
    first = tmp_path / "first"
    drive(open_live_session(PLAN, PATIENT_ID, PATIENT, "heuristic", first))
    heard = [r["reported_pe"] for r in _logged(first) if r["reported_pe"] is not None]
    assert len(heard) >= 3
    mean = sum(heard) / len(heard)
    # Session 2 after it: the probe policy sees the band of session 1's mean in every set,
    # and picks the action its table gives that band.
    second = tmp_path / "second"
    session = open_live_session(PLAN, PATIENT_ID, PATIENT, probe_policy, second, after=first)
    assert session.engine.last_pe == pytest.approx(mean)
    drive(session)
    band = _band(mean)
    rows = _logged(second)
    assert [r["state"] for r in rows] == [5 * s + band for s in range(N_SETS)]
    policy_sets = [r for r in rows if r["source"] == "policy"]
    assert policy_sets and all(r["action_index"] == 2 + 3 * band for r in policy_sets)
    assert json.loads((second / "session.json").read_text())["last_pe"] == pytest.approx(mean)
    assert session.hello()["last_pe"] == pytest.approx(mean)  # the operator page shows it
    # Without a previous session the policy sees band 0.
    alone = tmp_path / "alone"
    drive(open_live_session(PLAN, PATIENT_ID, PATIENT, probe_policy, alone, simulate=True))
    assert [r["state"] % 5 for r in _logged(alone)] == [0] * N_SETS
    assert json.loads((alone / "session.json").read_text()).get("last_pe") is None
    assert {r["action_index"] for r in _logged(alone)} == {2}
    # --last-pe gives the same as --after would for that value (band 4 here).
    given = tmp_path / "given"
    session = open_live_session(PLAN, PATIENT_ID, PATIENT, probe_policy, given, last_pe=7.5)
    drive(session)
    assert [r["state"] % 5 for r in _logged(given)] == [4] * N_SETS


def test_a_resume_with_another_last_pe_is_refused(
    tmp_path: Path, probe_policy: str, capsys: pytest.CaptureFixture[str]
) -> None:
    log = tmp_path / "log"
    args = ["serve", str(PLAN), "--patient-id", PATIENT_ID, "--profile", PATIENT]
    args += ["--pattern", "linear", "--policy", probe_policy, "--log", str(log), "--simulate"]
    drive(
        open_live_session(
            PLAN,
            PATIENT_ID,
            PATIENT,
            probe_policy,
            log,
            simulate=True,
            pattern="linear",
            last_pe=2.5,
        )
    )
    before = (log / "session.jsonl").read_bytes()
    assert main([*args, "--last-pe", "3.5"]) == 1
    err = capsys.readouterr().err
    assert "holds another session: last_pe is 3.5, the log has 2.5" in err
    assert "Traceback" not in err
    assert (log / "session.jsonl").read_bytes() == before


@pytest.mark.parametrize(
    ("extra", "code", "message"),
    [
        (["--after", "{prev}", "--last-pe", "3"], 1, "give the last session's PE once"),
        (["--after", "{missing}"], 1, "holds no session log"),
        (["--after", "{log}"], 1, "is this session's own log (--log)"),
        (["--last-pe", "11"], 2, "Invalid value for '--last-pe'"),
    ],
)
def test_bad_carry_options_are_one_message(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str], code: int, message: str
) -> None:
    prev = _write_log(tmp_path / "prev", PATIENT_ID, [3.0])
    log = tmp_path / "log"
    names = {"prev": prev, "missing": tmp_path / "missing", "log": log}
    extra = [e.format(**names) for e in extra]
    args = ["serve", str(PLAN), "--patient-id", PATIENT_ID, "--profile", PATIENT]
    args += ["--log", str(log), "--stdio"]
    assert main([*args, *extra]) == code
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert not log.exists()  # nothing written for a refused command


def test_the_operator_is_told_when_the_policy_does_not_read_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import io
    import sys

    stdin = io.TextIOWrapper(io.BytesIO(b'{"type": "quit"}\n'))
    monkeypatch.setattr(sys, "stdin", stdin)
    args = ["serve", str(PLAN), "--patient-id", PATIENT_ID, "--profile", PATIENT]
    args += ["--log", str(tmp_path / "log")]
    assert main([*args, "--stdio", "--last-pe", "3"]) == 0
    err = capsys.readouterr().err
    assert "last session's mean PE 3.00: policy heuristic does not read it" in err


def test_the_walkthrough_takes_the_previous_session_too(
    tmp_path: Path, probe_policy: str, capsys: pytest.CaptureFixture[str]
) -> None:
    from physio_dsl.cli.tui import _after_pe
    from tui import make_app

    prev = _write_log(tmp_path / "prev", "SIM", [2.0, None, 3.0])
    assert _after_pe(PLAN, PATIENT, None, prev) == pytest.approx(2.5)
    app = make_app(PLAN, PATIENT, "linear", probe_policy, last_pe=2.5, animate=False)
    assert app.runner is not None and app.runner.core.features()["last_session_pe"] == _band(2.5)
    app.runner.restart()  # a new seed keeps what was carried
    assert app.runner.core.features()["last_session_pe"] == _band(2.5)
    assert main(["tui", str(PLAN), "--after", str(prev)]) == 1
    err = capsys.readouterr().err
    assert "--after needs --patient" in err and "Traceback" not in err
    other = _write_log(tmp_path / "other", "SIM", [2.0], profile="someone_else")
    assert main(["tui", str(PLAN), "--patient", PATIENT, "--after", str(other)]) == 1
    assert "is a session of profile 'someone_else'" in capsys.readouterr().err
